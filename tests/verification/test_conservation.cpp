// Verification 7: conservation in a 2D free-field run (full model, no symmetry plane, so that
// momentum has nothing to exchange with): mass exact, momentum to round-off, total energy
// (kinetic + internal, the latter including the explosive's chemical energy e0) drift < 0.1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "case/presets.hpp"
#include "sph/simulation.hpp"

using namespace undex;

TEST(Verification, FreeFieldConservesMassMomentumEnergy) {
  const Material tnt = materialPreset("tnt"), water = materialPreset("water");
  Numerics num;
  num.dx_m = 2.5e-3;
  InitialParticles<2> init;
  const double R_charge = 0.02, R_water = 0.12;
  for (double x = -R_water + 0.5 * num.dx_m; x < R_water; x += num.dx_m)
    for (double y = -R_water + 0.5 * num.dx_m; y < R_water; y += num.dx_m) {
      const double r = std::hypot(x, y);
      if (r >= R_water) continue;
      init.x.push_back(Vec2(x, y));
      init.v.push_back(Vec2::Zero());
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(r < R_charge ? 0 : 1);
      init.body.push_back(r < R_charge ? 0 : 1);
    }
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(0.003, 0.0);  // off-centre: an asymmetric blast tests momentum for real
  Simulation<2> sim({tnt, water}, num, init, det);
  const double m0 = sim.totalMass();
  const double E0 = sim.energy().total();
  sim.advanceTo(25e-6);  // the shock is ~5 cm out, still inside the water
  double p_scale = 0.0;  // Σ m|v|: the momentum scale against which round-off is judged
  for (std::size_t i = 0; i < sim.particles().n_real; ++i)
    p_scale += sim.particles().m[i] * sim.particles().v[i].norm();
  const double drift = (sim.energy().total() - E0) / E0;
  const double dp = sim.momentum().norm() / p_scale;
  std::printf(
      "conservation: %zu particles, %ld steps; mass change %.3e, |P|/sum(m|v|) %.3e, "
      "energy drift %.3e (KE now %.3e of E0)\n",
      sim.particles().n_real, sim.stepCount(), sim.totalMass() - m0, dp, drift,
      sim.energy().kinetic_J / E0);
  RecordProperty("energy_drift", std::to_string(drift));
  RecordProperty("momentum_relative", std::to_string(dp));
  // Particle masses never change; the sum is re-ordered by the cell sort, so only its round-off
  // (N·ε ≈ 7e3 × 1.1e-16) can differ.
  EXPECT_NEAR(sim.totalMass(), m0, 1e-12 * m0);
  // Pair-antisymmetric forces: round-off only, ~1e-16 per pair term over ~1e6 pair-steps.
  EXPECT_LT(dp, 1e-10);
  EXPECT_LT(std::abs(drift), 1e-3);              // issue: 0.1 %
  EXPECT_GT(sim.energy().kinetic_J / E0, 0.01);  // the charge really did work on the water
}
