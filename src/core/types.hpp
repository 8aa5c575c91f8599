// Fixed-size vectors and tensors for dimension-generic SPH (Dim = 1, 2 or 3). SI units throughout.
#pragma once
#include <Eigen/Core>

namespace undex {

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;
template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;

using Vec2 = Vec<2>;
using Mat2 = Mat<2>;
using Vec3 = Vec<3>;

// The case file's points are 3D (z = 0 in the plane scenes); the plane solver's are 2D.
inline Vec2 xy(const Vec3& p) {
  return p.head<2>();
}
inline Vec3 xyz(const Vec2& p) {
  return Vec3(p.x(), p.y(), 0.0);
}

}  // namespace undex
