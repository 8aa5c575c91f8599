// The verification problems as functions of resolution and method, shared by the verification
// tests (tests/verification/test_*.cpp) and `undex study` (speed versus accuracy, stability map):
// one problem, one function, each returning its error against the exact solution and its cost.
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "analysis/taylor_bar.hpp"
#include "case/scene.hpp"
#include "materials/material.hpp"

namespace undex::verification {

// The method choices a study varies. Defaults: the solver's defaults, at h/dx = 2 for the 1D
// problems (the lattice gradient sum is exactly 1 there, see test_shock_tubes.cpp).
struct Method {
  std::string name = "default";
  KernelKind kernel = KernelKind::CubicSpline;
  DensityForm density = DensityForm::PaperOwnMass;
  bool density_weighted_stress = true;
  bool adaptive_h = true;  // for the gases / products that expand
  double cfl = 0.3;
  double h_over_dx = 2.0;
  PairPrecision pair_precision = PairPrecision::Float64;
  void applyTo(Numerics& num) const;
};

// The case files' numerics, as `undex run` uses them (h/dx 1.3), not the 1D problems' h/dx 2
// of Method{}: the r–z spheres' runs (tests and `undex study axisymmetric`).
Method caseMethod();

struct ProblemResult {
  double error = NAN;       // the problem's error measure (see each function)
  double band_error = NAN;  // Sod: L1(ρ) in the contact band alone
  double wall_s = 0.0;
  long steps = 0;
  std::size_t particles = 0;
  bool blew_up = false;
  double energy_drift = NAN;     // (E_end − E_0)/|E_0|
  long interpenetrated = 0;      // two-material tubes: particles on the other material's side
  double min_distance_dx = NAN;  // solids: smallest particle distance at the end / dx (pairing)
  double max_gap_dx = NAN;       // solids: largest nearest-neighbour distance / dx (a crack)
};

// Ideal (p_inf = 0) or stiffened gas, adaptive h.
Material gas(const char* name, double gamma, double p_inf = 0.0);
double specificEnergy(double gamma, double p_inf, double rho, double p);

// Sod (1978) at t = 0.2: error = ∫|ρ − ρ_exact| dx over |x| < 0.5 outside the contact band
// (±0.01 around u* t), band_error = the same inside it.
ProblemResult sodTube(int cells_per_unit, const Method& method);

// Stiffened-gas water (1000 kg/m³, 1 GPa) against ideal gas at `gas_density` [kg/m³] and 1e5 Pa,
// t = 0.2 ms: error = (p*_SPH − p*_exact) / p*_exact (signed), p*_SPH the mean pressure of gas
// particles compressed above 2× their initial density.
ProblemResult waterGasTube(int cells_per_unit, const Method& method, double gas_density = 1.0);

// TNT products in the exact CJ state against water at rest (instantaneous burn), t = 4 µs:
// error = (p_water plateau − p_contact exact) / p_contact exact, signed (exact: 15.21 GPa).
ProblemResult cjProductsIntoWater(double dx_m, const Method& method);

// The paper's free field in 2D (cases/free_field.toml at `case_path`: TNT line charge R0 = 0.1 m,
// programmed burn, water disk of 2.5 m, half model) at particle spacing dx_m, to `end_time_s`
// (1.25 ms: the shock has passed 2.0 m, ~1.1 ms): error = mean over the two probes (1.5 m,
// 2.0 m) of |p_peak − p_ref| / p_ref, p_ref the converged 1D cylindrical Lagrangian solution
// (analysis::lineChargeReference, programmed burn: 319.5 / 244.6 MPa); peaks read every 2 µs.
// band_error holds the signed error at 1.5 m alone.
ProblemResult freeFieldLineCharge(const std::string& case_path, double dx_m, const Method& method,
                                  double end_time_s = 1.25e-3);

// A spherical TNT charge in free-field water in r–z (cases/free_field_sphere_51kg.toml,
// cases/free_field_sphere_1kg.toml at `case_path`: numerics.geometry = "axisymmetric", the charge
// the first explosive disk centred on the axis) at particle spacing dx_m, to `end_time_s` (≤ 0:
// the case's end time). Each pressure probe is sampled every `sample_every_s` (≤ 2 µs) and
// measured as the 1D reference is (analysis::measurePulse: peak, arrival at p_peak/2, θ from the
// peak to p_peak/e), against the converged 1D spherical Lagrangian solution of the same charge
// (W = 4/3 π R0³ ρ: 51.2 kg → paperSphericalChargeReference, 1 kg →
// oneKilogramSphericalChargeReference; another mass, or a radius not in the tables, gives NaN
// references) and against Cole and Zamyshlyayev at W. With max_probe_radius_m finite, probes
// farther than that from the charge centre are dropped and, when water_radius_m > 0, every
// non-explosive body is trimmed to a sphere of that radius about the charge (`within`): a
// shorter, smaller run of the near probes (the verification test).
struct SphericalFreeFieldProbe {
  std::string name;
  Vec2 position_m = Vec2::Zero();
  double r_m = NAN;  // from the charge centre
  double p_peak_pa = NAN, t_arrival_s = NAN, theta_s = NAN;
  double theta_fit_s = NAN;  // the exponential fitted to the decay (analysis::PulseMetrics)
  bool peak_passed = false;
  double ref_p_peak_pa = NAN, ref_t_arrival_s = NAN, ref_theta_s = NAN;  // 1D spherical
  double ref_theta_fit_s = NAN;
  double cole_p_pa = NAN, cole_theta_s = NAN, zam_p_pa = NAN, zam_theta_s = NAN;
  double peakError() const { return (p_peak_pa - ref_p_peak_pa) / ref_p_peak_pa; }  // signed
  double arrivalError() const { return (t_arrival_s - ref_t_arrival_s) / ref_t_arrival_s; }
  double thetaError() const { return (theta_s - ref_theta_s) / ref_theta_s; }
  double thetaFitError() const { return (theta_fit_s - ref_theta_fit_s) / ref_theta_fit_s; }
  std::vector<double> t_s, p_pa;  // the sampled history
};
struct SphericalFreeFieldResult {
  ProblemResult run;            // error: mean |peak error| over the probes; band_error: the first's
  double charge_mass_kg = NAN;  // 4/3 π R0³ ρ of the case's charge
  double charge_radius_m = NAN;
  std::vector<SphericalFreeFieldProbe> probes;  // in the case's order
};
SphericalFreeFieldResult freeFieldSphericalCharge(const std::string& case_path, double dx_m,
                                                  const Method& method, double end_time_s = 0.0,
                                                  double max_probe_radius_m = INFINITY,
                                                  double water_radius_m = 0.0,
                                                  double sample_every_s = 1e-6);

// Taylor bar impact in r–z (the r–z issue's verification 3): the case at `case_path`
// (cases/taylor_bar_4340.toml) with `across` particles over the bar's radius, dx = R0 / across
// (R0 = 3.81 mm; multiples of 3 fit L0 and D0 exactly, see the case), run to `end_time_s`
// (50 µs: the bar has stopped, shortest at 20–30 µs) and measured as a recovered specimen:
// analysis::measureTaylorBar with each particle's own r–z cell size (axisymmetricSpacing) and
// the anvil at z = 0, the width W_f by diameterAtHeight at 0.2 L0. run.error: the relative
// error of D_f against Johnson & Cook's specimen (analysis::johnsonCook4340Taylor).
struct TaylorBarResult {
  int across = 0;  // particles across the radius
  ProblemResult run;
  analysis::TaylorBarShape shape;
  double width_at_fifth_m = NAN;
  std::vector<Vec2> position_m;          // the bar's final (r, z) [m]
  std::vector<Vec2> initial_position_m;  // the same particles' (r, z) at t = 0 [m]
  std::vector<double> spacing_m;         // each particle's r–z cell size at the end [m]
};
TaylorBarResult taylorBar(const std::string& case_path, int across, double end_time_s = 50e-6);

// Elastic steel in uniform tension in a box of `across` × `across` particles with mirror walls
// (10 % dilated: p ≈ −15 GPa, which cannot relax), positions jittered by 1 % dx, h/dx = 1.3,
// for 50 µs (≈ 300 acoustic crossings of a particle spacing): the SPH tensile-instability
// regime (Swegle et al. 1995: unstable where p·W'' > 0, here q = dx/h = 0.77 > 2/3).
// error = the smallest particle distance at the end over dx (pairing: clumping particles ≪ 1).
// solid: numerics.solid_gradient (sph/solid_stress.hpp); kernel / solid_kernel: numerics.kernel
// and numerics.solid_kernel.
ProblemResult steelTensionBox(int across, bool artificial_stress, double cfl = 0.3,
                              SolidGradient solid = SolidGradient::Kernel,
                              KernelKind kernel = KernelKind::CubicSpline,
                              std::optional<KernelKind> solid_kernel = std::nullopt);

// A thin elastic steel plate (plane strain) `across` particles thick (t = 8 mm, dx = t/across),
// 10 t long between two mirror planes, set vibrating in its first mode of wavelength L: v_y =
// v0 cos(2πx/L), v0 = 5 m/s (peak bending stress ≈ 0.3 GPa, elastic), until the mode is back
// through zero. error = (t_½ − T/2)/(T/2), t_½ the time the mode's amplitude ∫Σ m v_y cos(kx) dt
// returns to zero, against the half period of the Timoshenko beam (Euler–Bernoulli with the
// first-order shear and rotary inertia correction, κ = 5/6; the exact plane-strain flexural (A0
// Rayleigh–Lamb) period at this kt = 0.63 is 0.38 % shorter): a plate too thinly resolved does not
// bend like a plate. min_distance_dx / max_gap_dx: pairing / a crack opening through the thickness.
// With gradient_correction the velocity gradient is normalised (Numerics::gradient_correction).
// v0: the velocity amplitude [m/s] (50 m/s: peak bending stress ≈ 3 GPa, still elastic here).
// solid: numerics.solid_gradient (sph/solid_stress.hpp); kernel / solid_kernel: numerics.kernel
// and numerics.solid_kernel (the strong pairs' kernel; empty: `kernel`); dt_bound and cfl:
// numerics.solid_dt_bound and numerics.cfl.
ProblemResult steelPlateBending(int across, bool artificial_stress,
                                bool gradient_correction = false, double v0 = 5.0,
                                SolidGradient solid = SolidGradient::Kernel,
                                KernelKind kernel = KernelKind::CubicSpline,
                                std::optional<KernelKind> solid_kernel = std::nullopt,
                                SolidDtBound dt_bound = SolidDtBound::RowSum, double cfl = 0.3);

}  // namespace undex::verification
