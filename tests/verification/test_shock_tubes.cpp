// Verification 1 and 2: shock tubes against exact Riemann solutions (Toro 2009, ch. 4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "riemann.hpp"
#include "tube1d.hpp"

using namespace undex;
using namespace undex::verification;

namespace {

Material gas(const char* name, double gamma, double p_inf = 0.0) {
  Material m;
  m.name = name;
  if (p_inf == 0.0)
    m.eos = eos::IdealGas{gamma};
  else
    m.eos = eos::StiffenedGas{gamma, p_inf};
  m.adaptive_h = true;  // gases expand and compress by large factors
  return m;
}

double specificEnergy(double gamma, double p_inf, double rho, double p) {
  return (p + gamma * p_inf) / ((gamma - 1.0) * rho);
}

struct SodResult {
  double l1_density = NAN;
  bool blew_up = false;
};

// Sod (1978): (ρ, u, p) = (1, 0, 1) | (0.125, 0, 0.1), γ = 1.4, t = 0.2, interface at x = 0,
// mirror walls at ±0.8 (no wave reaches them by t = 0.2). Equal spacing: masses differ by 8×.
SodResult runSod(int cells_per_unit, DensityForm form, bool density_weighted = true) {
  std::vector<Material> mats = {gas("left", 1.4), gas("right", 1.4)};
  Numerics num;
  num.dx_m = 1.0 / cells_per_unit;
  num.density = form;
  num.density_weighted_stress = density_weighted;
  num.adaptive_h_max_ratio = 4.0;
  num.symmetry = {{0, -0.8}, {0, 0.8}};
  auto init = layTube({{-0.8, 0.0, 0, 1.0, specificEnergy(1.4, 0, 1.0, 1.0), 0.0},
                       {0.0, 0.8, 1, 0.125, specificEnergy(1.4, 0, 0.125, 0.1), 0.0}},
                      num.dx_m);
  SodResult res;
  try {
    Simulation<1> sim(mats, num, init);
    sim.advanceTo(0.2);
    const auto exact = exact::solveRiemann({1.0, 0.0, 1.0, 1.4}, {0.125, 0.0, 0.1, 1.4});
    const Profile pr = profileOf(sim);
    double err = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < pr.x.size(); ++k)
      if (std::abs(pr.x[k]) < 0.5) {
        err += std::abs(pr.rho[k] - exact.sample(pr.x[k] / sim.time()).rho);
        ++count;
      }
    res.l1_density = err / count;  // mean |ρ − ρ_exact| over [−0.5, 0.5] (unit length)
  } catch (const SolverError&) {
    res.blew_up = true;
  }
  return res;
}

}  // namespace

TEST(Verification, SodShockTubePaperFormulation) {
  const SodResult coarse = runSod(400, DensityForm::PaperOwnMass);
  const SodResult fine = runSod(800, DensityForm::PaperOwnMass);
  const SodResult finer = runSod(1600, DensityForm::PaperOwnMass);
  ASSERT_FALSE(coarse.blew_up || fine.blew_up || finer.blew_up);
  const double rate1 = std::log2(coarse.l1_density / fine.l1_density);
  const double rate2 = std::log2(fine.l1_density / finer.l1_density);
  std::printf("Sod L1(rho): dx=1/400 %.5f, 1/800 %.5f, 1/1600 %.5f; observed rates %.2f, %.2f\n",
              coarse.l1_density, fine.l1_density, finer.l1_density, rate1, rate2);
  RecordProperty("l1_400", std::to_string(coarse.l1_density));
  RecordProperty("l1_800", std::to_string(fine.l1_density));
  RecordProperty("l1_1600", std::to_string(finer.l1_density));
  // Bound: SPH with artificial viscosity smears each of the three jumps (total Δρ ≈ 0.87) over
  // ~3h ≈ 4 dx; at dx = 1/400 that alone gives L1 ≈ 0.87·4/400 ≈ 0.009.
  EXPECT_LT(coarse.l1_density, 0.009);
  // The error must fall as dx halves. It falls slowly (rate ≈ 0.1–0.2, not the ≈ 1 of a
  // converging shock-capturing scheme) because the continuity-equation density drifts from the
  // particle-spacing density while particles cross the shock: a resolution-independent plateau
  // error of ~3 % in ρ behind the shock (see the closing note of issue 2).
  EXPECT_LT(fine.l1_density, coarse.l1_density);
  EXPECT_LT(finer.l1_density, fine.l1_density);
}

TEST(Verification, SodStandardFormulationAtEqualSpacingFails) {
  // Recorded finding, not a tolerance: at density ratio 8 on a uniform lattice classic standard
  // SPH (Σ m_j continuity, Monaghan's own-stress momentum) blows up: the high-density-ratio
  // failure that the paper's Eq. 6 removes.
  const SodResult standard = runSod(400, DensityForm::StandardSumMj, false);
  std::printf("Sod standard form at equal spacing: %s\n", standard.blew_up ? "blew up" : "ran");
  EXPECT_TRUE(standard.blew_up);
}

namespace {

struct WaterGasResult {
  double p_star_air = NAN;
  bool blew_up = false;
};

// Water–gas tube (Saurel & Abgrall 1999 style): stiffened-gas water (γ 4.4, p∞ 600 MPa) at
// 1000 kg/m³ and 1 GPa against air (γ 1.4) at 1 kg/m³ and 1e5 Pa: density ratio 1000.
WaterGasResult runWaterGas(DensityForm form, bool density_weighted, double t_end) {
  std::vector<Material> mats = {gas("water", 4.4, 6e8), gas("air", 1.4)};
  Numerics num;
  num.dx_m = 1.0 / 400;
  num.density = form;
  num.density_weighted_stress = density_weighted;
  num.adaptive_h_max_ratio = 4.0;
  num.symmetry = {{0, -1.0}, {0, 1.0}};
  auto init = layTube({{-1.0, 0.0, 0, 1000.0, specificEnergy(4.4, 6e8, 1000.0, 1e9), 0.0},
                       {0.0, 1.0, 1, 1.0, specificEnergy(1.4, 0, 1.0, 1e5), 0.0}},
                      num.dx_m);
  WaterGasResult res;
  try {
    Simulation<1> sim(mats, num, init);
    sim.advanceTo(t_end);
    const Profile pr = profileOf(sim);
    // Shocked air: air particles compressed above 2 kg/m³ (the exact ρ*R is 2.76), away from the
    // contact's first particles.
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < pr.x.size(); ++k)
      if (pr.mat[k] == 1 && pr.rho[k] > 2.0) sum += pr.p[k], ++count;
    res.p_star_air = count > 0 ? sum / count : NAN;
  } catch (const SolverError&) {
    res.blew_up = true;
  }
  return res;
}

}  // namespace

TEST(Verification, WaterGasShockTubeAtDensityRatio1000) {
  const auto exact = exact::solveRiemann({1000.0, 0.0, 1e9, 4.4, 6e8}, {1.0, 0.0, 1e5, 1.4, 0.0});
  const WaterGasResult paper = runWaterGas(DensityForm::PaperOwnMass, true, 2.0e-4);
  const WaterGasResult own_stress = runWaterGas(DensityForm::PaperOwnMass, false, 2.0e-4);
  const WaterGasResult standard = runWaterGas(DensityForm::StandardSumMj, true, 2.0e-4);
  std::printf(
      "water-gas: exact p* = %.4e Pa; paper Eq. 6 + density-weighted stress %.4e Pa (%s); "
      "paper Eq. 6 + own stresses: %s; standard continuity: %s\n",
      exact.p_star, paper.p_star_air, paper.blew_up ? "blew up" : "stable",
      own_stress.blew_up ? "blew up" : "stable", standard.blew_up ? "blew up" : "stable");
  RecordProperty("p_star_relative_error",
                 std::to_string((paper.p_star_air - exact.p_star) / exact.p_star));
  // Recorded findings the defaults rely on: without the Hu & Adams pair stress the first air
  // particles are blown off the water (negative density); the standard continuity fails too.
  EXPECT_TRUE(own_stress.blew_up);
  EXPECT_TRUE(standard.blew_up);
  ASSERT_FALSE(paper.blew_up);
  // The tolerance: star pressure within 5 %.
  EXPECT_NEAR(paper.p_star_air, exact.p_star, 0.05 * exact.p_star);
}
