// The one place where per-particle values meet into one number: the time-step bound, the
// largest smoothing length, energy, momentum and mass sums, the bounding box, the blow-up
// checks. In one process each reduction returns the local value; under MPI (domain
// decomposition, parallel/decomposition.hpp) each is a collective over the ranks here and nowhere
// else. min, max and "any" are exact in any order; sums are taken in a fixed order (particles in
// index order, then the ranks' partial sums in rank order) so that results stay deterministic.
#pragma once
#include <algorithm>
#include <cstddef>
#include <limits>

#include "core/types.hpp"
#include "parallel/communicator.hpp"

namespace undex::parallel {

// Serial reductions over this process's particles, and the cross-process step.
class Reduction {
 public:
  Reduction() = default;  // one process
  explicit Reduction(Communicator comm) : comm_(comm) {}
  const Communicator& communicator() const { return comm_; }

  // Cross-process combination of a value this process reduced over its own particles.
  double min(double local) const { return comm_.min(local); }
  double max(double local) const { return comm_.max(local); }
  double sum(double local) const {
    if (!comm_.distributed()) return local;
    double s = 0.0;
    for (double part : comm_.allGather(&local, 1)) s += part;  // in rank order
    return s;
  }
  template <int Dim>
  Vec<Dim> sum(const Vec<Dim>& local) const {
    if (!comm_.distributed()) return local;
    const auto all = comm_.allGather(local.data(), Dim);
    Vec<Dim> s = Vec<Dim>::Zero();
    for (int r = 0; r < comm_.size(); ++r)
      for (int d = 0; d < Dim; ++d) s[d] += all[std::size_t(r) * Dim + d];
    return s;
  }
  bool any(bool local) const { return comm_.any(local); }

  // Σ_i f(i) over [0, n), in index order.
  template <class F>
  double sumOver(std::size_t n, F&& f) const {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += f(i);
    return sum(s);
  }
  // max_i f(i) over [0, n); `empty` for n = 0.
  template <class F>
  double maxOver(std::size_t n, F&& f, double empty = 0.0) const {
    double m = empty;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
    return max(m);
  }
  // The first i in [0, n) with bad(i), or n if none (the diagnostic names that particle; under MPI
  // the lowest rank with a bad particle reports it).
  template <class F>
  std::size_t firstWhere(std::size_t n, F&& bad) const {
    for (std::size_t i = 0; i < n; ++i)
      if (bad(i)) return i;
    return n;
  }

 private:
  Communicator comm_;
};

}  // namespace undex::parallel
