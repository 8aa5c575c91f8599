// Smoothing kernels with support radius 2h, dimension-generic. W [1/m^Dim], dW/dr [1/m^(Dim+1)].
// Templated on the scalar type R (double; float for the float32 pair loop,
// numerics.pair_precision); R is named, never deduced (Kernel::template derivative<float>(r, h));
// with the default double every operation is the double one.
#pragma once
#include <cmath>
#include <numbers>
#include <type_traits>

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
  template <class R>
  static R hPow(R h) {
    if constexpr (Dim == 1) return h;
    if constexpr (Dim == 2) return h * h;
    return h * h * h;
  }
  template <class R = double>
  static R value(std::type_identity_t<R> r, std::type_identity_t<R> h) {
    const R q = r / h;
    const R s = R(sigma()) / hPow(h);
    if (q < R(1)) return s * (R(1) - R(1.5) * q * q + R(0.75) * q * q * q);
    if (q < R(2)) {
      const R t = R(2) - q;
      return s * R(0.25) * t * t * t;
    }
    return R(0);
  }
  template <class R = double>
  static R derivative(std::type_identity_t<R> r, std::type_identity_t<R> h) {
    const R q = r / h;
    const R s = R(sigma()) / (hPow(h) * h);
    if (q < R(1)) return s * (R(-3) * q + R(2.25) * q * q);
    if (q < R(2)) {
      const R t = R(2) - q;
      return s * (R(-0.75) * t * t);
    }
    return R(0);
  }
};

// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), support 2h. With s = q/2:
//   1D: W = 5/(8h) (1−s)³(3s+1);  2D: W = 7/(4πh²) (1−s)⁴(4s+1);  3D: 21/(16πh³) (1−s)⁴(4s+1).
template <int Dim>
struct WendlandC2 {
  static constexpr double kSupport = 2.0;
  template <class R = double>
  static R value(std::type_identity_t<R> r, std::type_identity_t<R> h) {
    const R s = R(0.5) * r / h;
    if (s >= R(1)) return R(0);
    const R t = R(1) - s;
    if constexpr (Dim == 1) return R(5) / (R(8) * h) * t * t * t * (R(3) * s + R(1));
    if constexpr (Dim == 2)
      return R(7) / (R(4 * std::numbers::pi) * h * h) * t * t * t * t * (R(4) * s + R(1));
    return R(21) / (R(16 * std::numbers::pi) * h * h * h) * t * t * t * t * (R(4) * s + R(1));
  }
  template <class R = double>
  static R derivative(std::type_identity_t<R> r, std::type_identity_t<R> h) {
    const R s = R(0.5) * r / h;
    if (s >= R(1)) return R(0);
    const R t = R(1) - s;
    // dW/dr = dW/ds · 1/(2h)
    if constexpr (Dim == 1) return R(5) / (R(8) * h) * (R(-12) * s * t * t) / (R(2) * h);
    if constexpr (Dim == 2)
      return R(7) / (R(4 * std::numbers::pi) * h * h) * (R(-20) * s * t * t * t) / (R(2) * h);
    return R(21) / (R(16 * std::numbers::pi) * h * h * h) * (R(-20) * s * t * t * t) / (R(2) * h);
  }
};

// The other of the two kernels: the one a conjugate solid gradient's strong pairs use where
// numerics.solid_kernel differs from numerics.kernel (PairRates::pairLoop, pair_batch.cpp).
template <class Kernel>
struct OtherKernel;
template <int Dim>
struct OtherKernel<CubicSpline<Dim>> {
  using type = WendlandC2<Dim>;
};
template <int Dim>
struct OtherKernel<WendlandC2<Dim>> {
  using type = CubicSpline<Dim>;
};

}  // namespace undex
