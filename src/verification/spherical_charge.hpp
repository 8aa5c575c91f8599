// The converged 1D spherical reference for a spherical TNT charge in free-field water: the
// like-for-like reference that an axisymmetric SPH run of a spherical charge is compared with
// (the plane-strain model's line charge has its own, analysis::lineChargeReference).
//
// The run is the 1D spherical Lagrangian hydrocode of src/verification/exact/lagrange1d.hpp with
// the equations of state of the `tnt` and `water` presets (src/case/presets.cpp): a TNT sphere of
// radius R0 = (3W / (4π ρ_TNT))^(1/3), centrally initiated programmed burn, water at rest at
// (ρ0, e = 0, p = 0) out to a free surface, uniform cells (dr = R0 / cells_per_charge_radius in
// the charge and in the water) — the settings of the line-charge reference (`exact_report
// --converge`: same cell size in products and water, cfl 0.7, q_quad 1.5, q_lin 0.3, no
// cavitation cut-off, arrival at p_peak/2, θ from the peak to p_peak/e).
//
// Hopkinson (cube-root) scaling: with the same cells per charge radius, the run is
// scale-invariant (the EOS, the artificial viscosity and the burn have no length scale), so p at
// the scaled distance r / W^(1/3) is the same for every W and times scale with W^(1/3).
//
// Convergence study (peak pressure [MPa] against N = cells per R0; t_end 1.25 ms for 51.2 kg,
// 1.3 ms for 1 kg; the peak rises with N, the smeared shock clipping it):
//   W [kg]  r [m]  R/R0    N=25    N=50   N=100   N=200   N=400   N=800   converged
//   51.2    1.5     7.7  160.95  166.23  169.54  171.52  172.64  173.28   174.1 ± 0.1
//   51.2    2.0    10.2  109.84  114.31  117.14  118.87  119.90  120.50   121.2 ± 0.1
//   1       0.5     9.5  121.11  125.82  128.80  130.63  131.71     —     133.0 ± 0.3
//   1       1.0    19.0   49.00   51.65   53.46   54.63   55.36     —      56.3 ± 0.2
//   1       1.5    28.5   29.08   30.93   32.25   33.14   33.72     —      34.5 ± 0.2
//   1       2.0    37.9   20.15   21.57   22.62   23.35   23.83     —      24.5 ± 0.2
// Successive differences shrink by 0.56–0.63 per doubling (51.2 kg) and 0.59–0.74 (1 kg, the far
// probes slowest: a weak shock is smeared over more cells by the linear viscosity), the ratio
// falling with N. "converged": between the Richardson estimate with the last measured ratio
// (an upper bound while the ratio falls) and the one with ratio 0.5 (first order). N = 800 is
// 0.5–0.6 % below it (51.2 kg), N = 400 0.8–1.1 % (51.2 kg) and 1.0–2.7 % (1 kg). Arrival
// times change by < 0.05 % and θ by < 0.3 % from N = 100 on. Cost here (one core): 51.2 kg
// 0.2 / 0.6 / 2.4 s at N = 25 / 50 / 100; 1 kg ~2 / ~10 s at N = 25 / 50 (growing as N²).
// The reference: the converged values, paperSphericalChargeReference and
// oneKilogramSphericalChargeReference; a single run for the SPH comparison: N ≥ 400 (≤ 1.1 %
// low at the paper charge's probes).
//
// tests/verification/test_spherical_reference.cpp checks the scaling, the convergence, the
// similitude fits of Cole and of Zamyshlyayev & Yakovlev, and the far-field spreading.
#pragma once
#include <limits>
#include <vector>

#include "verification/exact/lagrange1d.hpp"

namespace undex::verification {

struct SphericalChargeOptions {
  exact::BurnModel burn = exact::BurnModel::kProgrammed;  // as the SPH runs (and problems.cpp)
  // Water cut-off [Pa]; −∞ as the line-charge reference. The water preset's −1e5 Pa changes
  // nothing in the two scenes of the tests (metrics identical at N = 25: the free field has no
  // tension that deep before t_end).
  double p_cavitation_pa = -std::numeric_limits<double>::infinity();
  bool keep_histories = false;  // return p(t) at each probe
  int record_every = 1;         // thinning of the returned histories (metrics use every step)
  // Bound on the speeds beyond the outermost probe r_max, in units of the water's c0: the shock
  // running out to the free surface and its echo running back. 0 picks the default, 1.2 (the
  // shock speed U and the echo's inward speed c − u on the water Hugoniot stay below 1.2 c0 up to
  // ~300 MPa; see spherical_charge.cpp). The surface is placed so that no echo reaches r_max
  // before t_end (checked after the run from the shock's measured arrival near the surface, see
  // t_echo_s; the run is repeated with a larger domain if not).
  double outer_margin = 0.0;
};

struct SphericalProbe {
  double r_m = 0.0;
  double p_peak_pa = 0.0;
  double t_peak_s = 0.0;
  double t_arrival_s = 0.0;       // first p ≥ p_peak / 2, linearly interpolated
  double theta_s = 0.0;           // peak to p_peak / e, NaN if not reached by t_end
  std::vector<double> t_s, p_pa;  // only with keep_histories
};

struct SphericalChargeReference {
  double charge_mass_kg = 0.0;
  double charge_radius_m = 0.0;  // R0
  double outer_radius_m = 0.0;   // free surface
  double dr_m = 0.0;
  double t_end_s = 0.0;
  int cells = 0;
  long steps = 0;
  double wall_s = 0.0;
  double energy_error = 0.0;  // (E_end − E_0) / E_0, round-off for the compatible scheme
  // The earliest time the shock can reach the free surface (its arrival, p_peak/2, at a watch
  // probe inside it plus the rest of the way at outer_margin · c0) and the earliest time the
  // surface's echo can reach the outermost probe (t_outer + (R_out − r_max) / (outer_margin ·
  // c0)). Infinite when the shock has not reached the watch probe by t_end. t_echo_s > t_end_s:
  // the probes saw free field only.
  double t_outer_arrival_s = std::numeric_limits<double>::infinity();
  double t_echo_s = std::numeric_limits<double>::infinity();
  std::vector<SphericalProbe> probes;  // in the order of probe_radii_m
};

// Converged pulse of the 1D spherical charge at one probe (tabulated from the study above).
struct SphericalPulse {
  double r_m;
  double p_peak_pa;    // the "converged" column above
  double t_arrival_s;  // finest level (N = 800 / 400 for 51.2 / 1 kg)
  double theta_s;      // finest level
  // The decay constant of the exponential fitted to the decay (analysis::PulseMetrics
  // theta_fit_s) at N = 400 (51.2 kg) / 200 (1 kg), from SphericalReference.
  // DISABLED_DecayFitConvergence: 51.2 kg 0.20946 / 0.20993 / 0.21026 ms at 1.5 m and 0.23015 /
  // 0.23056 / 0.23091 ms at 2.0 m for N = 100 / 200 / 400 (rising 0.2 % per doubling, so
  // ≤ 0.4 % below the limit); 1 kg within 0.2 % between N = 100 and 200 at every probe.
  double theta_fit_s;
};
// The paper's charge as a sphere, W = 51.2 kg (R0 = 0.1957 m), programmed burn, at r = 1.5 m and
// 2.0 m; any other radius gives NaN.
SphericalPulse paperSphericalChargeReference(double r_m);
// W = 1 kg (R0 = 0.0527 m), programmed burn, at r = 0.5, 1.0, 1.5 and 2.0 m; otherwise NaN.
SphericalPulse oneKilogramSphericalChargeReference(double r_m);

// Radius of a TNT sphere of mass W [kg] at density ρ [kg/m³]: (3W / (4πρ))^(1/3) [m].
double sphereRadius(double mass_kg, double density_kg_m3);
// Mass of a sphere of radius R and density ρ, 4/3 π R³ ρ [kg].
double sphereMass(double radius_m, double density_kg_m3);
// The tabulated reference for a charge of W kg (51.2 kg or 1 kg, within 1 %) at r; NaNs otherwise.
SphericalPulse tabulatedSphericalChargeReference(double charge_mass_kg, double r_m);

// Runs the 1D spherical charge: W kg of TNT (preset density, R0 from it), probes at the radii
// from the centre (each > R0), until t_end, with cells_per_charge_radius cells across R0 (the
// water cells as large). Throws std::invalid_argument for a probe inside the charge or a
// non-positive mass / time / resolution.
SphericalChargeReference sphericalChargeReference(double charge_mass_kg,
                                                  std::vector<double> probe_radii_m, double t_end_s,
                                                  int cells_per_charge_radius,
                                                  const SphericalChargeOptions& options = {});

}  // namespace undex::verification
