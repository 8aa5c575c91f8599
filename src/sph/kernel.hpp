// Smoothing kernels with support radius 2h, dimension-generic. W [1/m^Dim], dW/dr [1/m^(Dim+1)].
#pragma once
#include <cmath>
#include <numbers>

namespace undex {

// Cubic B-spline (Monaghan & Lattanzio 1985), the paper's kernel [21]:
//   W = σ_D/h^D · {1 − 1.5q² + 0.75q³ (q<1); 0.25(2−q)³ (1≤q<2); 0}, σ = 2/3, 10/(7π), 1/π.
template <int Dim>
struct CubicSpline {
  static constexpr double kSupport = 2.0;  // in units of h
  static constexpr double sigma() {
    if constexpr (Dim == 1) return 2.0 / 3.0;
    if constexpr (Dim == 2) return 10.0 / (7.0 * std::numbers::pi);
    return 1.0 / std::numbers::pi;
  }
  static double hPow(double h) {
    if constexpr (Dim == 1) return h;
    if constexpr (Dim == 2) return h * h;
    return h * h * h;
  }
  static double value(double r, double h) {
    const double q = r / h;
    const double s = sigma() / hPow(h);
    if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return s * 0.25 * t * t * t;
    }
    return 0.0;
  }
  static double derivative(double r, double h) {
    const double q = r / h;
    const double s = sigma() / (hPow(h) * h);
    if (q < 1.0) return s * (-3.0 * q + 2.25 * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return s * (-0.75 * t * t);
    }
    return 0.0;
  }
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), support 2h. With s = q/2:
//   1D: W = 5/(8h) (1−s)³(3s+1);  2D: W = 7/(4πh²) (1−s)⁴(4s+1);  3D: 21/(16πh³) (1−s)⁴(4s+1).
template <int Dim>
struct WendlandC2 {
  static constexpr double kSupport = 2.0;
  static double value(double r, double h) {
    const double s = 0.5 * r / h;
    if (s >= 1.0) return 0.0;
    const double t = 1.0 - s;
    if constexpr (Dim == 1) return 5.0 / (8.0 * h) * t * t * t * (3.0 * s + 1.0);
    if constexpr (Dim == 2)
      return 7.0 / (4.0 * std::numbers::pi * h * h) * t * t * t * t * (4.0 * s + 1.0);
    return 21.0 / (16.0 * std::numbers::pi * h * h * h) * t * t * t * t * (4.0 * s + 1.0);
  }
  static double derivative(double r, double h) {
    const double s = 0.5 * r / h;
    if (s >= 1.0) return 0.0;
    const double t = 1.0 - s;
    // dW/dr = dW/ds · 1/(2h)
    if constexpr (Dim == 1) return 5.0 / (8.0 * h) * (-12.0 * s * t * t) / (2.0 * h);
    if constexpr (Dim == 2)
      return 7.0 / (4.0 * std::numbers::pi * h * h) * (-20.0 * s * t * t * t) / (2.0 * h);
    return 21.0 / (16.0 * std::numbers::pi * h * h * h) * (-20.0 * s * t * t * t) / (2.0 * h);
  }
};

}  // namespace undex
