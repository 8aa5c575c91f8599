// The consistent solid gradients of sph/solid_stress.hpp: L_i = Σ_j (v_j − v_i) ⊗ g_ij must be
// exact for linear fields (both estimators) and for quadratic fields (the quadratic fit), also
// where a free surface cuts the kernel support: that is the point of them (a plate in bending
// has u = −κxy, a bilinear field).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "sph/solid_stress.hpp"

using namespace undex;
using Node = SolidStress<2>::Node;

namespace {

// Particle i on the top row of a plate `rows` particles thick (dx = 1, h = 1.3, square lattice),
// then every lattice neighbour within the support 2h: a support cut by the free surface.
std::vector<Node> surfaceNeighbourhood(int rows) {
  const double h = 1.3;
  std::vector<Node> nodes;
  Node i;
  i.x = Vec2(0.0, 0.0), i.h = h, i.V = 1.0, i.rho = 1.0;
  nodes.push_back(i);
  for (int ix = -3; ix <= 3; ++ix)
    for (int iy = -rows + 1; iy <= 0; ++iy) {
      const Vec2 x(ix, iy);
      if ((ix == 0 && iy == 0) || x.norm() >= 2.0 * h) continue;
      Node j = i;
      j.x = x;
      nodes.push_back(j);
    }
  return nodes;
}

// The estimate Σ_j (f_j − f_i) g_ij of ∇f at particle i, against the exact gradient there.
double gradientError(SolidGradient kind, const std::vector<Node>& nodes,
                     const std::function<double(const Vec2&)>& f, const Vec2& exact) {
  const auto g = SolidStress<2>::gradientWeights(kind, KernelKind::CubicSpline, nodes);
  Vec2 est = Vec2::Zero();
  for (std::size_t n = 1; n < nodes.size(); ++n) est += (f(nodes[n].x) - f(nodes[0].x)) * g[n - 1];
  return (est - exact).norm() / exact.norm();
}

}  // namespace

// Round-off bound: the fit solves a 5 × 5 system of condition ~1e2 in units of h; 1e-10 leaves
// six orders of margin over double round-off and is far below any truncation error (the linear
// estimator misses the bilinear field by tens of %).
constexpr double kExact = 1e-10;

TEST(SolidStress, BothEstimatorsAreExactForLinearFieldsAtAFreeSurface) {
  const auto nodes = surfaceNeighbourhood(4);
  const auto f = [](const Vec2& x) { return 3.0 + 2.0 * x.x() - 5.0 * x.y(); };
  for (SolidGradient kind : {SolidGradient::Linear, SolidGradient::Quadratic})
    EXPECT_LT(gradientError(kind, nodes, f, Vec2(2.0, -5.0)), kExact) << int(kind);
}

// Bending: f = x·y has ∇f = (y, x) = (0, 0) at the origin... so shift it: f = x(y − 1.5) (the top
// row of a plate 4 thick lies 1.5 dx from its mid-plane), ∇f(0) = (−1.5, 0). The quadratic fit is
// exact; the linear (Bonet–Lok) estimate returns the strain at the centroid of the cut support.
TEST(SolidStress, QuadraticFitIsExactForBendingWhereTheLinearOneIsNot) {
  const auto nodes = surfaceNeighbourhood(4);
  const auto bend = [](const Vec2& x) { return x.x() * (x.y() - 1.5) + 0.7 * x.y() * x.y(); };
  const Vec2 exact(-1.5, 0.0);
  EXPECT_LT(gradientError(SolidGradient::Quadratic, nodes, bend, exact), kExact);
  const double linear = gradientError(SolidGradient::Linear, nodes, bend, exact);
  std::printf("bending gradient at the surface: linear estimator off by %.3f\n", linear);
  EXPECT_GT(linear, 0.1);  // measured 0.61: why the corrected kernel gradient plate is soft
}

// A plate two particles thick has two rows in every support: Δy² is then a multiple of Δy and the
// quadratic fit is degenerate. It falls back to the linear least-squares fit, still exact for
// linear fields (and finite).
TEST(SolidStress, QuadraticFitFallsBackToLinearOnTwoRows) {
  const auto nodes = surfaceNeighbourhood(2);
  const auto f = [](const Vec2& x) { return 1.0 - 4.0 * x.x() + 0.5 * x.y(); };
  EXPECT_LT(gradientError(SolidGradient::Quadratic, nodes, f, Vec2(-4.0, 0.5)), kExact);
}

// The conjugate force conserves linear and angular momentum and, with the power V σ : L, energy
// exactly (solid_stress.hpp): on a jittered patch of 7 × 5 particles with random velocities and
// random symmetric stresses, Σ F = 0, Σ x × F = 0 and Σ v·F + Σ V σ:L = 0 to round-off. Scales:
// |F| ~ σ h ~ 1e6, so 1e-9 relative to Σ|F| (or Σ|v·F|) is round-off with margin; a force with a
// sign or transpose wrong is off by O(1). Both estimators, and a patch that is not symmetric.
TEST(SolidStress, ConjugateForceConservesMomentumAngularMomentumAndEnergy) {
  for (SolidGradient kind : {SolidGradient::Linear, SolidGradient::Quadratic}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Node> nodes;
    for (int ix = 0; ix < 7; ++ix)
      for (int iy = 0; iy < 5; ++iy) {
        Node n;
        n.x = Vec2(ix + 0.1 * u(rng), iy + 0.1 * u(rng));
        n.v = Vec2(u(rng), u(rng));
        n.h = 1.3 * (1.0 + 0.05 * u(rng));
        n.V = 1.0 + 0.1 * u(rng), n.rho = 7800.0;
        const double sxy = 1e6 * u(rng);
        n.sigma << 1e6 * u(rng), sxy, sxy, 1e6 * u(rng);
        nodes.push_back(n);
      }
    SolidStress<2> solid(kind);
    solid.begin(
        nodes.size(), [](std::size_t) { return true; }, 1);
    for (std::uint32_t k = 0; k < nodes.size(); ++k)
      for (std::uint32_t l = k + 1; l < nodes.size(); ++l)
        if ((nodes[k].x - nodes[l].x).norm() < 2.0 * 0.5 * (nodes[k].h + nodes[l].h))
          solid.addPair(0, k, l);
    solid.finish([&](std::size_t k) { return nodes[k]; }, [](std::size_t) { return true; },
                 KernelKind::CubicSpline);
    Vec2 force = Vec2::Zero();
    double torque = 0.0, power = 0.0, scale_f = 0.0, scale_p = 0.0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const auto& r = solid.rates(k);
      force += r.force;
      torque += nodes[k].x.x() * r.force.y() - nodes[k].x.y() * r.force.x();
      power += nodes[k].v.dot(r.force) + r.power;
      scale_f += r.force.norm();
      scale_p += std::abs(nodes[k].v.dot(r.force));
    }
    EXPECT_LT(force.norm(), 1e-9 * scale_f) << int(kind);
    EXPECT_LT(std::abs(torque), 1e-9 * 7.0 * scale_f) << int(kind);  // lever arm ≤ 7
    EXPECT_LT(std::abs(power), 1e-9 * scale_p) << int(kind);
  }
}

// Rates::two_hop = Σ_j |g_ji| s_j (s_j = Σ_k |g_jk| + |Σ_k g_jk|, the neighbour's row stiffness),
// the time-step measure of numerics.solid_dt_bound = "two_hop". Checked against a brute-force
// evaluation from each neighbour's own fit (gradientWeights) on a plate 4 rows thick, at every
// particle of the middle column (surface rows and inner rows), and, inside a full lattice (a
// particle 7 rows deep in a 15 × 15 block), against its exact value s²: there g_ji = −g_ij by the
// lattice's symmetry and Σ_j g_ij = 0, so τ = s · Σ_j |g_ij| = s². Round-off bound as kExact.
TEST(SolidStress, TwoHopStiffnessIsTheNeighboursRowSumsWeightedByTheirFitsOfI) {
  for (const int rows : {4, 15}) {
    const int cols = 15;
    std::vector<Node> nodes;
    for (int ix = 0; ix < cols; ++ix)
      for (int iy = 0; iy < rows; ++iy) {
        Node n;
        n.x = Vec2(ix, iy), n.h = 1.3, n.V = 1.0, n.rho = 7800.0;
        nodes.push_back(n);
      }
    auto within = [&](std::size_t a, std::size_t b) {
      return (nodes[a].x - nodes[b].x).norm() < 2.0 * 0.5 * (nodes[a].h + nodes[b].h);
    };
    SolidStress<2> solid(SolidGradient::Quadratic);
    solid.twoHop(true);
    solid.begin(
        nodes.size(), [](std::size_t) { return true; }, 1);
    for (std::uint32_t k = 0; k < nodes.size(); ++k)
      for (std::uint32_t l = k + 1; l < nodes.size(); ++l)
        if (within(k, l)) solid.addPair(0, k, l);
    solid.finish([&](std::size_t k) { return nodes[k]; }, [](std::size_t) { return true; },
                 KernelKind::CubicSpline);
    // Node j's weights over its neighbours in ascending order, as the class holds them.
    auto fitOf = [&](std::size_t j, std::vector<std::size_t>& order) {
      std::vector<Node> local{nodes[j]};
      order.clear();
      for (std::size_t k = 0; k < nodes.size(); ++k)
        if (k != j && within(j, k)) local.push_back(nodes[k]), order.push_back(k);
      return SolidStress<2>::gradientWeights(SolidGradient::Quadratic, KernelKind::CubicSpline,
                                             local);
    };
    auto rowStiffness = [](const std::vector<Vec2>& g) {
      double sum_abs = 0.0;
      Vec2 sum = Vec2::Zero();
      for (const Vec2& w : g) sum_abs += w.norm(), sum += w;
      return sum_abs + sum.norm();
    };
    const int x_mid = cols / 2;
    for (int iy = 0; iy < rows; ++iy) {
      const std::size_t i = std::size_t(x_mid * rows + iy);
      std::vector<std::size_t> order_i, order_j;
      fitOf(i, order_i);
      double expected = 0.0;
      for (const std::size_t j : order_i) {
        const std::vector<Vec2> g_j = fitOf(j, order_j);
        const auto at = std::find(order_j.begin(), order_j.end(), i) - order_j.begin();
        expected += g_j[std::size_t(at)].norm() * rowStiffness(g_j);
      }
      const auto& r = solid.rates(i);
      EXPECT_NEAR(r.two_hop, expected, kExact * expected) << rows << " rows, row " << iy;
      EXPECT_NEAR(r.stiffness, rowStiffness(fitOf(i, order_i)), kExact * r.stiffness);
      if (rows == 15 && iy == 7) {
        EXPECT_NEAR(std::sqrt(r.two_hop), r.stiffness, kExact * r.stiffness) << "full lattice";
      }
    }
  }
}
