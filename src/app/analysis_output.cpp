#include "app/analysis_output.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "analysis/free_field.hpp"
#include "io/run_folder.hpp"
#include "render/atomic_file.hpp"
#include "sph/pair_batch.hpp"

namespace undex::app {

std::string pairLoopName(const Numerics& num) {
  return usesVectorPairLoop(num) ? fmt::format("vector, {}", batch::pairBatchInstructionSet())
                                 : std::string("scalar");
}

std::string solidStressName(const Numerics& num) {
  if (num.solid_gradient == SolidGradient::Kernel) return "kernel";
  return fmt::format("{}, {} solid pairs",
                     num.solid_gradient == SolidGradient::Quadratic ? "quadratic" : "linear",
                     solidKernel(num) == KernelKind::WendlandC2 ? "wendland_c2" : "cubic_spline");
}

void writeRunInfo(const std::filesystem::path& out, const Scene& scene, double resolution_factor,
                  std::size_t particles) {
  render::writeTextAtomically(
      out / "run_info.toml",
      fmt::format("{}; case.toml is the case file as given\n"
                  "dx_m = {:.9g}\nresolution_factor = {:.9g}\nparticles = {}\npair_loop = \"{}\"\n"
                  "solid_stress = \"{}\"\n",
                  io::kRunInfoMark, scene.numerics.dx_m, resolution_factor, particles,
                  pairLoopName(scene.numerics), solidStressName(scene.numerics)));
}

namespace {
// The text after `key = ` on its line of <folder>/run_info.toml; nullopt without it.
std::optional<std::string> runInfoValue(const std::filesystem::path& folder,
                                        const std::string& key) {
  std::ifstream info(folder / "run_info.toml");
  const std::string lead = key + " = ";
  std::string line;
  while (std::getline(info, line))
    if (line.rfind(lead, 0) == 0) return line.substr(lead.size());
  return std::nullopt;
}
}  // namespace

double runInfoNumber(const std::filesystem::path& folder, const std::string& key, double fallback) {
  const auto v = runInfoValue(folder, key);
  if (!v) return fallback;
  try {
    return std::stod(*v);
  } catch (const std::exception&) {
    return fallback;
  }
}

std::string runInfoString(const std::filesystem::path& folder, const std::string& key) {
  const auto v = runInfoValue(folder, key);
  if (!v || v->size() < 2 || v->front() != '"' || v->back() != '"') return {};
  return v->substr(1, v->size() - 2);
}

double runInfoDx(const std::filesystem::path& folder, double fallback) {
  return runInfoNumber(folder, "dx_m", fallback);
}

namespace {

// One figure of damage metrics against time: the series whose columns start with one of
// `prefixes`, times scale (non-finite values skipped); written when at least one has 2 points.
struct DamageFigure {
  std::string file, title, y_title, y_unit = "-";
  std::vector<std::string> prefixes;
  double scale = 1.0;
};

void plotDamage(const std::filesystem::path& out, const Scene& scene, const DamageFigure& f,
                const std::vector<double>& times_s,
                const std::vector<analysis::MetricSeries>& series) {
  render::LinePlot plot({.title = scene.name + ": " + f.title,
                         .x_title = "Time",
                         .x_unit = "us",
                         .y_title = f.y_title,
                         .y_unit = f.y_unit});
  int n = 0;
  for (const auto& s : series) {
    if (std::none_of(f.prefixes.begin(), f.prefixes.end(),
                     [&](const std::string& p) { return s.column.rfind(p, 0) == 0; }))
      continue;
    render::PlotSeries ps{s.label, {}, {}};
    for (std::size_t k = 0; k < s.values.size(); ++k) {
      if (!std::isfinite(s.values[k])) continue;
      ps.x.push_back(times_s[k] * 1e6);
      ps.y.push_back(s.values[k] * f.scale);
    }
    if (ps.x.size() >= 2) plot.addSeries(ps), ++n;
  }
  if (n > 0) plot.write(out / f.file);
}

}  // namespace

void writeDamageOutputs(const std::filesystem::path& out, const Scene& scene,
                        const analysis::DamageTracker& damage, bool plots) {
  if (!damage.active()) return;
  render::writeTextAtomically(out / "damage.csv", damage.csvText());
  if (!plots || damage.times().size() < 2) return;
  // K(t) (paper Fig. 9–10) with the lost-material length, N(t) (Fig. 11), H(t) (Fig. 8):
  // columns by prefix.
  const DamageFigure figures[] = {
      {.file = "damage_K.png",
       .title = "crevasse K (opening) and lost-material length",
       .y_title = "Crevasse K = opening / R; lost length / R",
       .prefixes = {"K_", "lost_"}},
      {.file = "damage_N.png",
       .title = "deflection",
       .y_title = "Deflection N = d / R",
       .prefixes = {"N_"}},
      {.file = "damage_H.png",
       .title = "plastic zone",
       .y_title = "Plastic-zone radius H = r / R",
       .prefixes = {"H"}},
      // A plate on the axis (r–z): hole radius, deflection on the axis, plastic-zone radius.
      {.file = "damage_plate.png",
       .title = "plate on the axis",
       .y_title = "Hole radius, deflection on the axis, plastic-zone radius / R",
       .prefixes = {"hole_radius_", "axis_deflection_", "plastic_radius_"}},
  };
  for (const DamageFigure& f : figures) plotDamage(out, scene, f, damage.times(), damage.series());
}

void writeDamageOutputs(const std::filesystem::path& out, const Scene& scene,
                        const analysis::DamageTracker3d& damage, bool plots) {
  if (!damage.active()) return;
  render::writeTextAtomically(out / "damage.csv", damage.csvText());
  if (!plots || damage.times().size() < 2) return;
  const DamageFigure figures[] = {
      {.file = "damage_dish.png",
       .title = "dish depth (deepest inward displacement)",
       .y_title = "Dish depth",
       .y_unit = "mm",
       .prefixes = {"dish_"},
       .scale = 1e3},
      {.file = "damage_area.png",
       .title = "plastic and failed shell area (full model)",
       .y_title = "Area",
       .y_unit = "m2",
       .prefixes = {"plastic_area_", "failed_area_"}},
  };
  for (const DamageFigure& f : figures) plotDamage(out, scene, f, damage.times(), damage.series());
}

void addEmpiricalReference(render::LinePlot& plot, const Scene& scene, const Vec2& probe,
                           const std::vector<double>& t_s, const std::vector<double>& p_pa,
                           int series_index) {
  const analysis::LineCharge charge = analysis::lineChargeOf(scene);
  if (!charge.found || t_s.size() < 2) return;
  const analysis::PulseMetrics m = analysis::measurePulse(t_s, p_pa);
  if (!m.peak_passed || !std::isfinite(m.t_arrival_s)) return;
  const double r = (probe - charge.center_m).norm();
  const analysis::EmpiricalPulse e = analysis::zamyshlyayev(charge.massPerLength(), r);
  render::PlotSeries ref{fmt::format("Zamyshlyayev (W = {:.1f} kg: paper's convention), {:.2f} m",
                                     charge.massPerLength(), r),
                         {},
                         {}};
  const double t_end = t_s.back();
  ref.x.push_back(m.t_arrival_s * 1e6), ref.y.push_back(0.0);  // the front, drawn as a step
  for (int k = 0; k <= 400; ++k) {
    const double t = m.t_arrival_s + (t_end - m.t_arrival_s) * k / 400.0;
    ref.x.push_back(t * 1e6);
    ref.y.push_back(analysis::empiricalPressure(e, m.t_arrival_s, t) * 1e-6);
  }
  plot.addReference(ref, series_index);
}

}  // namespace undex::app
