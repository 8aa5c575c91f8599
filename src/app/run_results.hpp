// Reading back what `undex run` wrote into an output folder: the time series of damage.csv and
// energy.csv, and which shell body is the inner and which the outer. Shared by `undex report` and
// `undex study damage`, which compare finished runs.
#pragma once
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "case/scene.hpp"

namespace undex::app {

struct TimeSeries {
  std::vector<double> t, v;  // time [s], value (SI or the column's normalised unit)
};

// The number a CSV cell holds; NaN for an empty or unreadable cell.
double numberOrNaN(const std::string& cell);

// Value at time `t` by linear interpolation; the last value if the series ended before `t`
// (`ended_early` set). NaN for an empty series.
double valueAt(const TimeSeries& s, double t, bool* ended_early = nullptr);

// A crevasse's mean growth rate up to time `t` [value per s]: its value at t over the time since
// it opened, counted from the last sample at which it was still zero (the first sample if it is
// open from the start). The paper's Fig. 9 compares the growth rates of crevasses that open at
// different times. 0 where it has not opened by t; NaN for an empty series.
double growthRateSinceOpening(const TimeSeries& s, double t);

// Column name → series of a CSV file whose first column is the time (damage.csv, energy.csv).
// Empty when the file is missing; rows with the wrong number of cells are skipped.
std::map<std::string, TimeSeries> readTimeColumns(const std::filesystem::path& csv_file);

// The shell bodies (scene.analysis.shell_bodies) with the smallest and the largest outer radius;
// both the same body for a single shell, both empty without shells.
struct ShellNames {
  std::string inner, outer;
};
ShellNames shellNames(const Scene& scene);

// The interlayer water of a double hull (two shells): its fill in % and the case key's reading
// ("whole_gap", "modelled", "layer_inner", "layer_outer"; empty at 0 % and 100 %, where all
// readings are the same model). 100 % for a water annulus between the shells without a `fill`
// key, 0 % without one. Nothing for a scene with fewer than two shells.
struct InterlayerFill {
  int percent = 0;
  std::string reading;
};
std::optional<InterlayerFill> interlayerFill(const Scene& scene);

}  // namespace undex::app
