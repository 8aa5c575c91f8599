// See axisymmetric_study.hpp.
#include "app/axisymmetric_study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "analysis/free_field.hpp"
#include "analysis/taylor_bar.hpp"
#include "io/atomic_file.hpp"
#include "render/line_plot.hpp"
#include "verification/problems.hpp"
#include "verification/spherical_charge.hpp"

namespace undex::app {
namespace fs = std::filesystem;
using verification::SphericalFreeFieldProbe;
using verification::SphericalFreeFieldResult;

namespace {

bool selected(const StudyOptions& o, const std::string& part) {
  return o.only.empty() || std::find(o.only.begin(), o.only.end(), part) != o.only.end();
}

std::string casePath(const std::string& name) {
  return std::string(UNDEX_SOURCE_DIR) + "/cases/" + name + ".toml";
}

// One spherical-charge scene as its verification test runs it (h/dx 1.3 as the case; the
// trims and end times of tests/verification/test_spherical_free_field.cpp).
struct SphereScene {
  std::string part;       // --only name
  std::string case_name;  // cases/<case_name>.toml
  double dx_m, end_time_s;
  double max_probe_radius_m;  // probes farther from the charge are left out
  double water_radius_m;      // the water trimmed to this radius; 0: the case's
  // Tells this part's charts (axisymmetric_<case_name><chart_tag>_<r>m.png) from those of
  // another part of the same case.
  std::string chart_tag = "";
};

std::vector<SphereScene> sphereScenes(bool quick) {
  if (quick)
    return {
        {"sphere_1kg", "free_field_sphere_1kg", 10e-3, 3.4e-4, 0.55, 0.65},
        {"sphere_51kg", "free_field_sphere_51kg", 20e-3, 0.9e-3, 1.55, 1.75},
        {"sphere_51kg_fine", "free_field_sphere_51kg", 15e-3, 0.9e-3, 1.55, 1.75, "_fine"},
        {"sphere_1kg_fine", "free_field_sphere_1kg", 7.5e-3, 3.4e-4, 0.55, 0.65, "_fine"},
        {"sphere_1kg_fine_1m", "free_field_sphere_1kg", 10e-3, 6.2e-4, 1.05, 1.1, "_fine_wide"}};
  // 1 kg: the whole case (water to 2.3 m, probes 0.5–2.0 m, to 1.3 ms) at its dx. 51.2 kg: the
  // water to 2.3 m and the end at 1.2 ms hold the 2.0 m probes' decay to p_peak/e (1.14 ms)
  // before the free surface's echo; the 1.5 m probes read the same run. 51.2 kg fine: half that
  // dx (R0/dx 157) for the 1.5 m probes alone, the water to 1.75 m (at 2.5 mm that trim reads
  // the untrimmed run's 1.5 m figures to every printed digit) and the end at 0.9 ms, after their
  // decay to p_peak/e (≈0.84 ms): 9 552 steps, 36 min on 2 cores (README, "A collapsing time
  // step, found and mended", for what stalled it once).
  // 1 kg fine: the 0.5 m probes at the 51.2 kg run's R0/dx (78), trimmed as the
  // 0.5 m test (water to 0.65 m, end 0.34 ms): 0.73 M rings, ~13 min on 2 cores. 1 kg fine at
  // 1 m: the same dx with the 0.5 and 1.0 m probes, the water to 1.1 m and the end at 0.62 ms: the
  // 1.0 m decay to p_peak/e ends at 0.58 ms, the free surface's echo reaches those probes at
  // ~0.60 ms (the charts show the fall); 2.1 M rings, 56 min on 2 cores.
  return {
      {"sphere_1kg", "free_field_sphere_1kg", 5e-3, 1.3e-3, 2.05, 0.0},
      {"sphere_51kg", "free_field_sphere_51kg", 2.5e-3, 1.2e-3, 2.05, 2.3},
      {"sphere_51kg_fine", "free_field_sphere_51kg", 1.25e-3, 0.9e-3, 1.55, 1.75, "_fine"},
      {"sphere_1kg_fine", "free_field_sphere_1kg", 0.675e-3, 3.4e-4, 0.55, 0.65, "_fine"},
      {"sphere_1kg_fine_1m", "free_field_sphere_1kg", 0.675e-3, 6.2e-4, 1.05, 1.1, "_fine_wide"}};
}

std::string pct(double e) {
  return std::isfinite(e) ? fmt::format("{:+.1f} %", 100 * e) : "—";
}

void sphereStudy(const StudyOptions& o, const SphereScene& sc, std::string& md, std::string& csv) {
  const SphericalFreeFieldResult r = verification::freeFieldSphericalCharge(
      casePath(sc.case_name), sc.dx_m, verification::caseMethod(), sc.end_time_s,
      sc.max_probe_radius_m, sc.water_radius_m);
  fmt::print("  {}: {} particles, {} steps, {:.1f} s{}\n", sc.case_name, r.run.particles,
             r.run.steps, r.run.wall_s, r.run.blew_up ? ", BLEW UP" : "");
  std::fflush(stdout);
  md += fmt::format(
      "### {} (W = {:.1f} kg, R0 = {:.4f} m), dx = {:g} mm (R0/dx = {:.1f})\n\n"
      "{} particles, {} steps, {:.0f} s; water {}, end {:g} ms; energy drift {:.1e}{}.\n\n",
      sc.case_name, r.charge_mass_kg, r.charge_radius_m, sc.dx_m * 1e3, r.charge_radius_m / sc.dx_m,
      r.run.particles, r.run.steps, r.run.wall_s,
      sc.water_radius_m > 0.0 ? fmt::format("trimmed to {:g} m", sc.water_radius_m)
                              : std::string("as in the case"),
      sc.end_time_s * 1e3, r.run.energy_drift, r.run.blew_up ? " — the run blew up" : "");
  md +=
      "| probe | r [m] | p_peak [MPa] | 1D | vs 1D | t_a [ms] | 1D | vs 1D | θ [ms] | 1D | vs 1D | "
      "θ_fit [ms] | 1D | vs 1D | Cole p [MPa] | vs Cole | Zamyshlyayev p [MPa] | vs Zam. |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<double, std::vector<const SphericalFreeFieldProbe*>> by_radius;
  for (const SphericalFreeFieldProbe& q : r.probes) {
    by_radius[std::round(q.r_m * 1e3) / 1e3].push_back(&q);
    const double vs_cole = (q.p_peak_pa - q.cole_p_pa) / q.cole_p_pa;
    const double vs_zam = (q.p_peak_pa - q.zam_p_pa) / q.zam_p_pa;
    md += fmt::format(
        "| {} | {:.2f} | {:.1f} | {:.1f} | {} | {:.4f} | {:.4f} | {} | {:.4f} | {:.4f} | {} | "
        "{:.4f} | {:.4f} | {} | {:.1f} | {} | {:.1f} | {} |\n",
        q.name, q.r_m, q.p_peak_pa * 1e-6, q.ref_p_peak_pa * 1e-6, pct(q.peakError()),
        q.t_arrival_s * 1e3, q.ref_t_arrival_s * 1e3, pct(q.arrivalError()), q.theta_s * 1e3,
        q.ref_theta_s * 1e3, pct(q.thetaError()), q.theta_fit_s * 1e3, q.ref_theta_fit_s * 1e3,
        pct(q.thetaFitError()), q.cole_p_pa * 1e-6, pct(vs_cole), q.zam_p_pa * 1e-6, pct(vs_zam));
    csv += fmt::format(
        "{},{},{:.4f},{:g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n",
        sc.case_name, q.name, q.r_m, sc.dx_m, r.run.particles, q.p_peak_pa, q.ref_p_peak_pa,
        q.t_arrival_s, q.ref_t_arrival_s, q.theta_s, q.ref_theta_s, q.theta_fit_s,
        q.ref_theta_fit_s);
  }
  md +=
      "\n1D: the converged 1D spherical Lagrangian solution with the same EOS and programmed burn; "
      "t_a the half-peak point of the front; θ from the peak to the first p_peak/e; θ_fit the "
      "exponential fitted (least squares in ln p) to the samples from the peak to there.\n\n";
  if (r.run.blew_up || by_radius.empty()) return;

  // The 1D histories for the charts at 100 cells per R0: their peaks lie under the converged
  // ones of the table (extrapolated from finer levels) by 2.6 / 3.4 % (51.2 kg at 1.5 / 2.0 m)
  // and 3.2 … 7.7 % (1 kg, 0.5 … 2.0 m; spherical_charge.hpp's convergence table), so a well
  // resolved SPH peak can stand above its chart's 1D curve.
  std::vector<double> radii;
  for (const auto& [rad, qs] : by_radius) radii.push_back(rad);
  verification::SphericalChargeOptions opt;
  opt.keep_histories = true;
  const int cells_per_r0 = o.quick ? 25 : 100;
  const verification::SphericalChargeReference ref = verification::sphericalChargeReference(
      r.charge_mass_kg, radii, sc.end_time_s, cells_per_r0, opt);
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const double rad = radii[k];
    render::LinePlot plot(
        {.title = fmt::format("{:.3g} kg TNT sphere: pressure at {:g} m, dx {:g} mm",
                              r.charge_mass_kg, rad, sc.dx_m * 1e3),
         .x_title = "Time",
         .x_unit = "ms",
         .y_title = "Pressure",
         .y_unit = "MPa"});
    const auto& q0 = *by_radius[rad].front();
    const double t_lo = q0.ref_t_arrival_s - 0.15 * q0.ref_t_arrival_s;
    const double t_hi = std::min(q0.ref_t_arrival_s + 3.0 * q0.ref_theta_s, sc.end_time_s);
    for (const SphericalFreeFieldProbe* q : by_radius[rad]) {
      render::PlotSeries s{"SPH r-z, " + q->name, {}, {}};
      for (std::size_t i = 0; i < q->t_s.size(); ++i)
        if (q->t_s[i] >= t_lo && q->t_s[i] <= t_hi)
          s.x.push_back(q->t_s[i] * 1e3), s.y.push_back(q->p_pa[i] * 1e-6);
      plot.addSeries(s);
    }
    const verification::SphericalProbe& rp = ref.probes[k];
    render::PlotSeries one_d{fmt::format("1D spherical, {} cells/R0", cells_per_r0), {}, {}};
    for (std::size_t i = 0; i < rp.t_s.size(); ++i)
      if (rp.t_s[i] >= t_lo && rp.t_s[i] <= t_hi)
        one_d.x.push_back(rp.t_s[i] * 1e3), one_d.y.push_back(rp.p_pa[i] * 1e-6);
    plot.addSeries(one_d);
    // Cole's exponential from the 1D arrival (his fit gives no arrival time).
    const analysis::EmpiricalPulse cole = analysis::cole(r.charge_mass_kg, rad);
    render::PlotSeries c{"Cole (1948)", {}, {}};
    for (int i = 0; i <= 400; ++i) {
      const double t = t_lo + (t_hi - t_lo) * i / 400.0;
      c.x.push_back(t * 1e3);
      c.y.push_back(analysis::empiricalPressure(cole, q0.ref_t_arrival_s, t) * 1e-6);
    }
    plot.setReference(c);
    const std::string png =
        fmt::format("axisymmetric_{}{}_{:g}m.png", sc.case_name, sc.chart_tag, rad);
    plot.write(o.output / png);
    md += fmt::format("![{}]({})\n\n", png.substr(0, png.size() - 4), png);
  }
}

// The bar's outline, row by row of the initial lattice (a row of particles stays a row): each
// row's largest r + s/2 [mm] against its mean distance behind the impact face [mm]. Binning the
// final positions instead mixes rows where the face is flattened.
render::PlotSeries taylorOutline(const verification::TaylorBarResult& t, double dx_m) {
  struct Row {
    double outer_m = 0.0, distance_sum_m = 0.0;
    int n = 0;
  };
  std::map<long, Row> rows;
  for (std::size_t i = 0; i < t.position_m.size(); ++i) {
    Row& row = rows[std::lround(-t.initial_position_m[i].y() / dx_m - 0.5)];
    row.outer_m = std::max(row.outer_m, t.position_m[i].x() + 0.5 * t.spacing_m[i]);
    row.distance_sum_m += t.shape.face_z_m - t.position_m[i].y();
    ++row.n;
  }
  render::PlotSeries s{fmt::format("SPH r-z, {} across R0", t.across), {}, {}};
  for (const auto& [index, row] : rows) {
    s.x.push_back(row.distance_sum_m / row.n * 1e3);
    s.y.push_back(row.outer_m * 1e3);
  }
  return s;
}

void taylorStudy(const StudyOptions& o, std::string& md, std::string& csv) {
  const analysis::TaylorTest ref = analysis::johnsonCook4340Taylor();
  const std::vector<int> across =
      o.quick ? std::vector<int>{3, 6} : std::vector<int>{6, 12, 24, 48};
  md += fmt::format(
      "### Taylor bar (cases/taylor_bar_4340.toml): 4340 steel at {:g} m/s, L0 = {:g} mm, D0 = "
      "{:g} mm\n\n"
      "Against the recovered specimen of Johnson & Cook (1983), as compiled by Banerjee: L_f = "
      "{:.2f} mm, D_f = {:.2f} mm, W_f (diameter at 0.2 L0 from the face) = {:.2f} mm. Run to "
      "50 µs.\n\n"
      "| across R0 | particles | steps | wall [s] | L_f [mm] | vs test | D_f [mm] | vs test | W_f "
      "[mm] | vs test | energy drift |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
      ref.velocity_m_s, ref.length0_m * 1e3, ref.diameter0_m * 1e3, ref.final_length_m * 1e3,
      ref.face_diameter_m * 1e3, ref.width_at_fifth_m * 1e3);
  render::LinePlot conv({.title = "Taylor bar: error against the specimen",
                         .x_title = "log2 particles across the radius",
                         .x_unit = "-",
                         .y_title = "error",
                         .y_unit = "%"});
  render::LinePlot prof({.title = "Taylor bar: final outline",
                         .x_title = "Distance from the impact face",
                         .x_unit = "mm",
                         .y_title = "Radius",
                         .y_unit = "mm"});
  render::PlotSeries eL{"L_f", {}, {}}, eD{"D_f", {}, {}}, eW{"W_f", {}, {}};
  for (int n : across) {
    const verification::TaylorBarResult t = verification::taylorBar(casePath("taylor_bar_4340"), n);
    const double dL = t.shape.length_m / ref.final_length_m - 1.0;
    const double dD = t.shape.face_diameter_m / ref.face_diameter_m - 1.0;
    const double dW = t.width_at_fifth_m / ref.width_at_fifth_m - 1.0;
    fmt::print("  taylor_bar_4340, {} across: {} particles, {:.1f} s, D_f {}\n", n, t.run.particles,
               t.run.wall_s, t.run.blew_up ? "blew up" : pct(dD));
    std::fflush(stdout);
    md += fmt::format(
        "| {} | {} | {} | {:.0f} | {:.3f} | {} | {:.3f} | {} | {:.3f} | {} | {:.1e} |\n", n,
        t.run.particles, t.run.steps, t.run.wall_s, t.shape.length_m * 1e3, pct(dL),
        t.shape.face_diameter_m * 1e3, pct(dD), t.width_at_fifth_m * 1e3, pct(dW),
        t.run.energy_drift);
    csv += fmt::format("{},{:g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.3g}\n", n,
                       0.5 * ref.diameter0_m / n, t.run.particles, t.shape.length_m,
                       ref.final_length_m, t.shape.face_diameter_m, ref.face_diameter_m,
                       t.width_at_fifth_m, ref.width_at_fifth_m, t.run.energy_drift);
    if (t.run.blew_up) continue;
    const double x = std::log2(double(n));
    eL.x.push_back(x), eL.y.push_back(100 * dL);
    eD.x.push_back(x), eD.y.push_back(100 * dD);
    eW.x.push_back(x), eW.y.push_back(100 * dW);
    prof.addSeries(taylorOutline(t, 0.5 * ref.diameter0_m / n));
  }
  for (render::PlotSeries* s : {&eL, &eD, &eW}) {
    s->markers = s->x.size() < 2;
    if (!s->x.empty()) conv.addSeries(*s);
  }
  // ±5 %: the bound, dashed.
  if (!eD.x.empty()) {
    conv.addReference({"+5 %", {eD.x.front(), eD.x.back()}, {5.0, 5.0}});
    conv.addReference({"-5 %", {eD.x.front(), eD.x.back()}, {-5.0, -5.0}});
  }
  conv.write(o.output / "axisymmetric_taylor_convergence.png");
  // The specimen's three measured points: the face radius, the radius at 0.2 L0 and the rear end
  // at L_f (its radius the undeformed R0).
  prof.addSeries({"specimen: D_f/2, W_f/2, L_f",
                  {0.0, 0.2 * ref.length0_m * 1e3, ref.final_length_m * 1e3},
                  {0.5 * ref.face_diameter_m * 1e3, 0.5 * ref.width_at_fifth_m * 1e3,
                   0.5 * ref.diameter0_m * 1e3},
                  true});
  prof.write(o.output / "axisymmetric_taylor_profile.png");
  md +=
      "\n![axisymmetric_taylor_convergence](axisymmetric_taylor_convergence.png)\n"
      "![axisymmetric_taylor_profile](axisymmetric_taylor_profile.png)\n\n";
}

}  // namespace

int axisymmetricStudy(const StudyOptions& o) {
  const std::string sphere_header =
      "case,probe,r_m,dx_m,particles,p_peak_pa,ref_p_peak_pa,t_arrival_s,ref_t_arrival_s,theta_s,"
      "ref_theta_s,theta_fit_s,ref_theta_fit_s\n";
  const std::string taylor_header =
      "across_r0,dx_m,particles,length_m,ref_length_m,face_diameter_m,ref_face_diameter_m,"
      "width_at_fifth_m,ref_width_at_fifth_m,energy_drift\n";
  // Each part writes its own table and CSV, axisymmetric_<part>.md / .csv.
  std::vector<std::string> parts;
  for (const SphereScene& sc : sphereScenes(o.quick)) {
    parts.push_back(sc.part);
    if (!selected(o, sc.part)) continue;
    std::string md, csv = sphere_header;
    sphereStudy(o, sc, md, csv);
    io::writeTextAtomically(o.output / ("axisymmetric_" + sc.part + ".md"), md);
    io::writeTextAtomically(o.output / ("axisymmetric_" + sc.part + ".csv"), csv);
  }
  parts.push_back("taylor");
  if (selected(o, "taylor")) {
    std::string md, csv = taylor_header;
    taylorStudy(o, md, csv);
    io::writeTextAtomically(o.output / "axisymmetric_taylor.md", md);
    io::writeTextAtomically(o.output / "axisymmetric_taylor.csv", csv);
  }
  // axisymmetric.md: every part's table found in the folder, in order, so that `--only` runs one
  // part again and keeps the others' earlier results.
  std::string md = "## Axisymmetric (r–z) verification (`undex study axisymmetric`)\n\n";
  if (o.quick) md += "Quick settings: coarse, not converged; for the smoke test only.\n\n";
  for (const std::string& part : parts) {
    const fs::path f = o.output / ("axisymmetric_" + part + ".md");
    if (!fs::exists(f)) continue;
    std::ifstream in(f);
    md += std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  io::writeTextAtomically(o.output / "axisymmetric.md", md);
  fmt::print("undex study: wrote {} and axisymmetric_*.png\n",
             (o.output / "axisymmetric.md").string());
  return 0;
}

}  // namespace undex::app
