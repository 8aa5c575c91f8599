// Mean density in spherical shells of one width about the origin: the Sedov–Taylor tests' measure
// of where the blast front is (the densest shell), overall or within a cone of directions (one
// DensityShells per cone).
#pragma once
#include <algorithm>
#include <vector>

namespace undex::test_support {

class DensityShells {
 public:
  DensityShells(int shells, double width_m) : width_(width_m), sum_(shells), count_(shells) {}

  // A particle of density ρ at distance d from the origin (beyond the last shell: the last).
  void add(double d_m, double rho) {
    const int b = std::min(int(sum_.size()) - 1, int(d_m / width_));
    sum_[b] += rho, count_[b] += 1;
  }

  // The centre radius of the shell with the largest mean density [m]; that mean in *rho_mean.
  double densest(double* rho_mean = nullptr) const {
    std::size_t best = 0;
    for (std::size_t b = 0; b < sum_.size(); ++b)
      if (count_[b] > 0 && mean(b) > (count_[best] > 0 ? mean(best) : 0.0)) best = b;
    if (rho_mean) *rho_mean = mean(best);
    return (double(best) + 0.5) * width_;
  }

 private:
  double mean(std::size_t b) const { return sum_[b] / count_[b]; }
  double width_;
  std::vector<double> sum_, count_;
};

}  // namespace undex::test_support
