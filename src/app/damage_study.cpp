// See damage_study.hpp.
#include "app/damage_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "app/analysis_output.hpp"
#include "app/run_case.hpp"
#include "app/run_results.hpp"
#include "case/case_file.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "render/line_plot.hpp"

namespace undex::app {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One way of running the scenes; `apply` changes a loaded scene accordingly.
struct Setting {
  std::string id, label;
  std::function<void(Scene&)> apply;
};

// Sets the failure model of every material that can fail (the hull steel).
void setFailure(Scene& scene, const failure::Params& f) {
  for (Material& m : scene.materials)
    if (m.failure.model != failure::Model::None) m.failure = f;
}

failure::Params plasticStrain(double eps_f) {
  failure::Params f;
  f.model = failure::Model::PlasticStrain;
  f.plastic_strain_limit = eps_f;
  return f;
}

// Johnson & Cook (1985) cumulative damage with the constants Børvik et al. (2001, Eur. J. Mech.
// A/Solids 20:685, Table 2) fitted for Weldox 460 E, a structural steel of the strength class of
// the hull's (σ_A = 355 MPa here, 460 MPa nominal there): D1 0.0705, D2 1.732, D3 −0.54,
// D4 −0.015, D5 0, reference strain rate 5e-4 s⁻¹. The hull keeps its own strength law.
failure::Params weldox460E() {
  failure::Params f;
  f.model = failure::Model::JohnsonCookDamage;
  f.D1 = 0.0705, f.D2 = 1.732, f.D3 = -0.54, f.D4 = -0.015, f.D5 = 0.0;
  f.strain_rate0 = 5e-4;
  return f;
}

std::vector<Setting> settings() {
  std::vector<Setting> s;
  // The baseline first, the paper's scheme: the case files' own failure model (plastic strain,
  // εf = 0.3) with the kernel form of the solid stress. Each row pins its shell form, whatever
  // the case files' default (case_file.cpp, settleSolidGradient), so that the study stays one
  // factor at a time.
  const auto kernelForm = [](Scene& sc) {
    sc.numerics.solid_gradient = SolidGradient::Kernel;
    sc.numerics.solid_kernel.reset();
  };
  s.push_back(
      {"ef0.3", "plastic strain eps_f 0.3, kernel solid gradient (baseline)", [=](Scene& sc) {
         setFailure(sc, plasticStrain(0.3));
         kernelForm(sc);
       }});
  for (double e : {0.1, 0.2, 0.5})
    s.push_back(
        {fmt::format("ef{:g}", e), fmt::format("plastic strain eps_f {:g}", e), [=](Scene& sc) {
           setFailure(sc, plasticStrain(e));
           kernelForm(sc);
         }});
  s.push_back({"jc_weldox", "JC damage, Weldox 460 E", [=](Scene& sc) {
                 setFailure(sc, weldox460E());
                 kernelForm(sc);
               }});
  s.push_back({"quadratic", "quadratic solid gradient", [](Scene& sc) {
                 setFailure(sc, plasticStrain(0.3));
                 sc.numerics.solid_gradient = SolidGradient::Quadratic;
                 sc.numerics.solid_kernel = sc.numerics.kernel;
               }});
  s.push_back({"wendland", "Wendland C2 kernel", [=](Scene& sc) {
                 setFailure(sc, plasticStrain(0.3));
                 kernelForm(sc);
                 sc.numerics.kernel = KernelKind::WendlandC2;
               }});
  // The shell form that meets the plate's 5 % at 4 particles across
  // (Stability.QuadraticSolidGradientBendsThinPlatesLikeBeams), the case files' default for
  // solids: the quadratic gradient with Wendland C2 for the steel's own pairs, the cubic spline
  // for the water and the products.
  s.push_back({"quadratic_wendland",
               "quadratic solid gradient, Wendland C2 solid pairs (the default)", [](Scene& sc) {
                 setFailure(sc, plasticStrain(0.3));
                 sc.numerics.solid_gradient = SolidGradient::Quadratic;
                 sc.numerics.solid_kernel = KernelKind::WendlandC2;
               }});
  return s;
}

const std::vector<std::string> kHulls = {"single_hull", "double_hull_100"};

// A run's damage metrics at its end (SI or over the charge radius R, as damage.csv).
struct Result {
  std::string hull, setting, label;
  double dx_mm = kNaN, particles = kNaN, steps = kNaN, wall_s = kNaN, energy_drift = kNaN;
  // Of the shell the charge touches (the outer one of the double hull), and the inner shell.
  double K = kNaN, lost = kNaN, H = kNaN, failed = kNaN, K_inner = kNaN, H_inner = kNaN;
  double N_A = kNaN, N_B = kNaN;
  bool reused = false;
  // "done"; "blew up at t = … µs" (the solver's checks stopped it: its metrics are those of the
  // last output); "failed (exit code n)"; "not run".
  std::string status = "not run";
  bool done() const { return status == "done"; }  // reached the end time: charted, judged
};

// A run that blew up leaves its neighbourhood dump (app/run_case.cpp): it would again.
bool blewUp(const fs::path& folder) {
  return fs::exists(folder / "blowup_neighbourhood.csv");
}

// The folder's run used this dx (run_info.toml, after --resolution).
bool ranAtDx(const fs::path& folder, double dx_m) {
  return std::abs(runInfoDx(folder, kNaN) - dx_m) <= 1e-9 * dx_m;
}

bool finishedRun(const fs::path& folder, double dx_m, double end_time_s) {
  const auto damage = readTimeColumns(folder / "damage.csv");
  if (damage.empty() || damage.begin()->second.t.empty()) return false;
  return ranAtDx(folder, dx_m) && damage.begin()->second.t.back() >= end_time_s * (1 - 1e-6);
}

// Whether the run in `folder` stressed its solids as `num` says: its run_info.toml's record, or
// for a run older than that record, its case.toml as it parses now (a run of a case that relied
// on the default then had the kernel form, but reads as today's default: not taken).
bool sameShellForm(const fs::path& folder, const Numerics& num) {
  const std::string recorded = runInfoString(folder, "solid_stress");
  if (!recorded.empty()) return recorded == solidStressName(num);
  try {
    return solidStressName(loadCase((folder / "case.toml").string()).numerics) ==
           solidStressName(num);
  } catch (const std::exception&) {
    return false;
  }
}

// The metrics at `end_time_s` (a run that went on longer is read at that time); the status from
// how far the run got: "done" when its last output reached the end time, else why not.
void readResult(const fs::path& folder, const Scene& scene, double end_time_s, Result& r) {
  const auto damage = readTimeColumns(folder / "damage.csv");
  const ShellNames shells = shellNames(scene);
  auto at = [&](const std::string& column) {
    const auto it = damage.find(column);
    return it == damage.end() ? kNaN : valueAt(it->second, end_time_s);
  };
  const std::string& struck = shells.outer;
  r.K = at("K_" + struck + "_over_R");
  r.lost = at("lost_" + struck + "_over_R");
  r.H = at("H_" + struck + "_over_R");
  r.failed = at("failed_" + struck + "_fraction");
  if (shells.inner != shells.outer) {
    r.K_inner = at("K_" + shells.inner + "_over_R");
    r.H_inner = at("H_" + shells.inner + "_over_R");
  }
  r.N_A = at("N_A_over_R");
  r.N_B = at("N_B_over_R");
  r.particles = runInfoNumber(folder, "particles", kNaN);
  const auto energy = readTimeColumns(folder / "energy.csv");
  if (const auto e = energy.find("total_J_per_m"); e != energy.end() && e->second.v.size() > 1) {
    const double e0 = e->second.v.front(), e1 = valueAt(e->second, end_time_s);
    r.energy_drift = e0 != 0.0 ? (e1 - e0) / std::abs(e0) : kNaN;
  }
  if (const auto st = energy.find("step"); st != energy.end() && !st->second.v.empty())
    r.steps = std::round(valueAt(st->second, end_time_s));
  const double t_last =
      damage.empty() || damage.begin()->second.t.empty() ? 0.0 : damage.begin()->second.t.back();
  r.status = t_last >= end_time_s * (1 - 1e-6) ? "done"
             : blewUp(folder) ? fmt::format("blew up at t = {:.1f} us", t_last * 1e6)
                              : fmt::format("stopped at t = {:.1f} us", t_last * 1e6);
}

bool wanted(const StudyOptions& o, const std::string& name, const std::vector<std::string>& all) {
  // `--only` may name hulls, settings or both: a category not named is not filtered.
  bool any = false;
  for (const std::string& x : all)
    any |= std::find(o.only.begin(), o.only.end(), x) != o.only.end();
  return !any || std::find(o.only.begin(), o.only.end(), name) != o.only.end();
}

// Runs (or finds) one hull × setting × resolution. `rc` gets undex run's exit code (0 when
// nothing ran); 128 + signal means the user stopped it.
Result runOne(const StudyOptions& o, const std::string& hull, const Setting& s, bool baseline,
              double factor, int& rc) {
  rc = 0;
  RunOptions ro;
  ro.output_root = o.output / "damage_runs";
  ro.overwrite = true;  // only unfinished runs get here
  ro.frames = false;
  ro.resolution_factor = factor;
  ro.end_time = o.end_time;
  ro.threads = o.threads;
  Scene scene = loadScene(std::string(UNDEX_SOURCE_DIR) + "/cases/" + hull + ".toml", ro);
  s.apply(scene);
  scene.outputs.vtp = false;  // the study reads damage.csv and energy.csv only
  Result r{hull, s.id, s.label};
  r.dx_mm = scene.numerics.dx_m * 1e3;
  scene.name = fmt::format("{}-{}-dx{:g}mm", hull, s.id, r.dx_mm);
  // The folder's case.toml is the case file as given; say what the study changed on top of it.
  scene.source_text = fmt::format(
                          "# undex study damage ran this case with the setting '{}' ({}) applied "
                          "on top of the case file below (src/app/damage_study.cpp).\n",
                          s.id, s.label) +
                      scene.source_text;
  const fs::path folder = ro.output_root / scene.name;
  // The baseline may come from an earlier plain `undex run` of the case at this dx, if that ran
  // with the baseline's shell form (a run since the case files' default changed did not).
  if (baseline && !o.reuse.empty() &&
      finishedRun(o.reuse / hull, scene.numerics.dx_m, scene.numerics.end_time_s) &&
      sameShellForm(o.reuse / hull, scene.numerics)) {
    fmt::print("undex study damage: {} at dx {:g} mm from {}\n", hull, r.dx_mm,
               (o.reuse / hull).string());
    readResult(o.reuse / hull, scene, scene.numerics.end_time_s, r);
    r.reused = true;
    return r;
  }
  if (finishedRun(folder, scene.numerics.dx_m, scene.numerics.end_time_s) ||
      (blewUp(folder) && ranAtDx(folder, scene.numerics.dx_m))) {
    fmt::print("undex study damage: {} ran before, not run again\n", folder.string());
    readResult(folder, scene, scene.numerics.end_time_s, r);
    r.reused = true;
    return r;
  }
  if (o.collect_only) return r;  // status "not run"
  fmt::print("undex study damage: running {} ({})\n", scene.name, s.label);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    rc = runCase(scene, ro);
  } catch (const std::exception& e) {  // input, particle budget, output: this run, not the study
    r.status = std::string("failed: ") + e.what();
    return r;
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc == kExitDone || rc == kExitBlowUp)
    readResult(folder, scene, scene.numerics.end_time_s, r);
  else
    r.status = fmt::format("failed (exit code {})", rc);
  return r;
}

std::string cell(double v, int digits = 3) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : "—";
}

// The paper's quoted values and the band within which a run counts as reproducing them: ±20 %,
// since the paper's K is "about eight" and its N are read off its Fig. 11 curves.
struct PaperValue {
  std::string hull, metric;
  double value;
  double Result::*field;
};
const std::vector<PaperValue> kPaper = {{"single_hull", "K", 8.0, &Result::K},
                                        {"double_hull_100", "N_A", 2.5, &Result::N_A},
                                        {"double_hull_100", "N_B", 2.0, &Result::N_B}};
constexpr double kReproduceBand = 0.2;

struct Metric {
  std::string id, title;
  double Result::*field;
};
const std::vector<Metric> kMetrics = {
    {"K", "crevasse K (opening) / R", &Result::K},
    {"lost", "lost-material length / R", &Result::lost},
    {"N_A", "deflection N_A / R", &Result::N_A},
    {"N_B", "deflection N_B / R", &Result::N_B},
    {"H", "plastic-zone radius H / R (struck shell)", &Result::H},
    {"failed", "failed fraction of the struck shell", &Result::failed}};

void writeCharts(const StudyOptions& o, const std::vector<Result>& results) {
  for (const std::string& hull : kHulls)
    for (const Metric& m : kMetrics) {
      double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
      for (const Result& r : results)
        if (r.hull == hull && r.done() && std::isfinite(r.*m.field)) {
          x_lo = std::min(x_lo, r.dx_mm), x_hi = std::max(x_hi, r.dx_mm);
          y_lo = std::min(y_lo, r.*m.field), y_hi = std::max(y_hi, r.*m.field);
        }
      if (!std::isfinite(x_lo)) continue;
      for (const PaperValue& p : kPaper)
        if (p.hull == hull && p.metric == m.id)
          y_lo = std::min(y_lo, p.value), y_hi = std::max(y_hi, p.value);
      const double pad = std::max(0.08 * (x_hi - x_lo), 0.1 * x_hi);
      render::LinePlotOptions po{.title = hull + ": " + m.id + " at the end time",
                                 .x_title = "dx",
                                 .x_unit = "mm",
                                 .y_title = m.title,
                                 .y_unit = "-"};
      po.x_range[0] = x_lo - pad, po.x_range[1] = x_hi + pad;
      // Room below and above, so that the paper's line is not drawn on the frame.
      const double y_pad = 0.06 * std::max(y_hi - y_lo, 0.1 * std::abs(y_hi) + 1e-12);
      po.y_range[0] = y_lo - y_pad, po.y_range[1] = y_hi + y_pad;
      render::LinePlot plot(po);
      int colour = 0;
      for (const Setting& s : settings()) {
        render::PlotSeries ps{s.label, {}, {}, false, colour++};
        for (const Result& r : results)
          if (r.hull == hull && r.setting == s.id && r.done() && std::isfinite(r.*m.field))
            ps.x.push_back(r.dx_mm), ps.y.push_back(r.*m.field);
        ps.markers = ps.x.size() < 2;
        if (!ps.x.empty()) plot.addSeries(ps);
      }
      for (const PaperValue& p : kPaper)
        if (p.hull == hull && p.metric == m.id)
          plot.addReference({fmt::format("paper {:g}", p.value),
                             {po.x_range[0], po.x_range[1]},
                             {p.value, p.value},
                             false,
                             -1});
      plot.write(o.output / fmt::format("damage_{}_{}.png", hull, m.id));
    }
}

std::string markdown(const StudyOptions& o, const std::vector<Result>& results) {
  std::string md = "# undex study damage\n\n";
  md += fmt::format(
      "Damage metrics at the end time{} of the single hull and the full-interlayer double hull "
      "(cases/single_hull.toml, cases/double_hull_100.toml), over R = charge radius. One factor "
      "at a time: each setting at the base resolution (dx × {:g}), the baseline (the paper's "
      "scheme: plastic-strain failure at eps_f = 0.3, the kernel form of the solid stress, cubic "
      "spline; the case files' default before undex 0.2.0; today's default is the "
      "quadratic_wendland row) at each resolution. K, lost, H and failed are of the shell the "
      "charge touches (the outer shell of the double hull); K_in and H_in of the double hull's "
      "inner shell. Runs reused from an earlier study or `undex run` have no wall time here.\n\n",
      o.end_time.empty() ? "" : " (" + o.end_time + ")", o.resolution);
  md +=
      "| hull | setting | dx [mm] | status | particles | steps | wall [s] | drift | K | lost | "
      "N_A | N_B | H | failed | K_in | H_in |\n|---|---|---|---|---|---|---|---|---|---|---|---|"
      "---|---|---|---|\n";
  for (const Result& r : results)
    md += fmt::format(
        "| {} | {} | {:g} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} "
        "| {} |\n",
        r.hull, r.label, r.dx_mm, r.status, cell(r.particles, 7), cell(r.steps, 7),
        cell(r.wall_s, 4), cell(r.energy_drift, 2), cell(r.K), cell(r.lost), cell(r.N_A),
        cell(r.N_B), cell(r.H), cell(r.failed, 2), cell(r.K_inner), cell(r.H_inner));
  md += fmt::format(
      "\n## Which settings reproduce the paper\n\nWithin ±{:.0f} % of the paper's single-hull K "
      "≈ 8 (§2.4, Fig. 9) and the full double hull's N_A = 2.5, N_B = 2.0 (Fig. 11): the paper "
      "reads its K as \"about eight\" and its N off curves, so a closer band would claim more "
      "than it gives.\n\n| setting | dx [mm] | single hull K | double hull N_A | double hull N_B "
      "| all three |\n|---|---|---|---|---|---|\n",
      100 * kReproduceBand);
  std::vector<std::pair<std::string, double>> keys;  // (setting, dx) in the order run
  for (const Result& r : results)
    if (std::find(keys.begin(), keys.end(), std::pair{r.setting, r.dx_mm}) == keys.end())
      keys.emplace_back(r.setting, r.dx_mm);
  for (const auto& [setting, dx] : keys) {
    std::string label, row;
    int hits = 0, known = 0;
    for (const PaperValue& p : kPaper) {
      double v = kNaN;
      for (const Result& r : results)
        if (r.setting == setting && r.dx_mm == dx && r.hull == p.hull) {
          label = r.label;
          if (r.done()) v = r.*p.field;  // a blown-up run reproduces nothing
        }
      const bool ok = std::abs(v / p.value - 1.0) <= kReproduceBand;
      known += std::isfinite(v), hits += ok;
      row += std::isfinite(v) ? fmt::format(" {} {} |", cell(v), ok ? "yes" : "no")
                              : " not run or blew up |";
    }
    md += fmt::format("| {} | {:g} |{} {} |\n", label, dx, row,
                      known < 3   ? "—"
                      : hits == 3 ? "**yes**"
                                  : "no");
  }
  md +=
      "\nCharts: damage_<hull>_<metric>.png (x: dx; the paper's value dashed where it quotes "
      "one).\n";
  return md;
}

void finishStudy(const StudyOptions& o, const std::vector<Result>& results) {
  writeCharts(o, results);
  io::writeTextAtomically(o.output / "damage.md", markdown(o, results));
}

}  // namespace

int damageStudy(const StudyOptions& o) {
  const std::vector<Setting> all = settings();
  std::vector<std::string> setting_ids;
  for (const Setting& s : all) setting_ids.push_back(s.id);
  std::vector<Result> results;
  std::string csv =
      "hull,setting,label,dx_mm,particles,steps,wall_s,energy_drift,K,lost,H,failed,K_inner,"
      "H_inner,N_A,N_B,reused,status\n";
  auto record = [&](const Result& r) {
    results.push_back(r);
    csv += fmt::format(
        "{},{},{},{:g},{},{},{:.4g},{:.4g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},"
        "{:.6g},{:.6g},{},{}\n",
        r.hull, r.setting, io::csvCell(r.label), r.dx_mm, r.particles, r.steps, r.wall_s,
        r.energy_drift, r.K, r.lost, r.H, r.failed, r.K_inner, r.H_inner, r.N_A, r.N_B,
        r.reused ? 1 : 0, io::csvCell(r.status));
    // Written after every run, so that an interrupted study keeps what it measured.
    io::writeTextAtomically(o.output / "damage.csv", csv);
  };
  for (const std::string& hull : kHulls) {
    if (!wanted(o, hull, kHulls)) continue;
    for (const Setting& s : all) {
      if (!wanted(o, s.id, setting_ids)) continue;
      // The baseline at every resolution (coarse first: the quick answers first), the other
      // settings at the base resolution.
      std::vector<double> factors = {o.resolution};
      if (&s == &all.front()) {
        factors = o.resolutions;
        if (std::find(factors.begin(), factors.end(), o.resolution) == factors.end())
          factors.push_back(o.resolution);
        std::sort(factors.rbegin(), factors.rend());
      }
      for (double f : factors) {
        int rc = 0;
        record(runOne(o, hull, s, &s == &all.front(), f, rc));
        // Stopped by a signal (Ctrl-C, SIGTERM): its checkpoint is kept in its folder (undex run
        // --resume continues it); the study stops too, with what it has so far.
        if (rc >= 128) {
          finishStudy(o, results);
          return rc;
        }
      }
    }
  }
  finishStudy(o, results);
  fmt::print("undex study: wrote {}, {} and damage_*.png\n", (o.output / "damage.csv").string(),
             (o.output / "damage.md").string());
  return 0;
}

}  // namespace undex::app
