#include "geometry/fill_level.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace undex {

double diskAreaBelow(double r, double level) {
  if (r <= 0.0 || level <= -r) return 0.0;
  if (level >= r) return std::numbers::pi * r * r;
  return r * r * std::acos(-level / r) + level * std::sqrt(r * r - level * level);
}

double annulusAreaBelow(double r_in, double r_out, double level) {
  return diskAreaBelow(r_out, level) - diskAreaBelow(r_in, level);
}

double fillLevelForFraction(double r_in, double r_out, double fraction) {
  if (fraction <= 0.0) return -r_out;
  if (fraction >= 1.0) return r_out;
  const double target = fraction * std::numbers::pi * (r_out * r_out - r_in * r_in);
  double lo = -r_out, hi = r_out;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (annulusAreaBelow(r_in, r_out, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace undex
