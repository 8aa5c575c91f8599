// Equations of state: reference states, limits and the sound speed against a finite-difference
// isentropic derivative c² = ∂p/∂ρ|_e + p/ρ² ∂p/∂e|_ρ (exact identity, FD error ~1e-6 relative).
#include <gtest/gtest.h>

#include <cmath>

#include "materials/eos/eos.hpp"

using namespace undex::eos;

template <class E>
double fdSoundSpeed2(const E& eos, double rho, double e) {
  const double dr = 1e-6 * rho, de = 1e-6 * std::max(std::abs(e), 1e3);
  const double dpdr =
      (eos.evaluate(rho + dr, e).pressure_pa - eos.evaluate(rho - dr, e).pressure_pa) / (2 * dr);
  const double dpde =
      (eos.evaluate(rho, e + de).pressure_pa - eos.evaluate(rho, e - de).pressure_pa) / (2 * de);
  const double p = eos.evaluate(rho, e).pressure_pa;
  return dpdr + p / (rho * rho) * dpde;
}

TEST(Eos, IdealGas) {
  IdealGas g{1.4};
  const auto s = g.evaluate(1.0, 2.5);
  EXPECT_DOUBLE_EQ(s.pressure_pa, 1.0);
  EXPECT_NEAR(s.sound_speed2, 1.4, 1e-12);
}

TEST(Eos, StiffenedGasSoundSpeed) {
  StiffenedGas w{4.4, 6e8};
  const double rho = 1000, e = (1e5 + 4.4 * 6e8) / (3.4 * rho);  // p = 1 bar
  EXPECT_NEAR(w.evaluate(rho, e).pressure_pa, 1e5, 1e-3);
  EXPECT_NEAR(w.evaluate(rho, e).sound_speed2, fdSoundSpeed2(w, rho, e),
              1e-5 * w.evaluate(rho, e).sound_speed2);
}

TEST(Eos, MieGruneisenReferenceAndHugoniot) {
  MieGruneisen w{1000, 1647, 1.921, 0.35};
  EXPECT_NEAR(w.evaluate(1000, 0).pressure_pa, 0.0, 1e-6);
  EXPECT_NEAR(std::sqrt(w.evaluate(1000, 0).sound_speed2), 1647.0, 1e-6);
  // On the Hugoniot (e = e_H) the pressure is ρ0 Us up with Us = c0 + s up (exact relation).
  const double up = 800.0, Us = 1647 + 1.921 * up;
  const double rho = 1000 * Us / (Us - up);
  const double pH = 1000 * Us * up;
  const double eH = 0.5 * up * up;
  EXPECT_NEAR(w.evaluate(rho, eH).pressure_pa, pH, 1e-8 * pH);
  for (double r : {980.0, 1000.0, 1200.0, 1500.0})
    EXPECT_NEAR(w.evaluate(r, 1e4).sound_speed2, fdSoundSpeed2(w, r, 1e4),
                1e-5 * w.evaluate(r, 1e4).sound_speed2)
        << r;
}

TEST(Eos, JwlTntSoundSpeedAndExpansion) {
  Jwl t;
  for (double r : {2200.0, 1630.0, 800.0, 100.0})
    EXPECT_NEAR(t.evaluate(r, t.e0).sound_speed2, fdSoundSpeed2(t, r, t.e0),
                1e-5 * t.evaluate(r, t.e0).sound_speed2)
        << r;
  // Far expansion: the ideal-gas tail p → ω ρ e.
  const double rho = 1.0;
  EXPECT_NEAR(t.evaluate(rho, 1e6).pressure_pa, 0.3 * rho * 1e6, 1e-3 * 0.3e6);
  // At (ρ0, E0) "instantaneous detonation" sits at ~8.4 GPa, well under P_CJ = 21 GPa
  // (PHYSICS_REFS: under half).
  const double p0 = t.evaluate(t.rho0, t.e0).pressure_pa;
  EXPECT_GT(p0, 7e9);
  EXPECT_LT(p0, 0.5 * t.p_cj_pa);
}
