// Kernel normalisation and gradient consistency (exact: ∫W dV = 1; dW/dr matches a finite
// difference). Tolerances are quadrature errors of the sums used, stated per test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sph/kernel.hpp"

using namespace undex;

template <class K>
double integrate1D(double h) {
  // ∫ W dx by the midpoint rule with 20000 cells over [−2h, 2h]: error O(1e-9).
  const int n = 20000;
  const double a = -2.0 * h, dx = 4.0 * h / n;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += K::value(std::abs(a + (i + 0.5) * dx), h) * dx;
  return s;
}
template <class K>
double integrate2D(double h) {
  // ∫ W 2πr dr, midpoint rule in r.
  const int n = 20000;
  const double dr = 2.0 * h / n;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    s += K::value(r, h) * 2.0 * std::numbers::pi * r * dr;
  }
  return s;
}

TEST(Kernel, CubicSplineIsNormalised) {
  EXPECT_NEAR(integrate1D<CubicSpline<1>>(0.013), 1.0, 1e-8);
  EXPECT_NEAR(integrate2D<CubicSpline<2>>(0.013), 1.0, 1e-8);
}

TEST(Kernel, WendlandC2IsNormalised) {
  EXPECT_NEAR(integrate1D<WendlandC2<1>>(0.02), 1.0, 1e-8);
  EXPECT_NEAR(integrate2D<WendlandC2<2>>(0.02), 1.0, 1e-8);
}

template <class K>
void checkDerivative(double h) {
  for (double q = 0.05; q < 2.0; q += 0.1) {
    const double r = q * h, eps = 1e-7 * h;
    const double fd = (K::value(r + eps, h) - K::value(r - eps, h)) / (2 * eps);
    // central difference error O(eps²·W''') ≪ 1e-6 relative to the kernel scale W(0)/h
    EXPECT_NEAR(K::derivative(r, h), fd, 1e-6 * K::value(0.0, h) / h) << "q = " << q;
  }
  EXPECT_EQ(K::value(2.0 * h, h), 0.0);
  EXPECT_EQ(K::derivative(2.0 * h, h), 0.0);
}

TEST(Kernel, DerivativesMatchFiniteDifferences) {
  checkDerivative<CubicSpline<1>>(0.01);
  checkDerivative<CubicSpline<2>>(0.01);
  checkDerivative<WendlandC2<1>>(0.01);
  checkDerivative<WendlandC2<2>>(0.01);
}
