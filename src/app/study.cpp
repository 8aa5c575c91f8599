// See study.hpp.
#include "app/study.hpp"
#include "app/axisymmetric_study.hpp"
#include "app/damage_study.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <vector>

#include <fmt/core.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "render/line_plot.hpp"
#include "verification/problems.hpp"

namespace undex::app {
namespace fs = std::filesystem;
using verification::Method;
using verification::ProblemResult;

namespace {

// --- speed versus accuracy --------------------------------------------------------------------

std::vector<Method> speedMethods() {
  std::vector<Method> m(7);
  m[0].name = "default";
  m[1].name = "Wendland C2";
  m[1].kernel = KernelKind::WendlandC2;
  m[2].name = "h/dx 1.3";
  m[2].h_over_dx = 1.3;
  m[3].name = "fixed h";
  m[3].adaptive_h = false;
  m[4].name = "CFL 0.15";
  m[4].cfl = 0.15;
  m[5].name = "standard sum m_j";
  m[5].density = DensityForm::StandardSumMj;
  m[6].name = "float32 pairs";
  m[6].pair_precision = PairPrecision::Float32;
  return m;
}

struct Problem {
  std::string name, error_label;
  std::vector<double> resolutions;  // cells per unit length, or dx [m]
  std::function<ProblemResult(double, const Method&)> run;
};

std::vector<Problem> problems(bool quick) {
  std::vector<Problem> p;
  p.push_back({"sod", "L1(rho) outside the contact band",
               quick ? std::vector<double>{100, 200} : std::vector<double>{100, 200, 400, 800},
               [](double r, const Method& m) { return verification::sodTube(int(r), m); }});
  p.push_back({"water_gas", "|p* - exact| / exact (density ratio 1000)",
               quick ? std::vector<double>{100, 200} : std::vector<double>{100, 200, 400},
               [](double r, const Method& m) { return verification::waterGasTube(int(r), m); }});
  p.push_back(
      {"cj_water", "|p_water - impedance match| / match (TNT CJ products | water)",
       quick ? std::vector<double>{1e-3, 0.5e-3}
             : std::vector<double>{1e-3, 0.5e-3, 0.25e-3, 0.125e-3},
       [](double dx, const Method& m) { return verification::cjProductsIntoWater(dx, m); }});
  // 2D: the paper's free field (the methods' h/dx 2 is the 1D problems' choice; "h/dx 1.3" is
  // the 2D default). Paper resolution is dx = 10 mm.
  p.push_back({"free_field_2d", "mean |p_peak / p_1D - 1|",
               quick ? std::vector<double>{0.04} : std::vector<double>{0.04, 0.02, 0.01},
               [](double dx, const Method& m) {
                 return verification::freeFieldLineCharge(
                     std::string(UNDEX_SOURCE_DIR) + "/cases/free_field.toml", dx, m);
               }});
  return p;
}

bool selected(const StudyOptions& o, const std::string& name) {
  return o.only.empty() || std::find(o.only.begin(), o.only.end(), name) != o.only.end();
}

// Points not beaten in both wall time and error by another point, by increasing time.
std::vector<std::pair<double, double>> paretoFront(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<double, double>> front;
  double best = INFINITY;
  for (const auto& [t, e] : pts)
    if (e < best) front.push_back({t, e}), best = e;
  return front;
}

int speedAccuracy(const StudyOptions& o) {
  std::string csv = "problem,method,resolution,particles,steps,wall_s,error,blew_up,energy_drift\n";
  for (const Problem& pb : problems(o.quick)) {
    if (!selected(o, pb.name)) continue;
    render::LinePlot plot({.title = "speed vs accuracy: " + pb.name + " (" + pb.error_label + ")",
                           .x_title = "log10 wall time",
                           .x_unit = "s",
                           .y_title = "log10 error",
                           .y_unit = "-"});
    std::vector<std::pair<double, double>> all;
    for (const Method& m : speedMethods()) {
      render::PlotSeries s{m.name, {}, {}};
      for (double r : pb.resolutions) {
        const ProblemResult res = pb.run(r, m);
        csv += fmt::format("{},{},{},{},{},{:.4g},{:.6g},{},{:.4g}\n", pb.name, io::csvCell(m.name),
                           r, res.particles, res.steps, res.wall_s, std::abs(res.error),
                           res.blew_up ? 1 : 0, res.energy_drift);
        fmt::print(
            "  {:<10} {:<17} {:>8} {:>7} particles {:8.3f} s  error {}\n", pb.name, m.name, r,
            res.particles, res.wall_s,
            res.blew_up ? std::string("blew up") : fmt::format("{:.4g}", std::abs(res.error)));
        std::fflush(stdout);
        if (res.blew_up || !(std::abs(res.error) > 0.0)) continue;
        const double lt = std::log10(std::max(res.wall_s, 1e-4)),
                     le = std::log10(std::abs(res.error));
        s.x.push_back(lt), s.y.push_back(le);
        all.push_back({lt, le});
      }
      s.markers = s.x.size() < 2;  // a single resolution is a point, not a line
      if (!s.x.empty()) plot.addSeries(s);
    }
    render::PlotSeries front{"Pareto front", {}, {}};
    for (const auto& [t, e] : paretoFront(all)) front.x.push_back(t), front.y.push_back(e);
    if (front.x.size() >= 2) plot.setReference(front);
    plot.write(o.output / ("speed_accuracy_" + pb.name + ".png"));
  }
  io::writeTextAtomically(o.output / "speed_accuracy.csv", csv);
  fmt::print("undex study: wrote {} and speed_accuracy_*.png\n",
             (o.output / "speed_accuracy.csv").string());
  return 0;
}

// --- stability map ----------------------------------------------------------------------------

// Stable: the run finished (no NaN, no negative density, no collapsed dt: the solver's checks),
// total energy within 1 % of its start, no interpenetration of the two materials (tubes), and
// (solids) no pairing, no two particles closer than half the initial spacing, and no crack, no
// particle whose nearest neighbour is more than 1.5 spacings away.
bool stable(const ProblemResult& r) {
  if (r.blew_up || !std::isfinite(r.energy_drift) || std::abs(r.energy_drift) > 1e-2) return false;
  if (r.interpenetrated > 0) return false;
  if (std::isfinite(r.min_distance_dx) && r.min_distance_dx < 0.5) return false;
  return !(std::isfinite(r.max_gap_dx) && r.max_gap_dx > 1.5);
}

struct Sweep {
  std::string name, parameter;
  std::vector<double> values;  // plotted on x as given
  std::vector<std::string> rows;
  std::function<ProblemResult(std::size_t row, double value)> run;
  // Where finite: a stable run whose |error| exceeds this is drawn apart as "inaccurate" (the
  // shell sweep: a plate whose bending period is that far off does not bend like a plate).
  double accuracy_bound = NAN;
};

int stabilityMap(const StudyOptions& o) {
  std::vector<Sweep> sweeps;
  {
    Sweep s{"density_ratio", "log10 density ratio (water | gas)", {0, 1, 2, 3, 3.5}, {}, {}};
    s.rows = {"Eq. 6 + Hu-Adams", "Eq. 6, own stress", "sum m_j + Hu-Adams", "sum m_j, own stress"};
    s.run = [](std::size_t row, double lg) {
      Method m;
      m.h_over_dx = 1.3;
      m.density = row < 2 ? DensityForm::PaperOwnMass : DensityForm::StandardSumMj;
      m.density_weighted_stress = row % 2 == 0;
      return verification::waterGasTube(400, m, 1000.0 / std::pow(10.0, lg));
    };
    sweeps.push_back(s);
  }
  {
    Sweep s{"cfl", "CFL factor", {0.1, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0}, {}, {}};
    s.rows = {"Sod", "CJ products | water"};
    s.run = [](std::size_t row, double cfl) {
      Method m;
      m.cfl = cfl;
      return row == 0 ? verification::sodTube(400, m)
                      : verification::cjProductsIntoWater(0.5e-3, m);
    };
    sweeps.push_back(s);
  }
  {
    Sweep s{"tension", "particles across the tension box", {4, 8, 16, 24}, {}, {}};
    s.rows = {"artificial stress",
              "no artificial stress",
              "quadratic solid grad. + art. stress",
              "quadratic solid grad., none",
              "quadratic + art. stress, Wendland C2 solid pairs",
              "quadratic, none, Wendland C2 solid pairs"};
    s.run = [](std::size_t row, double across) {
      return verification::steelTensionBox(
          int(across), row % 2 == 0, 0.3,
          row < 2 ? SolidGradient::Kernel : SolidGradient::Quadratic, KernelKind::CubicSpline,
          row >= 4 ? std::optional(KernelKind::WendlandC2) : std::nullopt);
    };
    sweeps.push_back(s);
  }
  {
    // Resolution across a thin shell: the hull plates of the paper scenes are 4–6 particles
    // thick at dx = 5 mm. The CSV's error column is the bending-period error (see problems.hpp).
    Sweep s{"shell", "particles across a vibrating steel plate", {1, 2, 3, 4, 6, 8}, {}, {}};
    // Rows 5–9: the consistent solid gradients (numerics.solid_gradient, sph/solid_stress.hpp).
    s.rows = {"art. stress (5 m/s)",
              "none (5 m/s)",
              "art. stress + gradient corr. (5 m/s)",
              "art. stress (200 m/s)",
              "none (200 m/s)",
              "quadratic solid grad. (5 m/s)",
              "Bonet-Lok linear solid grad. (5 m/s)",
              "quadratic + art. stress (200 m/s)",
              "quadratic, Wendland C2 solid pairs (5 m/s)",
              "quadratic + art. stress, Wendland C2 solid pairs (200 m/s)"};
    // Rows 8 and 9: rows 5 and 7 with numerics.solid_kernel = "wendland_c2" (the steel's pairs:
    // the fits' weight, the viscosity and the artificial stress); the scene's kernel is the cubic
    // spline throughout.
    s.run = [](std::size_t row, double across) {
      const bool art = row == 0 || row == 2 || row == 3 || row == 7 || row == 9;
      const double v0 = row < 3 || row == 5 || row == 6 || row == 8 ? 5.0 : 200.0;
      const SolidGradient solid = row == 6   ? SolidGradient::Linear
                                  : row >= 5 ? SolidGradient::Quadratic
                                             : SolidGradient::Kernel;
      return verification::steelPlateBending(
          int(across), art, row == 2, v0, solid, KernelKind::CubicSpline,
          row >= 8 ? std::optional(KernelKind::WendlandC2) : std::nullopt);
    };
    s.accuracy_bound = 0.25;
    sweeps.push_back(s);
  }
  std::string csv =
      "sweep,row,parameter,stable,blew_up,energy_drift,interpenetrated,error,min_distance_dx,"
      "max_gap_dx,wall_s\n";
  for (const Sweep& sw : sweeps) {
    if (!selected(o, sw.name)) continue;
    // Room around the markers, and above the rows for the legend (one line per entry).
    const auto [vmin, vmax] = std::minmax_element(sw.values.begin(), sw.values.end());
    const double span = std::max(*vmax - *vmin, 1e-9), rows = double(sw.rows.size());
    render::LinePlotOptions po{
        .title = "stability map: " + sw.name + " (rows: settings; black: unstable)",
        .x_title = sw.parameter,
        .x_unit = "-",
        .y_title = "setting (legend, bottom up)",
        .y_unit = "-"};
    po.x_range[0] = *vmin - 0.06 * span, po.x_range[1] = *vmax + 0.06 * span;
    po.y_range[0] = -0.5, po.y_range[1] = rows - 0.5 + 0.45 * (rows + 2);
    render::LinePlot plot(po);
    render::PlotSeries bad{"unstable", {}, {}, true, 0};  // black
    render::PlotSeries poor{
        "stable, |error| > " + fmt::format("{:g}", sw.accuracy_bound), {}, {}, true, 7};  // brown
    std::vector<render::PlotSeries> good;
    // Sweeps with an accuracy bound (the shell): also the error itself per row, log10 |error|
    // against the parameter, so that 5 % and 30 % do not look alike as they do on the map.
    std::vector<render::PlotSeries> errors;
    for (std::size_t row = 0; row < sw.rows.size(); ++row) {
      errors.push_back({sw.rows[row], {}, {}, false, -1});
      render::PlotSeries g{sw.rows[row] + " (row " + std::to_string(row) + ")",
                           {},
                           {},
                           true,
                           int(row % 6) + 1};  // red, blue, green, ... by row
      for (double v : sw.values) {
        const ProblemResult r = sw.run(row, v);
        const bool ok = stable(r);
        csv +=
            fmt::format("{},{},{},{},{},{:.4g},{},{:.6g},{:.4g},{:.4g},{:.4g}\n", sw.name,
                        io::csvCell(sw.rows[row]), v, ok ? 1 : 0, r.blew_up ? 1 : 0, r.energy_drift,
                        r.interpenetrated, r.error, r.min_distance_dx, r.max_gap_dx, r.wall_s);
        fmt::print(
            "  {:<14} {:<22} {:>6}  {}  drift {:.3g}  mixed {}  error {:.4g}  nearest {:.3g} dx  "
            "gap {:.3g} dx\n",
            sw.name, sw.rows[row], v, ok ? "stable  " : "UNSTABLE", r.energy_drift,
            r.interpenetrated, r.error, r.min_distance_dx, r.max_gap_dx);
        std::fflush(stdout);
        if (ok && std::isfinite(r.error) && r.error != 0.0) {
          errors.back().x.push_back(v);
          errors.back().y.push_back(std::log10(std::abs(r.error)));
        }
        const bool accurate = !(std::abs(r.error) > sw.accuracy_bound);  // NaN bound: always
        render::PlotSeries& dest = !ok ? bad : accurate ? g : poor;
        dest.x.push_back(v);
        dest.y.push_back(double(row));
      }
      good.push_back(g);
    }
    if (!bad.x.empty()) plot.addSeries(bad);
    if (!poor.x.empty()) plot.addSeries(poor);
    for (auto& g : good)
      if (!g.x.empty()) plot.addSeries(g);
    plot.write(o.output / ("stability_" + sw.name + ".png"));
    if (std::isfinite(sw.accuracy_bound)) {
      render::LinePlot chart(render::LinePlotOptions{
          .title = sw.name + ": log10 |error| of the stable runs (dashed: 5 % and 3 %)",
          .x_title = sw.parameter,
          .x_unit = "-",
          .y_title = "log10 |error|",
          .y_unit = "-"});
      for (auto& e : errors)
        if (!e.x.empty()) chart.addSeries(e);
      for (double target : {0.05, 0.03})
        chart.addReference({fmt::format("{:g} %", 100 * target),
                            {*vmin, *vmax},
                            {std::log10(target), std::log10(target)},
                            false,
                            -1});
      chart.write(o.output / ("stability_" + sw.name + "_error.png"));
    }
  }
  io::writeTextAtomically(o.output / "stability.csv", csv);
  fmt::print("undex study: wrote {} and stability_*.png\n", (o.output / "stability.csv").string());
  return 0;
}

}  // namespace

int runStudy(const StudyOptions& options) {
  fs::create_directories(options.output);
  // One thread: the problems are small (100–1600 particles), where OpenMP start-up would
  // dominate and blur the wall times; it is the single-core cost that is charted.
  omp_set_num_threads(1);
  if (options.which == "speed-accuracy") return speedAccuracy(options);
  if (options.which == "stability") return stabilityMap(options);
  if (options.which == "damage") {
    omp_set_num_threads(options.threads > 0 ? options.threads : omp_get_num_procs());
    return damageStudy(options);
  }
  if (options.which == "axisymmetric") {
    omp_set_num_threads(options.threads > 0 ? options.threads : omp_get_num_procs());
    return axisymmetricStudy(options);
  }
  throw InputError(
      "command line", 0, "study",
      "unknown study '" + options.which + "' (speed-accuracy, stability, damage or axisymmetric)");
}

}  // namespace undex::app
