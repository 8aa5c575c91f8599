// Files of src/analysis written by `undex run`: damage.csv and the damage plots, and the
// empirical reference curves of the free-field pressure plot. Kept out of run_case.cpp so that
// the run loop only constructs the tracker, feeds it and calls these at the end.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/damage3d.hpp"
#include "analysis/damage_tracker.hpp"
#include "case/scene.hpp"
#include "render/line_plot.hpp"

namespace undex::app {

// The pair loop a run with these numerics takes: "scalar", or "vector, <instruction set>"
// (numerics.pair_kernel; "auto" resolved).
std::string pairLoopName(const Numerics& num);
// The solids' stress divergence of a run with these numerics, defaults resolved:
// "kernel", or "<solid_gradient>, <solid_kernel> solid pairs" (numerics.solid_gradient).
std::string solidStressName(const Numerics& num);
// Writes <out>/run_info.toml: what the output folder's case.toml does not say about this run
// (dx after --resolution, the resolution factor, the particle count, the pair loop, the solids'
// stress divergence as the defaults of the version that ran resolved it), for `undex report`
// and the reader.
void writeRunInfo(const std::filesystem::path& out, const Scene& scene, double resolution_factor,
                  std::size_t particles);
// dx the run used, from <folder>/run_info.toml; `fallback` (case.toml's dx) without that file.
double runInfoDx(const std::filesystem::path& folder, double fallback);
// The number `key = value` of <folder>/run_info.toml; `fallback` without it.
double runInfoNumber(const std::filesystem::path& folder, const std::string& key, double fallback);
// The string `key = "value"` of <folder>/run_info.toml; empty without it.
std::string runInfoString(const std::filesystem::path& folder, const std::string& key);

// Writes <out>/damage.csv; with `plots`, damage_K.png, damage_N.png and damage_H.png (shells),
// damage_plate.png (plates on the axis of an r–z scene), each with a .csv of the plotted numbers
// and only when it has a curve. Nothing when the tracker is inactive (no shell or plate).
void writeDamageOutputs(const std::filesystem::path& out, const Scene& scene,
                        const analysis::DamageTracker& damage, bool plots);
// 3D (analysis/damage3d.hpp): damage.csv and, with `plots`, damage_dish.png (dish depth, mm) and
// damage_area.png (plastic and failed areas, m²).
void writeDamageOutputs(const std::filesystem::path& out, const Scene& scene,
                        const analysis::DamageTracker3d& damage, bool plots);

// For a free-field scene (no shell): adds to `plot` (time in µs, pressure in MPa) the dashed
// Zamyshlyayev curve p_m exp(−(t − t_a)/θ) for a pressure probe at `probe`, with the paper's
// convention W = π R² ρ per metre in kg, starting at the SPH arrival time t_a of (t_s, p_pa), in
// the colour of series number `series_index`. Nothing if the scene has no charge or no arrival.
void addEmpiricalReference(render::LinePlot& plot, const Scene& scene, const Vec2& probe,
                           const std::vector<double>& t_s, const std::vector<double>& p_pa,
                           int series_index);

}  // namespace undex::app
