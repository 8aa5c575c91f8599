// Plain fixed-size vectors and matrices for the batched (vector) pair loop (sph/pair_batch.hpp).
// The named pair equations of sph/equations.hpp are templates on their vector and matrix types;
// the scalar loop calls them with Eigen's, the batched loop with these. Eigen's own SSE packets
// for 2-vectors are opaque to the compiler's loop vectoriser, these are plain scalar arrays that
// it widens across pairs (one pair per vector lane). Every operation is written in the order
// Eigen evaluates it (a dot product from the first component on; a matrix–vector product row by
// row, column by column), so that a lane computes exactly what the scalar loop computes.
#pragma once

namespace undex {

template <class R, int Dim>
struct PlainVec {
  R a[Dim];
  R& operator[](int i) { return a[i]; }
  R operator[](int i) const { return a[i]; }
  R dot(const PlainVec& o) const {
    R s = a[0] * o.a[0];
    for (int i = 1; i < Dim; ++i) s += a[i] * o.a[i];
    return s;
  }
  PlainVec& operator+=(const PlainVec& o) {
    for (int i = 0; i < Dim; ++i) a[i] += o.a[i];
    return *this;
  }
};
template <class R, int Dim>
inline PlainVec<R, Dim> operator+(const PlainVec<R, Dim>& x, const PlainVec<R, Dim>& y) {
  PlainVec<R, Dim> r;
  for (int i = 0; i < Dim; ++i) r.a[i] = x.a[i] + y.a[i];
  return r;
}
template <class R, int Dim>
inline PlainVec<R, Dim> operator-(const PlainVec<R, Dim>& x, const PlainVec<R, Dim>& y) {
  PlainVec<R, Dim> r;
  for (int i = 0; i < Dim; ++i) r.a[i] = x.a[i] - y.a[i];
  return r;
}
template <class R, int Dim>
inline PlainVec<R, Dim> operator-(const PlainVec<R, Dim>& x) {
  PlainVec<R, Dim> r;
  for (int i = 0; i < Dim; ++i) r.a[i] = -x.a[i];
  return r;
}
template <class R, int Dim>
inline PlainVec<R, Dim> operator*(R s, const PlainVec<R, Dim>& x) {
  PlainVec<R, Dim> r;
  for (int i = 0; i < Dim; ++i) r.a[i] = s * x.a[i];
  return r;
}

// Row-major Dim × Dim matrix: (i, j) is a[i * Dim + j].
template <class R, int Dim>
struct PlainMat {
  R a[Dim * Dim];
  R& operator()(int i, int j) { return a[i * Dim + j]; }
  R operator()(int i, int j) const { return a[i * Dim + j]; }
  PlainMat& operator+=(const PlainMat& o) {
    for (int i = 0; i < Dim * Dim; ++i) a[i] += o.a[i];
    return *this;
  }
  PlainMat& operator-=(const PlainMat& o) {
    for (int i = 0; i < Dim * Dim; ++i) a[i] -= o.a[i];
    return *this;
  }
};
template <class R, int Dim>
inline PlainMat<R, Dim> operator+(const PlainMat<R, Dim>& x, const PlainMat<R, Dim>& y) {
  PlainMat<R, Dim> r;
  for (int i = 0; i < Dim * Dim; ++i) r.a[i] = x.a[i] + y.a[i];
  return r;
}
template <class R, int Dim>
inline PlainMat<R, Dim> operator*(R s, const PlainMat<R, Dim>& x) {
  PlainMat<R, Dim> r;
  for (int i = 0; i < Dim * Dim; ++i) r.a[i] = s * x.a[i];
  return r;
}
// M v: component i is Σ_j M(i, j) v_j from j = 0 on (Eigen's lazy product order).
template <class R, int Dim>
inline PlainVec<R, Dim> operator*(const PlainMat<R, Dim>& m, const PlainVec<R, Dim>& v) {
  PlainVec<R, Dim> r;
  for (int i = 0; i < Dim; ++i) {
    R s = m.a[i * Dim] * v.a[0];
    for (int j = 1; j < Dim; ++j) s += m.a[i * Dim + j] * v.a[j];
    r.a[i] = s;
  }
  return r;
}
// The outer product u ⊗ w (what Eigen's u * w.transpose() gives).
template <class R, int Dim>
inline PlainMat<R, Dim> outer(const PlainVec<R, Dim>& u, const PlainVec<R, Dim>& w) {
  PlainMat<R, Dim> r;
  for (int i = 0; i < Dim; ++i)
    for (int j = 0; j < Dim; ++j) r.a[i * Dim + j] = u.a[i] * w.a[j];
  return r;
}

}  // namespace undex
