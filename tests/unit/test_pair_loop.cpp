// The neighbour grid and the pair loop's shortcuts: the half-stencil enumeration visits exactly the
// pairs a brute-force search finds; skipping exactly-quiescent cell pairs and running the row
// stripes on any number of threads change no bit of the result; the default thresholds change it
// by no more than their size.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>
#include <utility>

#include "case/presets.hpp"
#include "sph/grid.hpp"
#include "sph/simulation.hpp"

namespace undex {
namespace {

TEST(CellGrid, HalfStencilVisitsEveryPairWithinTheCellSizeOnce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec2> x(600);
  for (auto& p : x) p = Vec2(u(rng), 0.5 * u(rng));
  const double cell = 0.13;
  CellGrid<2> grid;
  grid.build(x, x.size(), cell);
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  long duplicates = 0;
  for (std::int64_t row = 0; row < grid.rows(); row += 3)  // any row partition covers all
    grid.forEachSlotPair(row, row + 3, nullptr, [&](std::uint32_t k, std::uint32_t l) {
      std::uint32_t i = grid.order()[k], j = grid.order()[l];
      if (i > j) std::swap(i, j);
      if ((x[i] - x[j]).norm() < cell && !seen.insert({i, j}).second) ++duplicates;
    });
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if ((x[i] - x[j]).norm() < cell) brute.insert({i, j});
  EXPECT_EQ(duplicates, 0);
  EXPECT_EQ(seen, brute);
  EXPECT_GT(brute.size(), 1000u);  // the test sees real work
}

// A TNT disk off-centre in a water square with a symmetry plane, programmed burn: after 40 steps
// the shock has crossed part of the water, so both quiescent and active cells exist throughout.
Simulation<2> smallBlast(bool skip_quiescent, double tolerance = 0.0,
                         PairPrecision precision = PairPrecision::Float64) {
  Numerics num;
  num.pair_precision = precision;
  num.dx_m = 2e-3;
  num.skip_quiescent = skip_quiescent;
  num.quiescent_tolerance = tolerance;
  num.symmetry = {SymmetryPlane{0, 0.0}};
  InitialParticles<2> init;
  for (double x = -0.079; x < 0.0; x += num.dx_m)
    for (double y = -0.079; y < 0.08; y += num.dx_m) {
      const bool tnt = std::hypot(x + 0.01, y) < 0.012;
      init.x.push_back(Vec2(x, y));
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(tnt ? 0 : 1);
      init.body.push_back(tnt ? 0 : 1);
    }
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(-0.01, 0.0);
  return Simulation<2>({materialPreset("tnt"), materialPreset("water")}, num, init, det);
}

void expectIdentical(const Particles<2>& a, const Particles<2>& b) {
  ASSERT_EQ(a.n_real, b.n_real);
  long differ = 0;
  for (std::size_t i = 0; i < a.n_real; ++i)
    differ += a.x[i] != b.x[i] || a.v[i] != b.v[i] || a.rho[i] != b.rho[i] || a.e[i] != b.e[i] ||
              a.id[i] != b.id[i];
  EXPECT_EQ(differ, 0);
}

TEST(PairLoop, SkippingExactlyQuiescentPairsAndThreadCountChangeNoBit) {
  const int threads0 = omp_get_max_threads();
  omp_set_num_threads(1);
  Simulation<2> all = smallBlast(false), skip = smallBlast(true);
  for (int s = 0; s < 8; ++s) all.step(), skip.step();
  omp_set_num_threads(2);
  Simulation<2> two = smallBlast(true);
  for (int s = 0; s < 8; ++s) two.step();
  omp_set_num_threads(threads0);
  expectIdentical(all.particles(), skip.particles());
  expectIdentical(all.particles(), two.particles());
  // Not vacuous: after 8 steps the stencil has carried the disturbance ~16 h, not everywhere.
  EXPECT_LT(skip.pairCount(), all.pairCount());
}

// Real particles that differ in any evolved field, derived value or last rate (bit for bit).
long differingParticles(const Particles<2>& A, const Particles<2>& B) {
  long differ = 0;
  for (std::size_t i = 0; i < A.n_real; ++i)
    differ += A.x[i] != B.x[i] || A.v[i] != B.v[i] || A.rho[i] != B.rho[i] || A.e[i] != B.e[i] ||
              A.S[i] != B.S[i] || A.p[i] != B.p[i] || A.c[i] != B.c[i] || A.h[i] != B.h[i] ||
              A.dv[i] != B.dv[i] || A.drho[i] != B.drho[i] || A.de[i] != B.de[i] ||
              A.dS[i] != B.dS[i] || A.eps_p[i] != B.eps_p[i] || A.id[i] != B.id[i];
  return differ;
}

// Dormant particles (water at exact rest outside the pair loop's reach: Simulation skips their
// predictor, EOS, gather, scatter and corrector) must leave every bit as a run that computes them:
// the same blast with a steel strip above it (strong particles are never dormant and are gathered
// wherever they are; a corner of the water drifts below the quiescence threshold, in the pair
// loop's skipped cells but not at rest), against numerics.skip_dormant = false and against a run
// whose flags are forgotten before every step (mutableParticles(), as after a restore), with the
// vector and the scalar pair loop in plane strain and the vector loop in r–z (a sphere on the
// axis under a disk: there a ring at rest has exact-zero hoop terms, so it can be dormant). Every
// evolved field and the last rates, bit for bit, after 30 steps, while a large part of the water
// was dormant throughout.
Simulation<2> blastUnderStrip(PairKernel kernel, bool skip_dormant, bool rz = false) {
  Numerics num;
  num.skip_dormant = skip_dormant;
  num.dx_m = 2e-3;
  num.pair_kernel = kernel;
  // Plane strain: the plane x = 0 (keep x < 0), the charge off it; r–z: the axis (keep r > 0),
  // the charge a sphere on it.
  num.geometry = rz ? GeometryKind::Axisymmetric : GeometryKind::PlaneStrain;
  num.symmetry = {rz ? SymmetryPlane{0, 0.0, true} : SymmetryPlane{0, 0.0}};
  const double side = rz ? 1.0 : -1.0, charge_x = rz ? 0.0 : -0.01;
  InitialParticles<2> init;
  for (double a = 0.001; a < 0.08; a += num.dx_m)
    for (double y = -0.079; y < 0.08; y += num.dx_m) {
      const double x = side * a;
      const int mat = std::hypot(x - charge_x, y + 0.04) < 0.012 ? 0 : y > 0.06 ? 2 : 1;
      init.x.push_back(Vec2(x, y));
      // A drift below the quiescence threshold (1.6e-6 m/s) in the far corner: quiescent, so
      // its pairs are skipped, but moving, so never dormant (its x changes every step).
      init.v.push_back(mat == 1 && a > 0.06 && y < -0.06 ? Vec2(0.0, 1e-7) : Vec2::Zero());
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(mat);
      init.body.push_back(mat);
    }
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(charge_x, -0.04);
  return Simulation<2>({materialPreset("tnt"), materialPreset("water"), materialPreset("steel")},
                       num, init, det);
}

TEST(PairLoop, DormantParticlesSkipTheirStepsWithoutChangingABit) {
  for (const auto& [kernel, rz] :
       {std::pair{PairKernel::Vector, false}, std::pair{PairKernel::Scalar, false},
        std::pair{PairKernel::Vector, true}}) {
    SCOPED_TRACE(std::string(kernel == PairKernel::Vector ? "vector" : "scalar") +
                 (rz ? ", r-z" : ", plane strain"));
    Simulation<2> skipping = blastUnderStrip(kernel, true, rz),
                  full = blastUnderStrip(kernel, false, rz),
                  forgetting = blastUnderStrip(kernel, true, rz);
    std::size_t fewest_dormant = skipping.particles().n_real;
    for (int s = 0; s < 30; ++s) {
      skipping.step(), full.step();
      forgetting.mutableParticles();  // forgets the flags (as a restore does) before its step
      forgetting.step();
      fewest_dormant = std::min(fewest_dormant, skipping.dormantCount());
    }
    EXPECT_EQ(full.dormantCount(), 0u);
    const Particles<2>& A = skipping.particles();
    for (const Simulation<2>* other : {&full, &forgetting}) {
      const Particles<2>& B = other->particles();
      ASSERT_EQ(A.n_real, B.n_real);
      EXPECT_EQ(differingParticles(A, B), 0)
          << (other == &full ? "skip_dormant = false" : "flags forgotten");
      EXPECT_EQ(skipping.dt(), other->dt());
    }
    // Not vacuous: the front has not reached the far water, which stayed dormant at every step
    // (a quarter of the particles at least), while the blast itself moved.
    EXPECT_GT(fewest_dormant, A.n_real / 4);
    double v_max = 0.0;
    for (std::size_t i = 0; i < A.n_real; ++i) v_max = std::max(v_max, A.v[i].norm());
    EXPECT_GT(v_max, 100.0);
  }
}

// The rule that dormancy needs the last evaluation's rates to be exact zeros too, in the case that
// made it necessary: water at rest at ρ0, e0 (p = 0: no pair pushes), and one particle whose last
// ρ̇ is small but not zero (as beside a neighbour that receded and has come to rest): its
// predictor moves ρ (p −4e-4 Pa, below the quiescence threshold of 2.7 Pa), its new rates are zero
// (every pair is quiescent, so skipped), and had it gone dormant it would keep the p and c of the
// predicted ρ while its ρ went back to ρⁿ (checked: with the rule dropped, p, c and the time step
// differ from the second step on). Every field bit for bit against skip_dormant = false.
TEST(PairLoop, AParticleWhoseLastRatesAreNotZeroDoesNotGoDormant) {
  const auto block = [](bool skip_dormant) {
    Numerics num;
    num.skip_dormant = skip_dormant;
    num.dx_m = 2e-3;
    const Material water = materialPreset("water");
    InitialParticles<2> init;
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) {
        init.x.push_back(Vec2(i * num.dx_m, j * num.dx_m));
        init.volume.push_back(num.dx_m * num.dx_m);
        init.mat.push_back(0);
        init.body.push_back(0);
      }
    Simulation<2> sim({water}, num, init);
    sim.step();  // the first rates (all zero); the predictor of the next step reuses what is set
    Particles<2>& P = sim.mutableParticles();
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (P.id[i] == 210) P.drho[i] = -1e-3;  // [kg/m³/s] the last ρ̇ of one inner particle
    return sim;
  };
  Simulation<2> skipping = block(true), full = block(false);
  for (const Particles<2>* P : {&skipping.particles(), &full.particles()})
    for (std::size_t i = 0; i < P->n_real; ++i) ASSERT_EQ(P->p[i], 0.0);
  for (int s = 0; s < 3; ++s) {
    skipping.step(), full.step();
    EXPECT_EQ(skipping.dt(), full.dt()) << "step " << s;
    // After the step with its ρ moved, that one particle is not dormant; after the next, it is.
    EXPECT_EQ(skipping.dormantCount(), skipping.particles().n_real - (s == 0 ? 1 : 0)) << s;
  }
  ASSERT_EQ(skipping.particles().n_real, full.particles().n_real);
  EXPECT_EQ(differingParticles(skipping.particles(), full.particles()), 0);
}

// Default tolerance 1e-9 (water: 1.6e-6 m/s, 2.7 Pa): the shock state differs from the all-pairs
// run by far less than the resolution error; the bound 1e-6 of the peak is 1000× the dropped terms'
// relative size (3 Pa against ~1 GPa), leaving room for their growth over 60 steps.
TEST(PairLoop, DefaultQuiescentThresholdsChangeTheShockNegligibly) {
  Numerics defaults;
  Simulation<2> all = smallBlast(false), skip = smallBlast(true, defaults.quiescent_tolerance);
  for (int s = 0; s < 60; ++s) all.step(), skip.step();
  const auto &A = all.particles(), &B = skip.particles();
  double p_peak = 0, dp = 0, v_peak = 0, dv = 0;
  for (std::size_t i = 0; i < A.n_real; ++i) {
    ASSERT_EQ(A.id[i], B.id[i]);
    p_peak = std::max(p_peak, std::abs(A.p[i]));
    dp = std::max(dp, std::abs(A.p[i] - B.p[i]));
    v_peak = std::max(v_peak, A.v[i].norm());
    dv = std::max(dv, (A.v[i] - B.v[i]).norm());
  }
  std::printf(
      "60 steps: peak p %.4g Pa, max |dp| %.3g Pa; peak |v| %.4g m/s, max |dv| %.3g m/s; "
      "pairs %zu of %zu\n",
      p_peak, dp, v_peak, dv, skip.pairCount(), all.pairCount());
  EXPECT_GT(p_peak, 1e9);
  EXPECT_LT(dp, 1e-6 * p_peak);
  EXPECT_LT(dv, 1e-6 * v_peak);
  EXPECT_LT(skip.pairCount(), all.pairCount());  // water ahead of the front is skipped
}

// float32 pair arithmetic on the same blast, 60 steps (the shock at ~6 GPa): pressure and velocity
// agree with the float64 run to 1e-5 of their peaks (measured 1.6e-7 for both; float's epsilon is
// 6e-8, a rate carries ~10 pair terms, 120 evaluations of it accumulate), and total energy is
// conserved as well as in float64 (the pair terms stay antisymmetric in any precision).
TEST(PairLoop, Float32PairsAgreeWithFloat64) {
  Simulation<2> d = smallBlast(true, 1e-9), f = smallBlast(true, 1e-9, PairPrecision::Float32);
  const double E0d = d.energy().total(), E0f = f.energy().total();
  for (int s = 0; s < 60; ++s) d.step(), f.step();
  const auto &A = d.particles(), &B = f.particles();
  double p_peak = 0, dp = 0, v_peak = 0, dv = 0;
  for (std::size_t i = 0; i < A.n_real; ++i) {
    ASSERT_EQ(A.id[i], B.id[i]);
    p_peak = std::max(p_peak, std::abs(A.p[i]));
    dp = std::max(dp, std::abs(A.p[i] - B.p[i]));
    v_peak = std::max(v_peak, A.v[i].norm());
    dv = std::max(dv, (A.v[i] - B.v[i]).norm());
  }
  const double drift_d = (d.energy().total() - E0d) / E0d;
  const double drift_f = (f.energy().total() - E0f) / E0f;
  std::printf(
      "float32 vs float64, 60 steps: max |dp| %.3g of %.4g Pa, max |dv| %.3g of %.4g m/s, "
      "energy drift %.3g vs %.3g\n",
      dp, p_peak, dv, v_peak, drift_f, drift_d);
  EXPECT_GT(p_peak, 1e9);
  EXPECT_GT(dp, 0.0);            // the float path really ran
  EXPECT_LT(dp, 1e-5 * p_peak);  // measured 1.6e-7 of the peak, both
  EXPECT_LT(dv, 1e-5 * v_peak);
  EXPECT_LT(std::abs(drift_f - drift_d), 1e-5);
}

// Gradient correction (Numerics::gradient_correction): a steel block, 8 × 6 particles, free on
// all sides, in simple shear v = (γ y, 0). The equivalent strain rate is γ/√3 everywhere; the raw
// SPH gradient loses up to half of it where the surface cuts the kernel support; the corrected
// one is exact to round-off at every particle (the normalisation reproduces linear fields).
TEST(PairLoop, GradientCorrectionMakesTheVelocityGradientExactAtFreeSurfaces) {
  auto block = [](bool correct, PairPrecision precision = PairPrecision::Float64) {
    Numerics num;
    num.dx_m = 1e-3;
    num.gradient_correction = correct;
    num.pair_precision = precision;
    // No artificial viscosity: it is the one force at t = 0 (the block starts stress-free), and
    // it would bend the linear field before the midpoint evaluation that the test reads.
    num.av_alpha = num.av_beta = 0.0;
    Material steel = materialPreset("steel");
    steel.strength = StrengthModel::Elastic;
    InitialParticles<2> init;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 6; ++j) {
        const Vec2 x(i * num.dx_m, j * num.dx_m);
        init.x.push_back(x);
        init.v.push_back(Vec2(10.0 * x.y(), 0.0));  // γ = 10 /s
        init.volume.push_back(num.dx_m * num.dx_m);
        init.mat.push_back(0);
        init.body.push_back(0);
      }
    Simulation<2> sim({steel}, num, init);
    sim.step();
    return sim;
  };
  const double exact = 10.0 / std::sqrt(3.0);
  const Simulation<2> raw = block(false), corrected = block(true);
  const Simulation<2> corrected_f32 = block(true, PairPrecision::Float32);
  double worst_raw = 0, worst_corrected = 0, worst_f32 = 0;
  for (std::size_t i = 0; i < raw.particles().n_real; ++i) {
    worst_raw = std::max(worst_raw, std::abs(raw.particles().strain_rate[i] / exact - 1));
    worst_corrected =
        std::max(worst_corrected, std::abs(corrected.particles().strain_rate[i] / exact - 1));
    worst_f32 = std::max(worst_f32, std::abs(corrected_f32.particles().strain_rate[i] / exact - 1));
  }
  std::printf("simple shear: worst strain-rate error raw %.3g, corrected %.3g (float32 %.3g)\n",
              worst_raw, worst_corrected, worst_f32);
  EXPECT_LT(worst_f32, 1e-5);  // float's 6e-8 times the ~10-term sums and a 2×2 inverse
  EXPECT_GT(worst_raw, 0.2);
  // The midpoint lattice is x + ½dt·v, in which simple shear is still exactly linear (A² = 0).
  EXPECT_LT(worst_corrected, 1e-9);
}

}  // namespace
}  // namespace undex
