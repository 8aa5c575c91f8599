#include "verification/spherical_charge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <variant>

#include "case/presets.hpp"

namespace undex::verification {
namespace {
// Default outer_margin. Beyond the outermost probe two signals matter: the shock, running out at
// U = c0 + s·u, and the free surface's echo, a rarefaction running back in at c − u in the
// shocked water. On the water preset's Hugoniot (Mie–Grüneisen, c0 1647 m/s, s 1.921, Γ0 0.35)
// U = 1.066 / 1.126 / 1.153 c0 and c − u = 1.063 / 1.120 / 1.146 c0 at 100 / 200 / 250 MPa: 1.2
// bounds both wherever the shock beyond the outermost probe is below ~300 MPa (U = 1.180 c0,
// c − u = 1.171 c0 there). The scenes here: ≤ 125 MPa at the outermost probe.
constexpr double kDefaultOuterMargin = 1.2;
}  // namespace

double sphereMass(double radius_m, double density_kg_m3) {
  return 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m * density_kg_m3;
}

SphericalPulse tabulatedSphericalChargeReference(double charge_mass_kg, double r_m) {
  if (std::abs(charge_mass_kg - 51.2) < 0.01 * 51.2) return paperSphericalChargeReference(r_m);
  if (std::abs(charge_mass_kg - 1.0) < 0.01) return oneKilogramSphericalChargeReference(r_m);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return SphericalPulse{r_m, nan, nan, nan, nan};
}

double sphereRadius(double mass_kg, double density_kg_m3) {
  return std::cbrt(3.0 * mass_kg / (4.0 * std::numbers::pi * density_kg_m3));
}

SphericalChargeReference sphericalChargeReference(double charge_mass_kg,
                                                  std::vector<double> probe_radii_m, double t_end_s,
                                                  int cells_per_charge_radius,
                                                  const SphericalChargeOptions& options) {
  if (!(charge_mass_kg > 0.0) || !(t_end_s > 0.0) || cells_per_charge_radius < 1)
    throw std::invalid_argument("sphericalChargeReference: mass, t_end and cells must be > 0");
  const Material tnt = materialPreset("tnt"), water = materialPreset("water");
  const auto* jwl = std::get_if<eos::Jwl>(&tnt.eos);
  const auto* mg = std::get_if<eos::MieGruneisen>(&water.eos);
  if (!jwl || !mg)
    throw std::invalid_argument("sphericalChargeReference: presets are not JWL / Mie-Gruneisen");

  SphericalChargeReference ref;
  ref.charge_mass_kg = charge_mass_kg;
  ref.charge_radius_m = sphereRadius(charge_mass_kg, tnt.density0_kg_m3);
  ref.dr_m = ref.charge_radius_m / cells_per_charge_radius;
  ref.t_end_s = t_end_s;
  double r_max = ref.charge_radius_m;
  for (double r : probe_radii_m) {
    if (!(r > ref.charge_radius_m))
      throw std::invalid_argument("sphericalChargeReference: probe inside the charge");
    r_max = std::max(r_max, r);
  }
  const double margin = options.outer_margin > 0.0 ? options.outer_margin : kDefaultOuterMargin;
  const double c0 = mg->c0;

  // One run with the free surface `water_cells` cells beyond the charge.
  auto run = [&](int water_cells) {
    SphericalChargeReference out = ref;
    out.outer_radius_m = ref.charge_radius_m + water_cells * ref.dr_m;
    exact::LagrangeConfig cfg;
    cfg.geometry = exact::Geometry::kSpherical;
    cfg.burn = options.burn;
    cfg.t_end = t_end_s;
    cfg.record_every = options.keep_histories ? std::max(options.record_every, 1) : 1 << 30;
    cfg.probe_radii = probe_radii_m;
    // The last probe watches the shock's approach to the free surface, 40 cells inside it (out
    // of the surface's relief until the shock, smeared over up to a few tens of cells by the
    // linear viscosity when weak, is nearly there), halfway out from r_max at most.
    const double r_watch =
        std::max(out.outer_radius_m - 40.0 * ref.dr_m, 0.5 * (r_max + out.outer_radius_m));
    cfg.probe_radii.push_back(r_watch);
    exact::Region charge;
    charge.eos = *jwl;
    charge.r_outer = ref.charge_radius_m;
    charge.cells = cells_per_charge_radius;
    charge.rho = tnt.density0_kg_m3;
    charge.e = tnt.e0_J_kg;
    charge.explosive = true;
    exact::Region w;
    w.eos = *mg;
    w.r_outer = out.outer_radius_m;
    w.cells = water_cells;
    w.rho = water.density0_kg_m3;
    w.e = water.e0_J_kg;
    w.p_min = options.p_cavitation_pa;
    cfg.regions = {charge, w};
    out.cells = charge.cells + w.cells;

    const exact::LagrangeResult res = exact::runLagrange1D(cfg);
    out.steps = res.steps;
    out.wall_s = res.wall_seconds;
    out.energy_error = (res.energy_final - res.energy_initial) / res.energy_initial;
    const std::size_t n = res.probes.size() - 1;
    double p_smallest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      const exact::ProbeHistory& h = res.probes[k];
      SphericalProbe p;
      p.r_m = h.r;
      p.p_peak_pa = h.p_peak;
      p.t_peak_s = h.t_peak;
      p.t_arrival_s = h.t_arrival;
      p.theta_s = h.theta;
      if (options.keep_histories) p.t_s = h.t, p.p_pa = h.p;
      p_smallest = std::min(p_smallest, h.p_peak);
      out.probes.push_back(std::move(p));
    }
    // The shock has reached the watch probe once its peak there is a sizeable fraction of the
    // probes' (the free-field decay from r_max to R_out is far less than a factor 10, and the
    // smeared shock's precursor far below 10 %). From there it needs (R_out − r_watch) / U to
    // the surface and the echo (R_out − r_max) / (c − u) back to r_max, both speeds below
    // margin · c0.
    const exact::ProbeHistory& watch = res.probes[n];
    if (watch.p_peak > 0.1 * (n > 0 ? p_smallest : 0.0) && watch.p_peak > 0.0) {
      out.t_outer_arrival_s = watch.t_arrival + (out.outer_radius_m - r_watch) / (margin * c0);
      out.t_echo_s = out.t_outer_arrival_s + (out.outer_radius_m - r_max) / (margin * c0);
    }
    return out;
  };
  // The echo reaches r_max at t_a(r_max) + 2 (R_out − r_max) / (margin · c0) at the earliest, and
  // the shock's arrival there is later than (r_max − 5 R0) / c0: the shock runs ahead of a sound
  // wave from the charge's surface by ~1.5 R0 at 10 R0 and ~2.5 R0 at 40 R0 (the runs here), a
  // gain growing only logarithmically with r. Should that still be short (t_echo ≤ t_end), the
  // run is repeated with a surface that no echo can reach in time whatever the arrival time.
  auto cells_for = [&](double t_free) {
    return static_cast<int>(std::ceil(
        (r_max + 0.5 * margin * c0 * std::max(t_free, 0.0) - ref.charge_radius_m) / ref.dr_m +
        10.0));
  };
  const double t_low = (r_max - 5.0 * ref.charge_radius_m) / c0;
  SphericalChargeReference out = run(cells_for(t_end_s - std::max(t_low, 0.0)));
  if (!(out.t_echo_s > t_end_s)) out = run(cells_for(t_end_s));
  return out;
}

}  // namespace undex::verification

namespace undex::verification {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
SphericalPulse lookup(const SphericalPulse* table, std::size_t n, double r) {
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(r - table[k].r_m) < 1e-9) return table[k];
  return {r, kNaN, kNaN, kNaN, kNaN};
}
}  // namespace

SphericalPulse paperSphericalChargeReference(double r) {
  static const SphericalPulse table[] = {{1.5, 174.1e6, 0.63018e-3, 0.21477e-3, 0.21026e-3},
                                         {2.0, 121.2e6, 0.90777e-3, 0.23619e-3, 0.23091e-3}};
  return lookup(table, 2, r);
}

SphericalPulse oneKilogramSphericalChargeReference(double r) {
  static const SphericalPulse table[] = {{0.5, 133.0e6, 0.22281e-3, 0.06206e-3, 0.06061e-3},
                                         {1.0, 56.3e6, 0.51014e-3, 0.07704e-3, 0.07512e-3},
                                         {1.5, 34.5e6, 0.80484e-3, 0.08615e-3, 0.08395e-3},
                                         {2.0, 24.5e6, 1.10242e-3, 0.09254e-3, 0.09021e-3}};
  return lookup(table, 4, r);
}

}  // namespace undex::verification
