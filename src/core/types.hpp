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

}  // namespace undex
