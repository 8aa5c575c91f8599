#include "geometry/fill_level.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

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

namespace {

// A set of disjoint x intervals [a, b], sorted (the part of a horizontal line inside a region).
using Intervals = std::vector<std::pair<double, double>>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The intervals of the line at height y inside one shape.
Intervals shapeIntervals(const Shape& s, double y) {
  Intervals out;
  if (s.kind == Shape::Kind::Rectangle) {
    if (y >= s.min_m.y() && y < s.max_m.y()) out.emplace_back(s.min_m.x(), s.max_m.x());
    return out;
  }
  const double dy = y - s.center_m.y(), cx = s.center_m.x();
  const double r_out = s.radius_m, r_in = s.kind == Shape::Kind::Annulus ? s.inner_radius_m : 0.0;
  if (std::abs(dy) >= r_out) return out;
  const double wo = std::sqrt(r_out * r_out - dy * dy);
  if (std::abs(dy) >= r_in) {
    out.emplace_back(cx - wo, cx + wo);
  } else {
    const double wi = std::sqrt(r_in * r_in - dy * dy);
    out.emplace_back(cx - wo, cx - wi);
    out.emplace_back(cx + wi, cx + wo);
  }
  return out;
}

Intervals unite(const Intervals& a, const Intervals& b) {
  Intervals all(a);
  all.insert(all.end(), b.begin(), b.end());
  std::sort(all.begin(), all.end());
  Intervals out;
  for (const auto& iv : all) {
    if (!out.empty() && iv.first <= out.back().second)
      out.back().second = std::max(out.back().second, iv.second);
    else
      out.push_back(iv);
  }
  return out;
}

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first);
    const double hi = std::min(a[i].second, b[j].second);
    if (lo < hi) out.emplace_back(lo, hi);
    (a[i].second < b[j].second ? i : j)++;
  }
  return out;
}

// a − b: a ∩ (the complement of b).
Intervals subtract(const Intervals& a, const Intervals& b) {
  Intervals complement;
  double from = -kInf;
  for (const auto& iv : b) {
    if (iv.first > from) complement.emplace_back(from, iv.first);
    from = std::max(from, iv.second);
  }
  complement.emplace_back(from, kInf);
  return intersect(a, complement);
}

}  // namespace

double bodyChordLength(const Body& body, const std::vector<SymmetryPlane>& planes, double y) {
  Intervals in;
  for (const Shape& s : body.add) in = unite(in, shapeIntervals(s, y));
  for (const Shape& s : body.subtract) in = subtract(in, shapeIntervals(s, y));
  for (const Shape& s : body.within) in = intersect(in, shapeIntervals(s, y));
  for (const SymmetryPlane& pl : planes) {
    if (pl.axis == 1) {
      if (!pl.keeps(y)) return 0.0;
      continue;
    }
    in = intersect(in,
                   {pl.keep_upper ? std::pair{pl.offset_m, kInf} : std::pair{-kInf, pl.offset_m}});
  }
  double length = 0.0;
  for (const auto& iv : in) length += iv.second - iv.first;
  return length;
}

BodyAreaProfile::BodyAreaProfile(const Body& body, const std::vector<SymmetryPlane>& planes,
                                 int strips) {
  // The heights the region can span: the add shapes' bounds, cut by the within shapes' and the
  // y planes.
  double lo = kInf, hi = -kInf;
  for (const Shape& s : body.add) {
    Vec2 a, b;
    s.bounds(a, b);
    lo = std::min(lo, a.y()), hi = std::max(hi, b.y());
  }
  for (const Shape& s : body.within) {
    Vec2 a, b;
    s.bounds(a, b);
    lo = std::max(lo, a.y()), hi = std::min(hi, b.y());
  }
  for (const SymmetryPlane& pl : planes)
    if (pl.axis == 1) pl.clip(lo, hi);
  y0_ = lo;
  if (!(hi > lo) || strips < 1) return;
  dy_ = (hi - lo) / strips;
  chord_.resize(static_cast<std::size_t>(strips));
  cumulative_.resize(chord_.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < chord_.size(); ++k) {
    chord_[k] = bodyChordLength(body, planes, y0_ + (static_cast<double>(k) + 0.5) * dy_);
    sum += chord_[k] * dy_;
    cumulative_[k] = sum;
  }
}

double BodyAreaProfile::areaBelow(double level) const {
  if (chord_.empty() || level <= y0_) return 0.0;
  const double s = (level - y0_) / dy_;
  if (s >= static_cast<double>(chord_.size())) return total();
  const auto k = static_cast<std::size_t>(s);
  return (k > 0 ? cumulative_[k - 1] : 0.0) + chord_[k] * (s - static_cast<double>(k)) * dy_;
}

double BodyAreaProfile::levelForFraction(double fraction) const {
  if (chord_.empty()) return y0_;
  const double target = std::clamp(fraction, 0.0, 1.0) * total();
  // The first strip whose top holds the target; then linear within it.
  const auto it = std::lower_bound(cumulative_.begin(), cumulative_.end(), target);
  const auto k = static_cast<std::size_t>(
      std::min(it - cumulative_.begin(), static_cast<std::ptrdiff_t>(chord_.size() - 1)));
  const double below = k > 0 ? cumulative_[k - 1] : 0.0;
  const double part = chord_[k] > 0.0 ? (target - below) / (chord_[k] * dy_) : 0.0;
  return y0_ + (static_cast<double>(k) + std::clamp(part, 0.0, 1.0)) * dy_;
}

void applyFill(Body& body, const std::vector<SymmetryPlane>& planes) {
  if (!body.fill || body.add.empty()) return;
  Body::Fill& f = *body.fill;
  Shape& s = body.add[0];
  f.annulus_inner_m = s.inner_radius_m;
  f.annulus_outer_m = s.radius_m;
  const double t = s.radius_m - s.inner_radius_m;
  switch (f.reading) {
    case Body::Fill::Reading::WholeGap:
      body.fill_below_y_m =
          s.center_m.y() + fillLevelForFraction(s.inner_radius_m, s.radius_m, f.fraction);
      break;
    case Body::Fill::Reading::Modelled: {
      Body region = body;
      region.fill_below_y_m.reset();
      region.fill.reset();
      const BodyAreaProfile profile(region, planes);
      body.fill_below_y_m =
          f.fraction >= 1.0 ? profile.top() : profile.levelForFraction(f.fraction);
      break;
    }
    case Body::Fill::Reading::LayerInner:
      s.radius_m = f.fraction >= 1.0 ? f.annulus_outer_m : s.inner_radius_m + f.fraction * t;
      break;
    case Body::Fill::Reading::LayerOuter:
      s.inner_radius_m = f.fraction >= 1.0 ? f.annulus_inner_m : s.radius_m - f.fraction * t;
      break;
  }
}

}  // namespace undex
