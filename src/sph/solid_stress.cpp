// The conjugate stress divergence of a consistent gradient; see solid_stress.hpp.
// GCC 12 reports Eigen's LDLT of the 9 × 9 moment matrix of the 3D quadratic fit as maybe reading
// an uninitialised sign vector (a false positive in Eigen's BooleanRedux.h: the factorisation sets
// it first). The warning's location is in the Eigen headers, so it is silenced for them alone.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Cholesky>
#include <Eigen/Core>
#pragma GCC diagnostic pop

#include "sph/solid_stress.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "sph/kernel.hpp"

namespace undex {
namespace {

// Reciprocal condition number below which the quadratic fit is degenerate (a support with fewer
// than three distinct rows across, e.g. a plate two particles thick: there Δy² is a multiple of
// Δy) and the linear fit is used instead. The scaled moment matrix of a full support has rcond
// ~1e-2; an exactly degenerate one ~1e-17.
constexpr double kMinRcond = 1e-6;
// The Bonet–Lok matrix B ≈ I inside, det B ≈ 0.1 at the corner of a patch (measured); below
// 0.01 (neighbours nearly on a line: a fragment of two or three particles) the raw kernel
// gradient is used, the one estimator here that is not exact for linear fields.
constexpr double kMinDetB = 0.01;
// Largest accepted h (Σ|g| + |Σg|) of a fit (the kernel form's is 15/7 inside a lattice): the
// surface rows of a plate reach 5.9 (measured), and fits of a few scattered particles (a fragment,
// a tearing neck) reach far more, which would cut every particle's time step (PairRates bounds dt
// by this stiffness). Such a particle takes the next, softer estimator instead.
constexpr double kMaxStiffness = 6.0;

template <int Dim>
constexpr int quadraticBasisSize() {
  return Dim + Dim * (Dim + 1) / 2;
}

// The second-order Taylor basis at offset d (in units of h_i): d_a, then d_a d_b / (1 + δ_ab)
// for a ≤ b, so that the fitted coefficients are the first and second derivatives times h^k.
template <int Dim>
Eigen::Matrix<double, quadraticBasisSize<Dim>(), 1> quadraticBasis(const Vec<Dim>& d) {
  Eigen::Matrix<double, quadraticBasisSize<Dim>(), 1> p;
  int n = 0;
  for (int a = 0; a < Dim; ++a) p[n++] = d[a];
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b) p[n++] = a == b ? 0.5 * d[a] * d[a] : d[a] * d[b];
  return p;
}

// Weighted least squares over the basis of size NB (NB = Dim: linear; else quadratic) of
// f_j − f_i = P(d_j)·a, weights ω_j = V_j W(r_ij, h_ij): g_j = [A⁻¹ ω_j P_j]_{0..Dim−1} / h_i,
// A = Σ_j ω_j P_j P_jᵀ. Returns false where A is degenerate.
template <int Dim, int NB, class Kernel, class Neighbour>
bool leastSquaresWeights(const typename SolidStress<Dim>::Node& i, std::size_t count,
                         Neighbour&& nb, Vec<Dim>* g) {
  using VecB = Eigen::Matrix<double, NB, 1>;
  using MatB = Eigen::Matrix<double, NB, NB>;
  auto basis = [](const Vec<Dim>& d) -> VecB {
    if constexpr (NB == Dim)
      return d;
    else
      return quadraticBasis<Dim>(d);
  };
  const double s = i.h;
  MatB A = MatB::Zero();
  for (std::size_t n = 0; n < count; ++n) {
    const auto& j = nb(n);
    const Vec<Dim> dx = j.x - i.x;
    const double w = j.V * Kernel::value(dx.norm(), 0.5 * (i.h + j.h));
    const VecB p = basis(Vec<Dim>(dx / s));
    A.noalias() += (w * p) * p.transpose();
  }
  MatB Ainv;
  if constexpr (NB == 1) {  // 1D linear: a number (Eigen's 1 × 1 LDLT trips GCC's bounds check)
    if (!(A(0, 0) > 0.0)) return false;
    Ainv(0, 0) = 1.0 / A(0, 0);
  } else {
    const Eigen::LDLT<MatB> ldlt(A);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() >= kMinRcond)) return false;
    Ainv = ldlt.solve(MatB::Identity());
  }
  for (std::size_t n = 0; n < count; ++n) {
    const auto& j = nb(n);
    const Vec<Dim> dx = j.x - i.x;
    const double w = j.V * Kernel::value(dx.norm(), 0.5 * (i.h + j.h));
    const VecB u = Ainv * VecB(w * basis(Vec<Dim>(dx / s)));
    g[n] = u.template head<Dim>() / s;
  }
  return true;
}

// Bonet & Lok (1999) corrected kernel gradient: g_j = B⁻¹ V_j ∇_iW_ij with
// B = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i), exact for linear fields; the raw V_j ∇_iW_ij where B is
// nearly singular.
template <int Dim, class Kernel, class Neighbour>
void correctedKernelWeights(const typename SolidStress<Dim>::Node& i, std::size_t count,
                            Neighbour&& nb, Vec<Dim>* g) {
  Mat<Dim> B = Mat<Dim>::Zero();
  for (std::size_t n = 0; n < count; ++n) {
    const auto& j = nb(n);
    const Vec<Dim> xij = i.x - j.x;
    const double r = xij.norm();
    g[n] = xij * (j.V * Kernel::derivative(r, 0.5 * (i.h + j.h)) / r);  // V_j ∇_iW_ij
    B -= g[n] * xij.transpose();
  }
  if (std::abs(B.determinant()) < kMinDetB) return;
  const Mat<Dim> Binv = B.inverse();
  for (std::size_t n = 0; n < count; ++n) g[n] = Binv * g[n];
}

// h_i (Σ_j |g_ij| + |Σ_j g_ij|): the operator's stiffness in units of 1/h (Rates::stiffness).
template <int Dim>
double scaledStiffness(double h, const Vec<Dim>* g, std::size_t count) {
  double sum_abs = 0.0;
  Vec<Dim> sum = Vec<Dim>::Zero();
  for (std::size_t n = 0; n < count; ++n) sum_abs += g[n].norm(), sum += g[n];
  return h * (sum_abs + sum.norm());
}

// The quadratic fit, else (degenerate, or stiffer than kMaxStiffness) the linear least-squares
// fit, else Bonet & Lok's corrected kernel gradient (the raw kernel gradient V_j ∇_iW_ij only
// where B is nearly singular: a pair of strong particles always has a stress force). All but
// the raw one are exact for linear fields, which is what conserves angular momentum.
template <int Dim, class Kernel, class Neighbour>
void weightsOf(SolidGradient kind, const typename SolidStress<Dim>::Node& i, std::size_t count,
               Neighbour&& nb, Vec<Dim>* g) {
  auto acceptable = [&] { return scaledStiffness<Dim>(i.h, g, count) <= kMaxStiffness; };
  if (kind == SolidGradient::Quadratic) {
    if (leastSquaresWeights<Dim, quadraticBasisSize<Dim>(), Kernel>(i, count, nb, g) &&
        acceptable())
      return;
    if (leastSquaresWeights<Dim, Dim, Kernel>(i, count, nb, g) && acceptable()) return;
  }
  correctedKernelWeights<Dim, Kernel>(i, count, nb, g);
}

}  // namespace

template <int Dim>
void SolidStress<Dim>::buildNeighbours() {
  const std::size_t ns = strong_.size();
  row_.assign(ns + 1, 0);
  auto sameBody = [&](std::uint32_t a, std::uint32_t b) { return nodes_[a].mat == nodes_[b].mat; };
  for (const auto& stripe : stripe_pairs_)
    for (const auto& [k, l] : stripe) {
      const auto a = std::uint32_t(index_[k]), b = std::uint32_t(index_[l]);
      if (!sameBody(a, b)) continue;
      ++row_[a + 1], ++row_[b + 1];
    }
  for (std::size_t s = 0; s < ns; ++s) row_[s + 1] += row_[s];
  nbr_.resize(row_[ns]);
  fill_.assign(row_.begin(), row_.end() - 1);
  for (const auto& stripe : stripe_pairs_)
    for (const auto& [k, l] : stripe) {
      const auto a = std::uint32_t(index_[k]), b = std::uint32_t(index_[l]);
      if (!sameBody(a, b)) continue;
      nbr_[fill_[a]++] = b;
      nbr_[fill_[b]++] = a;
    }
    // Ascending neighbours: the sums below then do not depend on the stripes' order or the threads.
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < ns; ++s)
    std::sort(nbr_.begin() + row_[s], nbr_.begin() + row_[s + 1]);
}

template <int Dim>
void SolidStress<Dim>::fitWeights(KernelKind kernel) {
  const std::size_t ns = strong_.size();
  g_.resize(nbr_.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t s = 0; s < ns; ++s) {
    const std::size_t r0 = row_[s], count = row_[s + 1] - r0;
    auto nb = [&](std::size_t n) -> const Node& { return nodes_[nbr_[r0 + n]]; };
    if (kernel == KernelKind::WendlandC2)
      weightsOf<Dim, WendlandC2<Dim>>(kind_, nodes_[s], count, nb, g_.data() + r0);
    else
      weightsOf<Dim, CubicSpline<Dim>>(kind_, nodes_[s], count, nb, g_.data() + r0);
  }
}

// g_ba: a's weight in b's fit, found in b's ascending row (a is there: pairs are symmetric).
template <int Dim>
const Vec<Dim>& SolidStress<Dim>::weightInRowOf(std::uint32_t b, std::uint32_t a) const {
  const auto first = nbr_.begin() + row_[b], last = nbr_.begin() + row_[b + 1];
  return g_[std::size_t(std::lower_bound(first, last, a) - nbr_.begin())];
}

// Σ_j |g_aj| + |Σ_j g_aj| over node a's row (Rates::stiffness).
template <int Dim>
double SolidStress<Dim>::rowStiffness(std::size_t a) const {
  Vec<Dim> sum_g = Vec<Dim>::Zero();
  double sum_abs_g = 0.0;
  for (std::uint32_t n = row_[a]; n < row_[a + 1]; ++n) sum_g += g_[n], sum_abs_g += g_[n].norm();
  return sum_abs_g + sum_g.norm();
}

template <int Dim>
void SolidStress<Dim>::conjugateRates() {
  const std::size_t ns = strong_.size();
  rates_.resize(ns);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < ns; ++a) {
    if (!real_[a]) continue;
    const Node& A = nodes_[a];
    Rates out{Mat<Dim>::Zero(), Vec<Dim>::Zero(), 0.0, 0.0, 0.0};
    Vec<Dim> sum_g = Vec<Dim>::Zero();
    for (std::uint32_t n = row_[a]; n < row_[a + 1]; ++n) {
      const std::uint32_t b = nbr_[n];
      const Node& B = nodes_[b];
      out.L += (B.v - A.v) * g_[n].transpose();
      sum_g += g_[n];
      out.force -= B.V * (B.sigma * weightInRowOf(b, std::uint32_t(a)));
    }
    out.force += A.V * (A.sigma * sum_g);
    out.power = A.V * A.sigma.cwiseProduct(out.L).sum();
    out.drho = -A.rho * out.L.trace();
    out.stiffness = rowStiffness(a);
    rates_[a] = out;
  }
}

// Σ_j |g_ji| s_j for every real node. The neighbours' s_j over their own rows, ghosts included
// (a real node's is in its Rates already): a mirror ghost's fit is complete within 2h of the real
// particles (the ghost layer is 4h deep), so its s_j is its real twin's. MPI halos are as deep,
// but the two-hop bound has not been run under MPI.
template <int Dim>
void SolidStress<Dim>::twoHopStiffness() {
  const std::size_t ns = strong_.size();
  row_stiffness_.resize(ns);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t b = 0; b < ns; ++b)
    row_stiffness_[b] = real_[b] ? rates_[b].stiffness : rowStiffness(b);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t a = 0; a < ns; ++a) {
    if (!real_[a]) continue;
    double two_hop = 0.0;
    for (std::uint32_t n = row_[a]; n < row_[a + 1]; ++n) {
      const std::uint32_t b = nbr_[n];
      two_hop += weightInRowOf(b, std::uint32_t(a)).norm() * row_stiffness_[b];
    }
    rates_[a].two_hop = two_hop;
  }
}

template <int Dim>
std::vector<Vec<Dim>> SolidStress<Dim>::gradientWeights(SolidGradient kind, KernelKind kernel,
                                                        const std::vector<Node>& nodes) {
  std::vector<Vec<Dim>> g(nodes.size() - 1);
  auto nb = [&](std::size_t n) -> const Node& { return nodes[n + 1]; };
  if (kernel == KernelKind::WendlandC2)
    weightsOf<Dim, WendlandC2<Dim>>(kind, nodes[0], g.size(), nb, g.data());
  else
    weightsOf<Dim, CubicSpline<Dim>>(kind, nodes[0], g.size(), nb, g.data());
  return g;
}

template <int Dim>
std::size_t SolidStress<Dim>::bytes() const {
  std::size_t b = index_.capacity() * 4 + strong_.capacity() * 4 +
                  nodes_.capacity() * sizeof(Node) + real_.capacity() +
                  (row_.capacity() + fill_.capacity() + nbr_.capacity()) * 4 +
                  g_.capacity() * sizeof(Vec<Dim>) + rates_.capacity() * sizeof(Rates) +
                  row_stiffness_.capacity() * sizeof(double);
  for (const auto& p : stripe_pairs_) b += p.capacity() * sizeof(p[0]);
  return b;
}

template <int Dim>
void SolidStress<Dim>::release() {
  const bool two_hop = two_hop_;
  *this = SolidStress<Dim>(kind_);
  two_hop_ = two_hop;
}

template class SolidStress<1>;
template class SolidStress<2>;
template class SolidStress<3>;

}  // namespace undex
