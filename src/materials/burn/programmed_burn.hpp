// Programmed burn of a high explosive: when each particle lights and how much of its detonation
// products' pressure it carries. The paper gives no burn model; this is the standard one of
// hydrocodes, LS-DYNA's *MAT_HIGH_EXPLOSIVE_BURN (Giroux 1973; Wilkins 1969), with the detonation
// front running from the detonation point at the detonation speed D. Against the 1D Lagrangian
// code's same burn (tests/verification/test_detonation.cpp): products' peak 21.8 vs 21.9–22.0 GPa;
// the water shock it drives moves by −1…+3 % for widths 0.5…6 h (README, "Programmed burn and the
// water shock").
#pragma once
#include <algorithm>

namespace undex::burn {

struct ProgrammedBurn {
  double D_m_s = 6930.0;     // detonation speed
  double p_cj_pa = 21.0e9;   // Chapman–Jouguet pressure
  double rho0_kg_m3 = 1630;  // unreacted density
  double width_h = 1.5;      // burn-front width in initial smoothing lengths

  // Lighting time t_L = |x − x_det|/D of a particle `distance_m` from the detonation point.
  double lightingTime(double distance_m) const { return distance_m / D_m_s; }

  // Burn fraction F = max(F_time, F_vol) in [0, 1]: F_time = (t − t_L) D/(w h0) once lit,
  // F_vol = (1 − V)/(1 − V_CJ) with V = ρ0/ρ and V_CJ = 1 − P_CJ/(ρ0 D²) (the volumetric or "beta"
  // term: without it the unreacted explosive, at p = 0, is crushed ahead of the front and lights at
  // twice ρ0). Before its lighting time only F_vol counts. The products' pressure is F·p_JWL.
  double fraction(double t_s, double light_time_s, double h0_m, double rho_kg_m3) const {
    const double f_time = (t_s - light_time_s) * D_m_s / (width_h * h0_m);
    const double v_cj = 1.0 - p_cj_pa / (rho0_kg_m3 * D_m_s * D_m_s);
    const double f_vol = (1.0 - rho0_kg_m3 / rho_kg_m3) / (1.0 - v_cj);
    if (light_time_s > t_s) return std::clamp(f_vol, 0.0, 1.0);
    return std::clamp(std::max(f_time, f_vol), 0.0, 1.0);
  }
};

}  // namespace undex::burn
