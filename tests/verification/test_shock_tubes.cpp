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
  double l1_density = NAN;  // ∫|ρ − ρ_exact| dx over [−0.5, 0.5] minus the contact band
  double l1_contact_band = NAN;  // the same integral over the contact band alone
  bool blew_up = false;
};

// Sod (1978): (ρ, u, p) = (1, 0, 1) | (0.125, 0, 0.1), γ = 1.4, t = 0.2, interface at x = 0,
// mirror walls at ±0.8 (no wave reaches them by t = 0.2). Equal spacing: masses differ by 8×.
//
// h/dx = 2 (not the 2D default 1.3): on an equispaced 1D lattice the cubic B-spline's gradient
// sum M = −Σ_j V_j x_ij ∂W/∂x_i, which scales both the continuity equation (ρ̇ = −M ρ ∂u/∂x)
// and the pressure force (flux M p), is exactly 1 at integer h/dx but 1.02237 at h/dx = 1.3
// (0.98765 at 1.5). With M ≠ 1 the scheme solves a gas with an effective isentrope p ∝ ρ^(Mγ)
// and pressure flux M p: a resolution-independent error, because h/dx is held fixed as dx
// falls. Measured at h/dx = 1.3 (dx = 1/1600): ρ*_L = 0.4105 and ρ*_R = 0.2717 against 0.4263
// and 0.2656 (−3.7 %, +2.3 %), p* = 0.288/0.313 against 0.3031, and L1(ρ) = 0.00702, 0.00660,
// 0.00642 at dx = 1/400, 1/800, 1/1600 (mean over particles, no band; rates 0.09, 0.04): that
// plateau was the "density drift" of issue 2. The elastic wave test in test_solids.cpp measures M
// directly (c = M c_L). With a fixed h (no adaptation) h/dx changes as the gas compresses and M
// with it: L1 = 0.0148, 0.0123, 0.0108 at h/dx = 2, so the adaptive h of the gas materials is
// needed too.
SodResult runSod(int cells_per_unit, DensityForm form, bool density_weighted = true,
                 double h_over_dx = 2.0) {
  std::vector<Material> mats = {gas("left", 1.4), gas("right", 1.4)};
  Numerics num;
  num.dx_m = 1.0 / cells_per_unit;
  num.h_over_dx = h_over_dx;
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
    // L1 as an integral: each particle's error weighted by its share of the line, half the
    // distance between its neighbours (a plain mean over particles would over-weight the
    // compressed regions). The exact solution is sampled at the particle positions at the
    // solver's actual time (the last step is not shortened).
    const double x_contact = exact.u_star * sim.time();
    const double band = 0.01;  // ±4 dx (±2 h) at dx = 1/400, see the test
    double err = 0.0, err_band = 0.0;
    for (std::size_t k = 1; k + 1 < pr.x.size(); ++k) {
      if (std::abs(pr.x[k]) >= 0.5) continue;
      const double w = 0.5 * (pr.x[k + 1] - pr.x[k - 1]);
      const double e = w * std::abs(pr.rho[k] - exact.sample(pr.x[k] / sim.time()).rho);
      (std::abs(pr.x[k] - x_contact) < band ? err_band : err) += e;
    }
    res.l1_density = err;
    res.l1_contact_band = err_band;
  } catch (const SolverError&) {
    res.blew_up = true;
  }
  return res;
}

}  // namespace

TEST(Verification, SodShockTubePaperFormulation) {
  const SodResult r400 = runSod(400, DensityForm::PaperOwnMass);
  const SodResult r800 = runSod(800, DensityForm::PaperOwnMass);
  const SodResult r1600 = runSod(1600, DensityForm::PaperOwnMass);
  ASSERT_FALSE(r400.blew_up || r800.blew_up || r1600.blew_up);
  const double rate1 = std::log2(r400.l1_density / r800.l1_density);
  const double rate2 = std::log2(r800.l1_density / r1600.l1_density);
  const double mean_rate = 0.5 * std::log2(r400.l1_density / r1600.l1_density);
  const double band_rate = 0.5 * std::log2(r400.l1_contact_band / r1600.l1_contact_band);
  std::printf(
      "Sod L1(rho) without the contact band: dx=1/400 %.5f, 1/800 %.5f, 1/1600 %.5f; rates "
      "%.2f, %.2f (mean %.2f)\nSod L1(rho) in the contact band: %.5f, %.5f, %.5f (mean rate "
      "%.2f)\n",
      r400.l1_density, r800.l1_density, r1600.l1_density, rate1, rate2, mean_rate,
      r400.l1_contact_band, r800.l1_contact_band, r1600.l1_contact_band, band_rate);
  RecordProperty("l1_400", std::to_string(r400.l1_density));
  RecordProperty("l1_800", std::to_string(r800.l1_density));
  RecordProperty("l1_1600", std::to_string(r1600.l1_density));
  RecordProperty("l1_contact_band_1600", std::to_string(r1600.l1_contact_band));
  // A shock-capturing scheme with a linear (α) artificial viscosity is first order at the shock
  // and its L1 error falls as dx (rate 1); the smooth rarefaction and plateaus converge at
  // least as fast. Measured: rates 0.89 and 0.79, mean 0.84 over the two halvings (the second
  // halving is slowed by a 0.3 % offset of the right plateau, fed by the contact start-up
  // error). Asserted: mean rate ≥ 0.75 and each rate ≥ 0.5, i.e. clearly first order, with
  // 0.1 of margin for the run-to-run spread of the last-step time.
  EXPECT_GE(mean_rate, 0.75);
  EXPECT_GE(rate1, 0.5);
  EXPECT_GE(rate2, 0.5);
  // The coarse error itself: SPH smears the shock (Δρ = 0.14) over ~3h = 6 dx and the
  // rarefaction corners over ~2h: 0.14·6/400 + rarefaction ≈ 0.003; measured 0.0037.
  EXPECT_LT(r400.l1_density, 0.0045);
  // Genuine discrepancy, recorded, not hidden: the contact band (±0.01 around u* t) is not a
  // clean first-order start-up error. The 8:1 mass and 10:1 pressure jump at t = 0 make the
  // first heavy particles interpenetrate the light gas: at dx = 1/1600 six light and four heavy
  // particles interleave with ρ from 0.08 to 1.56 (exact 0.27 | 0.43) and pressures 0.08–1.45.
  // The number of interleaved particles grows as dx falls, so this band converges only at
  // rate ≈ 0.5 (0.0054, 0.0037, 0.0026). It must still fall.
  EXPECT_LT(r1600.l1_contact_band, r800.l1_contact_band);
  EXPECT_LT(r800.l1_contact_band, r400.l1_contact_band);
}

TEST(Verification, SodStandardFormulationAtEqualSpacingFails) {
  // Recorded finding, not a tolerance: at density ratio 8 on a uniform lattice classic standard
  // SPH (Σ m_j continuity, Monaghan's own-stress momentum) blows up: the high-density-ratio
  // failure that the paper's Eq. 6 removes.
  const SodResult standard = runSod(400, DensityForm::StandardSumMj, false, 1.3);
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
      "paper Eq. 6 + own stresses: %s (%.4e Pa); standard continuity: %s\n",
      exact.p_star, paper.p_star_air, paper.blew_up ? "blew up" : "stable",
      own_stress.blew_up ? "blew up" : "stable", own_stress.p_star_air,
      standard.blew_up ? "blew up" : "stable");
  RecordProperty("p_star_relative_error",
                 std::to_string((paper.p_star_air - exact.p_star) / exact.p_star));
  // Recorded findings the defaults rely on: without the Hu & Adams pair stress the first air
  // particles are blown off the water — since the pair volumes are capped at what h resolves
  // (Simulation::gatherSlots) this no longer crashes, but the star pressure is then 9.56e5 Pa,
  // +99 % (measured): far outside the 5 % the default reaches. The standard continuity blows up.
  EXPECT_TRUE(own_stress.blew_up ||
              std::abs(own_stress.p_star_air - exact.p_star) > 0.2 * exact.p_star);
  EXPECT_TRUE(standard.blew_up);
  ASSERT_FALSE(paper.blew_up);
  // The tolerance: star pressure within 5 %.
  EXPECT_NEAR(paper.p_star_air, exact.p_star, 0.05 * exact.p_star);
}
