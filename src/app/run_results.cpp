#include "app/run_results.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include "io/csv.hpp"

namespace undex::app {

double numberOrNaN(const std::string& cell) {
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    return used > 0 ? v : std::numeric_limits<double>::quiet_NaN();
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();  // empty cells, spellings never written
  }
}

double valueAt(const TimeSeries& s, double t, bool* ended_early) {
  if (s.t.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (t >= s.t.back() * (1 - 1e-6)) {
    if (ended_early && t > s.t.back() * (1 + 1e-6)) *ended_early = true;
    return s.v.back();
  }
  for (std::size_t k = 1; k < s.t.size(); ++k)
    if (s.t[k] >= t) {
      const double f = (t - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
      return s.v[k - 1] + f * (s.v[k] - s.v[k - 1]);
    }
  return s.v.back();
}

double growthRateSinceOpening(const TimeSeries& s, double t) {
  if (s.t.empty()) return std::numeric_limits<double>::quiet_NaN();
  // Opened after the last sample at which it was still closed (the first sample if open then).
  for (std::size_t k = 0; k < s.t.size() && s.t[k] < t; ++k)
    if (s.v[k] > 0) return valueAt(s, t) / (t - s.t[k > 0 ? k - 1 : 0]);
  return 0.0;
}

std::map<std::string, TimeSeries> readTimeColumns(const std::filesystem::path& csv_file) {
  std::map<std::string, TimeSeries> out;
  std::ifstream in(csv_file);
  std::string line;
  if (!in || !std::getline(in, line)) return out;
  const std::vector<std::string> head = io::splitCsvLine(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = io::splitCsvLine(line);
    if (cells.size() != head.size()) continue;
    const double t = numberOrNaN(cells[0]);
    for (std::size_t c = 1; c < head.size(); ++c) {
      out[head[c]].t.push_back(t);
      out[head[c]].v.push_back(numberOrNaN(cells[c]));
    }
  }
  return out;
}

ShellNames shellNames(const Scene& scene) {
  ShellNames n;
  double r_min = INFINITY, r_max = -INFINITY;
  for (int b : scene.analysis.shell_bodies) {
    const Body& body = scene.bodies[static_cast<std::size_t>(b)];
    const double rad = body.add[0].kind == Shape::Kind::Annulus ? body.add[0].radius_m : 0.0;
    if (rad < r_min) r_min = rad, n.inner = body.name;
    if (rad > r_max) r_max = rad, n.outer = body.name;
  }
  return n;
}

std::optional<InterlayerFill> interlayerFill(const Scene& scene) {
  if (scene.analysis.shell_bodies.size() < 2) return std::nullopt;
  const ShellNames shells = shellNames(scene);
  double between_lo = 0.0, between_hi = 0.0;  // outer radius of the inner shell, inner of the outer
  for (int b : scene.analysis.shell_bodies) {
    const Shape& a = scene.bodies[static_cast<std::size_t>(b)].add[0];
    if (a.kind != Shape::Kind::Annulus) return std::nullopt;
    if (scene.bodies[static_cast<std::size_t>(b)].name == shells.inner) between_lo = a.radius_m;
    if (scene.bodies[static_cast<std::size_t>(b)].name == shells.outer)
      between_hi = a.inner_radius_m;
  }
  for (const Body& body : scene.bodies) {
    if (body.fill) {
      InterlayerFill f;
      f.percent = static_cast<int>(std::lround(100.0 * body.fill->fraction));
      if (f.percent > 0 && f.percent < 100) {
        using R = Body::Fill::Reading;
        const R r = body.fill->reading;
        f.reading = r == R::WholeGap     ? "whole_gap"
                    : r == R::Modelled   ? "modelled"
                    : r == R::LayerInner ? "layer_inner"
                                         : "layer_outer";
      }
      return f;
    }
    if (body.add.empty() || body.add[0].kind != Shape::Kind::Annulus) continue;
    const Shape& a = body.add[0];
    const double tol = 1e-6;  // [m], radii as written in the case file
    if (a.inner_radius_m >= between_lo - tol && a.radius_m <= between_hi + tol &&
        a.radius_m > a.inner_radius_m)
      return InterlayerFill{100, ""};
  }
  return InterlayerFill{0, ""};
}

}  // namespace undex::app
