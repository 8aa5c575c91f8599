// Free-field underwater explosion (paper §2.2, Fig. 3): pulse metrics of a pressure history and
// the empirical spherical-charge formulas the paper compares with. SI units.
//
// Charge-mass convention: the paper's 2D (plane-strain) model is a line charge, πR²ρ = 51.2 kg
// per metre for R = 0.1 m TNT; the paper puts W = 51.2 kg into the spherical-charge formulas.
// That is a convention, not a like-for-like comparison (a cylindrical wave decays as r^(−1/2),
// a spherical one as r^(−1)); the converged 1D cylindrical solution (lineChargeReference) is the
// like-for-like reference (README, "Reading the paper").
#pragma once
#include <string>
#include <vector>

#include "case/scene.hpp"

namespace undex::analysis {

struct PulseMetrics {
  double p_peak_pa = 0.0;
  double t_peak_s = 0.0;
  // First time p reaches arrival_fraction · p_peak (linear interpolation between samples); the
  // same definition as the 1D reference (src/verification/exact/lagrange1d.hpp).
  double t_arrival_s = 0.0;
  // Decay constant: time from the peak until p first falls to p_peak/e (interpolated); NaN if the
  // history ends before that.
  double theta_s = 0.0;
  // Decay constant as the time constant of the exponential p_peak e^(−(t − t_peak)/θ) fitted
  // (least squares in ln p) to the samples from the peak to that first p_peak/e crossing: what
  // an experimenter fits to a noisy record (Cole 1948, §7; the fit of a hydrophone record's
  // initial decay). A ripple of ±δ on the decay moves the first crossing by about ±δθ, the fit
  // by much less. NaN where theta_s is NaN or fewer than 3 samples lie in the window.
  double theta_fit_s = 0.0;
  // A later sample has fallen below 0.9 p_peak: the peak is behind us, not the end of a history
  // cut off while the pulse still rises (or before it arrived). Without it p_peak and t_arrival
  // mean nothing.
  bool peak_passed = false;
};
// t ascending; non-finite samples are skipped. All NaN for a history without a positive sample.
PulseMetrics measurePulse(const std::vector<double>& t_s, const std::vector<double>& p_pa,
                          double arrival_fraction = 0.5);

struct EmpiricalPulse {
  std::string formula;  // "Zamyshlyayev" or "Cole"
  double p_m_pa = 0.0;  // peak pressure
  double theta_s = 0.0;
  double r_over_r0 = 0.0;  // R / R0, R0 = 0.053 W^(1/3) m the charge radius (TNT)
  bool in_range = true;    // within the range of R/R0 the fit is published for
};
// Zamyshlyayev & Yakovlev (1973), "Dynamic loads in underwater explosion": P_m = 44.1
// (W^(1/3)/R)^1.5 MPa for 6 ≤ R/R0 ≤ 12, 52.4 (W^(1/3)/R)^1.13 MPa for 12 < R/R0 ≤ 240; θ = 0.45 R0
// (R/R0)^0.45 ms (R0 in m) for R/R0 ≤ 30. W in kg of TNT, R in m from the charge centre.
EmpiricalPulse zamyshlyayev(double w_kg, double r_m);
// Cole (1948) with the constants of Geers & Hunter, JASA 111 (2002) 1584: P_m = 52.4
// (W^(1/3)/R)^1.13 MPa, θ = 0.084 W^(1/3) (W^(1/3)/R)^(−0.23) ms; published for about 3.4 to
// 138 MPa (in_range tests P_m).
EmpiricalPulse cole(double w_kg, double r_m);
// p(t) = p_m exp(−(t − t_a)/θ) for t ≥ t_a, 0 before (the exponential pulse of both formulas).
double empiricalPressure(const EmpiricalPulse& e, double t_arrival_s, double t_s);

// Mass per unit length of a cylindrical charge of radius r and density rho: π r² ρ [kg/m].
double lineChargeMassPerLength(double radius_m, double density_kg_m3);

// The scene's charge: the first explosive disk body (centre, radius, density), else the
// detonation point with the case's charge radius and no density (found = false).
struct LineCharge {
  bool found = false;
  Vec2 center_m = Vec2::Zero();
  double radius_m = 0.0;
  double density_kg_m3 = 0.0;
  double massPerLength() const;  // π R² ρ [kg/m]; 0 when not found
};
LineCharge lineChargeOf(const Scene& scene);

// Peak pressure of the converged 1D cylindrical Lagrangian solution for the paper's free field
// (TNT line charge R0 = 0.1 m, Mie–Grüneisen water of the `water` preset; computed by
// src/verification/exact, `exact_report --converge`), at the probe radii 1.5 m and 2.0 m.
struct LineChargeReference {
  double r_m;
  double p_peak_instantaneous_pa;
  double p_peak_programmed_pa;
};
// The table for r = 1.5 m and 2.0 m. A radius not in the table gives NaN.
LineChargeReference lineChargeReference(double r_m);

}  // namespace undex::analysis
