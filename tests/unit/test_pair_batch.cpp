// The batched (vector) pair loop, numerics.pair_kernel = "vector" (sph/pair_batch.hpp), against
// the scalar loop: the same bits. Each lane does the scalar loop's operations in its order (no
// fused multiply–add in either: both are compiled with -ffp-contract=off) and the batch adds its
// pairs to the slot sums in the scalar loop's order, so nothing is left to differ but the sign of
// an exact zero (the batch adds the zero artificial stress of a pair that has none, −0 + 0 = +0),
// which == does not see. The scene has every term of the pair loop: a TNT charge, water and a
// steel plate (Johnson–Cook strength, artificial stress in tension, the velocity gradient and its
// correction), a symmetry plane (ghost pairs), in plane strain and in r–z (the ring sums), in
// float64 and float32, with both kernels and both pair-stress forms, and skip-quiescent cells.
// 40 steps carry the blast into the plate: tension, plastic flow and the artificial stress are
// all active by then (asserted, so that the comparison is not vacuous).
#include <gtest/gtest.h>
#include <omp.h>
#include <optional>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "case/presets.hpp"
#include "sph/pair_batch.hpp"
#include "sph/simulation.hpp"

namespace undex {
namespace {

struct Variant {
  GeometryKind geometry = GeometryKind::PlaneStrain;
  PairPrecision precision = PairPrecision::Float64;
  KernelKind kernel = KernelKind::CubicSpline;
  bool density_weighted = true;
  bool gradient_correction = false;
  AxialForce axial_force = AxialForce::Compatible;        // r–z only
  SolidGradient solid = SolidGradient::Kernel;            // plane strain and 3D
  std::optional<KernelKind> solid_kernel = std::nullopt;  // numerics.solid_kernel
};

Simulation<2> plateBlast(const Variant& var, PairKernel pair_kernel) {
  Numerics num;
  num.dx_m = 2e-3;
  num.geometry = var.geometry;
  num.pair_precision = var.precision;
  num.kernel = var.kernel;
  num.density_weighted_stress = var.density_weighted;
  num.gradient_correction = var.gradient_correction;
  num.rz_axial_force = var.axial_force;
  num.solid_gradient = var.solid;
  num.solid_kernel = var.solid_kernel;
  num.pair_kernel = pair_kernel;
  // Plane strain: the plane x = 0 (half model, keep x < 0); r–z: the axis (keep r ≥ 0).
  const bool rz = var.geometry == GeometryKind::Axisymmetric;
  num.symmetry = {rz ? SymmetryPlane{0, 0.0, true} : SymmetryPlane{0, 0.0}};
  InitialParticles<2> init;
  const double s = rz ? 1.0 : -1.0;  // the kept side
  for (double a = 0.001; a < 0.05; a += num.dx_m)
    for (double y = -0.03; y < 0.03; y += num.dx_m) {
      const double x = s * a;
      const bool tnt = std::hypot(x, y + 0.012) < 0.008;
      const bool steel = y > 0.0 && y < 0.008;
      init.x.push_back(Vec2(x, y));
      init.volume.push_back(num.dx_m * num.dx_m);
      const int mat = tnt ? 0 : steel ? 2 : 1;
      init.mat.push_back(mat);
      init.body.push_back(mat);
    }
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(0.0, -0.012);
  return Simulation<2>({materialPreset("tnt"), materialPreset("water"), materialPreset("steel")},
                       num, init, det);
}

// Number of particles whose state differs (any bit that == sees) between the two runs.
template <int Dim>
long differing(const Particles<Dim>& a, const Particles<Dim>& b) {
  EXPECT_EQ(a.n_real, b.n_real);
  long n = 0;
  for (std::size_t i = 0; i < std::min(a.n_real, b.n_real); ++i)
    n += a.id[i] != b.id[i] || a.x[i] != b.x[i] || a.v[i] != b.v[i] || a.rho[i] != b.rho[i] ||
         a.e[i] != b.e[i] || a.S[i] != b.S[i] || a.eps_p[i] != b.eps_p[i] || a.dv[i] != b.dv[i] ||
         a.de[i] != b.de[i] || a.drho[i] != b.drho[i] || a.strain_rate[i] != b.strain_rate[i];
  return n;
}

std::string name(const Variant& v) {
  return std::string(v.geometry == GeometryKind::Axisymmetric ? "r-z" : "plane strain") +
         (v.precision == PairPrecision::Float32 ? ", float32" : ", float64") +
         (v.kernel == KernelKind::WendlandC2 ? ", Wendland" : ", cubic") +
         (v.density_weighted ? ", Hu-Adams" : ", own stress") +
         (v.gradient_correction ? ", corrected gradient" : "") +
         (v.axial_force == AxialForce::AreaWeighted ? ", area axial force" : "") +
         (v.solid == SolidGradient::Quadratic ? ", quadratic solid gradient"
          : v.solid == SolidGradient::Linear  ? ", linear solid gradient"
                                              : "") +
         (!v.solid_kernel                             ? ""
          : *v.solid_kernel == KernelKind::WendlandC2 ? ", Wendland solid pairs"
                                                      : ", cubic solid pairs");
}

void expectSameBits(const Variant& var, int steps = 40) {
  Simulation<2> scalar = plateBlast(var, PairKernel::Scalar);
  Simulation<2> vector = plateBlast(var, PairKernel::Vector);
  for (int s = 0; s < steps; ++s) scalar.step(), vector.step();
  const auto& P = scalar.particles();
  // Not vacuous: the steel is stressed, flowing and in tension somewhere.
  double s_max = 0.0, eps_max = 0.0, tension = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (P.mat[i] == 2) {
      s_max = std::max(s_max, P.S[i].cwiseAbs().maxCoeff());
      eps_max = std::max(eps_max, P.eps_p[i]);
      // Largest principal total stress: > 0 is tension, where the artificial stress acts.
      const Mat2 sig = P.S[i] - P.p[i] * Mat2::Identity();
      const double mean = 0.5 * (sig(0, 0) + sig(1, 1));
      const double rad = std::hypot(0.5 * (sig(0, 0) - sig(1, 1)), sig(0, 1));
      tension = std::max(tension, mean + rad);
    }
  EXPECT_GT(s_max, 1e8) << name(var);
  EXPECT_GT(eps_max, 0.0) << name(var);
  EXPECT_GT(tension, 0.0) << name(var);
  EXPECT_EQ(scalar.pairCount(), vector.pairCount()) << name(var);
  EXPECT_EQ(differing(P, vector.particles()), 0) << name(var);
}

TEST(PairBatch, SameBitsAsTheScalarLoopPlaneStrain) {
  expectSameBits({});
  expectSameBits({.density_weighted = false, .gradient_correction = true});
  expectSameBits({.kernel = KernelKind::WendlandC2});
}

// The conjugate solid gradients (sph/solid_stress.hpp): the strong pairs go to SolidStress in
// the scalar loop's order and the batch leaves their stress, ρ̇ and L out, so the bits are the
// scalar loop's here too (the plate is 4 particles thick: its surface rows take the fits'
// stiffness bound as well).
TEST(PairBatch, SameBitsAsTheScalarLoopWithTheConjugateSolidGradients) {
  expectSameBits({.solid = SolidGradient::Quadratic});
  expectSameBits({.density_weighted = false, .solid = SolidGradient::Quadratic});
  expectSameBits({.precision = PairPrecision::Float32, .solid = SolidGradient::Quadratic});
  expectSameBits({.kernel = KernelKind::WendlandC2, .solid = SolidGradient::Linear});
}

// numerics.solid_kernel: the strong pairs take the other kernel in both loops (their fits, ∇W
// and artificial stress weights), the fluid pairs and the steel–fluid pairs keep the scene's.
TEST(PairBatch, SameBitsAsTheScalarLoopWithTheSolidPairsOwnKernel) {
  const Variant wendland_solid{.solid = SolidGradient::Quadratic,
                               .solid_kernel = KernelKind::WendlandC2};
  expectSameBits(wendland_solid);
  expectSameBits({.precision = PairPrecision::Float32,
                  .solid = SolidGradient::Quadratic,
                  .solid_kernel = KernelKind::WendlandC2});
  expectSameBits({.kernel = KernelKind::WendlandC2,
                  .solid = SolidGradient::Quadratic,
                  .solid_kernel = KernelKind::CubicSpline});
  // Not vacuous: the solid pairs' kernel changes the run.
  Simulation<2> a = plateBlast({.solid = SolidGradient::Quadratic}, PairKernel::Vector);
  Simulation<2> b = plateBlast(wendland_solid, PairKernel::Vector);
  for (int s = 0; s < 40; ++s) a.step(), b.step();
  EXPECT_GT(differing(a.particles(), b.particles()), 0);
}

TEST(PairBatch, SameBitsAsTheScalarLoopAxisymmetric) {
  expectSameBits({.geometry = GeometryKind::Axisymmetric});
  expectSameBits({.geometry = GeometryKind::Axisymmetric, .density_weighted = false});
  expectSameBits({.geometry = GeometryKind::Axisymmetric, .axial_force = AxialForce::AreaWeighted});
}

TEST(PairBatch, SameBitsAsTheScalarLoopFloat32) {
  expectSameBits({.precision = PairPrecision::Float32});
  expectSameBits({.geometry = GeometryKind::Axisymmetric,
                  .precision = PairPrecision::Float32,
                  .gradient_correction = true});
}

// 1D (the shock-tube solver): two water columns meeting at 200 m/s, TNT lit at one end.
TEST(PairBatch, SameBitsAsTheScalarLoop1D) {
  auto tube = [](PairKernel kernel, PairPrecision precision) {
    Numerics num;
    num.dx_m = 1e-3;
    num.pair_kernel = kernel;
    num.pair_precision = precision;
    InitialParticles<1> init;
    for (int i = 0; i < 300; ++i) {
      const double x = (i + 0.5) * num.dx_m;
      init.x.push_back(Vec<1>(x));
      init.v.push_back(Vec<1>(x < 0.2 ? 100.0 : -100.0));
      init.volume.push_back(num.dx_m);
      init.mat.push_back(x < 0.03 ? 0 : 1);
      init.body.push_back(x < 0.03 ? 0 : 1);
    }
    DetonationSetup<1> det;
    det.mode = Detonation::Mode::Programmed;
    Simulation<1> sim({materialPreset("tnt"), materialPreset("water")}, num, init, det);
    for (int s = 0; s < 60; ++s) sim.step();
    return sim;
  };
  for (PairPrecision precision : {PairPrecision::Float64, PairPrecision::Float32}) {
    const Simulation<1> a = tube(PairKernel::Scalar, precision);
    const Simulation<1> b = tube(PairKernel::Vector, precision);
    const auto &P = a.particles(), &Q = b.particles();
    ASSERT_EQ(P.n_real, Q.n_real);
    long differ = 0;
    double p_max = 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      differ += P.x[i] != Q.x[i] || P.v[i] != Q.v[i] || P.rho[i] != Q.rho[i] || P.e[i] != Q.e[i];
      p_max = std::max(p_max, P.p[i]);
    }
    EXPECT_GT(p_max, 1e9);  // the detonation and the collision are under way
    EXPECT_EQ(differ, 0);
  }
}

// 3D: the plate blast as a slab of a half space (mirror planes x = 0 and z = 0), a TNT sphere
// under a steel plate in water: 3 × 3 stresses, the artificial stress through the 3D
// eigen-decomposition, corner ghosts of two planes; float64. Not the same bits here (unlike 1D,
// plane strain and r–z): the two loops agree to the last bit until the blast reaches the steel
// (step ~10), then differ by round-off in the strength pairs, 3.6e-16 of the rates at step 10,
// growing to 5e-15 by step 30 (measured; the 3 × 3 products are where the order of the adds is
// not yet pinned down). So this asserts round-off agreement of the state after 30 steps, relative
// to each field's largest value (measured 2.9e-16): bound 1e-12, far below any real difference of
// a pair term.
// The quadratic solid gradient in 3D likewise (its fits' sums are SolidStress's, the same in
// both loops), with the same bound, with the scene's kernel and with Wendland C2 solid pairs.
TEST(PairBatch, RoundOffAgreementWithTheScalarLoop3D) {
  struct Form {
    SolidGradient solid;
    std::optional<KernelKind> solid_kernel;
    const char* name;
  };
  for (const Form& form : {Form{SolidGradient::Kernel, std::nullopt, "kernel"},
                           Form{SolidGradient::Quadratic, std::nullopt, "quadratic"},
                           Form{SolidGradient::Quadratic, KernelKind::WendlandC2,
                                "quadratic, Wendland C2 solid pairs"}}) {
    auto blast = [&form](PairKernel kernel) {
      Numerics num;
      num.dx_m = 3e-3;
      num.pair_kernel = kernel;
      num.solid_gradient = form.solid;
      num.solid_kernel = form.solid_kernel;
      num.symmetry = {SymmetryPlane{0, 0.0}, SymmetryPlane{2, 0.0, true}};
      InitialParticles<3> init;
      for (double x = -0.0015; x > -0.036; x -= num.dx_m)
        for (double y = -0.03; y < 0.024; y += num.dx_m)
          for (double z = 0.0015; z < 0.036; z += num.dx_m) {
            const bool tnt = std::sqrt(x * x + (y + 0.012) * (y + 0.012) + z * z) < 0.009;
            const bool steel = y > 0.0 && y < 0.009;
            init.x.push_back(Vec<3>(x, y, z));
            init.volume.push_back(num.dx_m * num.dx_m * num.dx_m);
            const int mat = tnt ? 0 : steel ? 2 : 1;
            init.mat.push_back(mat);
            init.body.push_back(mat);
          }
      DetonationSetup<3> det;
      det.mode = Detonation::Mode::Programmed;
      det.point = Vec<3>(0.0, -0.012, 0.0);
      Simulation<3> sim({materialPreset("tnt"), materialPreset("water"), materialPreset("steel")},
                        num, init, det);
      for (int s = 0; s < 30; ++s) sim.step();
      return sim;
    };
    const Simulation<3> a = blast(PairKernel::Scalar);
    const Simulation<3> b = blast(PairKernel::Vector);
    const auto &P = a.particles(), &Q = b.particles();
    ASSERT_EQ(P.n_real, Q.n_real);
    double v_max = 0, e_max = 0, s_max = 0, rho_max = 0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      ASSERT_EQ(P.id[i], Q.id[i]);
      v_max = std::max(v_max, P.v[i].norm()), e_max = std::max(e_max, std::abs(P.e[i]));
      rho_max = std::max(rho_max, P.rho[i]);
      if (P.mat[i] == 2) s_max = std::max(s_max, P.S[i].cwiseAbs().maxCoeff());
    }
    EXPECT_GT(s_max, 1e8);  // the blast has reached and stressed the plate
    EXPECT_EQ(a.pairCount(), b.pairCount());
    double diff = 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i)
      diff = std::max({diff, (P.v[i] - Q.v[i]).norm() / v_max, std::abs(P.e[i] - Q.e[i]) / e_max,
                       std::abs(P.rho[i] - Q.rho[i]) / rho_max,
                       (P.S[i] - Q.S[i]).cwiseAbs().maxCoeff() / s_max,
                       (P.x[i] - Q.x[i]).norm() / 3e-3});
    std::printf(
        "3D vector against scalar loop after 30 steps (solid gradient: %s): largest "
        "relative difference %.2e\n",
        form.name, diff);
    EXPECT_LT(diff, 1e-12);
  }
}

// The 3D traversal's support test in the vector units (batch::supportCandidates): its bits must
// hold every pair the scalar test keeps (the traversal then repeats the exact test on them, so a
// pair it missed would be lost) and nothing far outside. Candidates drawn around a slot, half of
// them within a few ulp of the support radius (where a rounding apart would show), for runs
// of every length 1–64 (the arrays padded past the run as the traversal pads its slots; no bit
// past the run), in 1, 2 and 3D, several slots per call.
template <int Dim>
void expectVectorSupportTestKeepsTheScalarTestsPairs() {
  std::mt19937 rng(20261225u + Dim);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), spread(0.8, 1.2);
  const double support = 2.0, h0 = 1.3e-3;
  constexpr int kSlots = 5;
  long near_boundary = 0, inside = 0;
  for (int m = 1; m <= batch::kSupportRun; ++m)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> xk(kSlots * Dim), hk(kSlots);
      for (int i = 0; i < kSlots; ++i) {
        for (int a = 0; a < Dim; ++a) xk[std::size_t(i * Dim + a)] = 0.3 * h0 * unit(rng);
        hk[std::size_t(i)] = h0 * spread(rng);
      }
      const int padded = m + batch::kSupportPad;
      std::vector<double> x(std::size_t(padded * Dim), std::numeric_limits<double>::infinity());
      std::vector<double> h(std::size_t(padded), 0.0);
      for (int j = 0; j < m; ++j) {
        h[std::size_t(j)] = h0 * spread(rng);
        // Around slot 0: a random direction at a radius on the support (within 4 ulp) or anywhere
        // up to 1.5 supports.
        double dir[3] = {unit(rng), unit(rng), unit(rng)}, norm = 0.0;
        for (int a = 0; a < Dim; ++a) norm += dir[a] * dir[a];
        norm = std::sqrt(norm);
        const double supp0 = support * 0.5 * (hk[0] + h[std::size_t(j)]);
        const double radius =
            j % 2 == 0 ? supp0 * (1.0 + 4e-16 * unit(rng)) : 1.5 * supp0 * std::abs(unit(rng));
        for (int a = 0; a < Dim; ++a)
          x[std::size_t(j * Dim + a)] = xk[std::size_t(a)] - radius * dir[a] / norm;
      }
      std::uint64_t masks[kSlots];
      batch::supportCandidates<Dim>(xk.data(), hk.data(), kSlots, x.data(), h.data(), m, support,
                                    masks);
      for (int i = 0; i < kSlots; ++i) {
        if (m < batch::kSupportRun) {
          EXPECT_EQ(masks[i] >> m, 0u) << "bits past the run, m " << m;
        }
        for (int j = 0; j < m; ++j) {
          // The traversal's scalar test (PairRates::forEachPairInSupport), term by term.
          Vec<Dim> d;
          for (int a = 0; a < Dim; ++a)
            d[a] = xk[std::size_t(i * Dim + a)] - x[std::size_t(j * Dim + a)];
          const double r2 = d.squaredNorm();
          const double supp = support * (0.5 * (hk[std::size_t(i)] + h[std::size_t(j)]));
          const bool bit = (masks[i] >> j) & 1u;
          if (r2 < supp * supp) {
            ++inside;
            EXPECT_TRUE(bit) << "Dim " << Dim << ", m " << m << ", slot " << i << ", j " << j;
          }
          if (r2 >= supp * supp * (1.0 + 1e-11)) {
            EXPECT_FALSE(bit) << "Dim " << Dim << ", j " << j;
          }
          near_boundary += std::abs(r2 / (supp * supp) - 1.0) < 1e-14;
        }
      }
    }
  // Not vacuous: many pairs inside, and many within round-off of the support.
  EXPECT_GT(inside, 2000);
  EXPECT_GT(near_boundary, 1000);
}
TEST(PairBatch, VectorSupportTestKeepsEveryPairOfTheScalarTest) {
  expectVectorSupportTestKeepsTheScalarTestsPairs<1>();
  expectVectorSupportTestKeepsTheScalarTestsPairs<2>();
  expectVectorSupportTestKeepsTheScalarTestsPairs<3>();
}

// The 3D traversal with cells of more than batch::kSupportRun slots (smoothing length 2.6 dx:
// cells of 5.2 dx, ~140 particles), where the vector test splits a cell into several runs:
// a water cube with a pressure bump, the same pairs as the scalar loop and the same state to
// round-off after 5 steps (bound as in RoundOffAgreementWithTheScalarLoop3D; no strength here,
// so measured 0: the same bits).
TEST(PairBatch, VectorSupportTestWithCellsOfManySlots3D) {
  auto cube = [](PairKernel kernel) {
    Numerics num;
    num.dx_m = 1e-3;
    num.h_over_dx = 2.6;
    num.pair_kernel = kernel;
    InitialParticles<3> init;
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3);
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        for (int k = 0; k < 16; ++k) {
          const Vec<3> x((i + 0.5) * 1e-3 + jitter(rng), (j + 0.5) * 1e-3 + jitter(rng),
                         (k + 0.5) * 1e-3 + jitter(rng));
          init.x.push_back(x);
          init.volume.push_back(1e-9);
          init.v.push_back(Vec<3>(0.0, 0.0, 0.0));
          // a warm core: pressure gradients from the first step
          init.e.push_back((x - Vec<3>(8e-3, 8e-3, 8e-3)).norm() < 4e-3 ? 2e5 : 0.0);
          init.mat.push_back(0);
          init.body.push_back(0);
        }
    Simulation<3> sim({materialPreset("water")}, num, init, DetonationSetup<3>{});
    for (int s = 0; s < 5; ++s) sim.step();
    return sim;
  };
  const Simulation<3> a = cube(PairKernel::Scalar);
  const Simulation<3> b = cube(PairKernel::Vector);
  EXPECT_GT(double(a.pairCount()) / double(a.particles().n_real), 100.0);  // large supports
  EXPECT_EQ(a.pairCount(), b.pairCount());
  const auto &P = a.particles(), &Q = b.particles();
  ASSERT_EQ(P.n_real, Q.n_real);
  double v_max = 0.0, diff_v = 0.0, diff_rho = 0.0, rho_max = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    ASSERT_EQ(P.id[i], Q.id[i]);
    v_max = std::max(v_max, P.v[i].norm()), rho_max = std::max(rho_max, P.rho[i]);
    diff_v = std::max(diff_v, (P.v[i] - Q.v[i]).norm());
    diff_rho = std::max(diff_rho, std::abs(P.rho[i] - Q.rho[i]));
  }
  EXPECT_GT(v_max, 0.0);  // the bump has set the water moving
  std::printf(
      "3D cells of ~140 slots: vector against scalar loop, |dv|/v_max %.2e, |drho|/rho_max "
      "%.2e\n",
      diff_v / v_max, diff_rho / rho_max);
  EXPECT_LT(diff_v / v_max, 1e-12);
  EXPECT_LT(diff_rho / rho_max, 1e-12);
}

// Plane strain with cells of many slots (h = 2.6 dx: cells of 5.2 dx, ~27 particles, above the
// 12 per cell from which the 2D vector loop tests its candidates in the vector units, as on a
// hull once the charge's h has doubled): a jittered water square with a warm core, the same pairs
// as the scalar loop and the same bits after 5 steps (plane strain adds in the same order in
// both loops).
TEST(PairBatch, VectorSupportTestWithCellsOfManySlots2D) {
  auto square = [](PairKernel kernel) {
    Numerics num;
    num.dx_m = 1e-3;
    num.h_over_dx = 2.6;
    num.pair_kernel = kernel;
    InitialParticles<2> init;
    std::mt19937 rng(7u);
    std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3);
    for (int i = 0; i < 48; ++i)
      for (int j = 0; j < 48; ++j) {
        const Vec<2> x((i + 0.5) * 1e-3 + jitter(rng), (j + 0.5) * 1e-3 + jitter(rng));
        init.x.push_back(x);
        init.volume.push_back(1e-6);
        init.v.push_back(Vec<2>(0.0, 0.0));
        init.e.push_back((x - Vec<2>(24e-3, 24e-3)).norm() < 8e-3 ? 2e5 : 0.0);
        init.mat.push_back(0);
        init.body.push_back(0);
      }
    Simulation<2> sim({materialPreset("water")}, num, init, DetonationSetup<2>{});
    for (int s = 0; s < 5; ++s) sim.step();
    return sim;
  };
  const Simulation<2> a = square(PairKernel::Scalar);
  const Simulation<2> b = square(PairKernel::Vector);
  EXPECT_GT(double(a.pairCount()) / double(a.particles().n_real), 30.0);  // large supports
  EXPECT_EQ(a.pairCount(), b.pairCount());
  double v_max = 0.0;
  for (std::size_t i = 0; i < a.particles().n_real; ++i)
    v_max = std::max(v_max, a.particles().v[i].norm());
  EXPECT_GT(v_max, 0.0);  // the warm core has set the water moving
  EXPECT_EQ(differing(a.particles(), b.particles()), 0);
}

// Any thread count: the batches follow the stripes, which do not depend on it.
TEST(PairBatch, SameBitsOnOneAndTwoThreads) {
  const int threads0 = omp_get_max_threads();
  omp_set_num_threads(1);
  Simulation<2> one = plateBlast({}, PairKernel::Vector);
  for (int s = 0; s < 30; ++s) one.step();
  omp_set_num_threads(2);
  Simulation<2> two = plateBlast({}, PairKernel::Vector);
  for (int s = 0; s < 30; ++s) two.step();
  omp_set_num_threads(threads0);
  EXPECT_EQ(differing(one.particles(), two.particles()), 0);
}

}  // namespace
}  // namespace undex
