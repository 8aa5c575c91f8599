// Shape and Body membership (declared in case/scene.hpp). Shapes are half-open so that two
// bodies sharing a boundary never both claim a lattice point on it: a disk holds r < R, an
// annulus r_in ≤ r < r_out, a rectangle min ≤ p < max.
#include "case/scene.hpp"

namespace undex {

bool Shape::contains(const Vec2& p) const {
  switch (kind) {
    case Kind::Disk:
      return (p - center_m).squaredNorm() < radius_m * radius_m;
    case Kind::Annulus: {
      const double r2 = (p - center_m).squaredNorm();
      return r2 >= inner_radius_m * inner_radius_m && r2 < radius_m * radius_m;
    }
    case Kind::Rectangle:
      return p.x() >= min_m.x() && p.x() < max_m.x() && p.y() >= min_m.y() && p.y() < max_m.y();
  }
  return false;
}

void Shape::bounds(Vec2& lo, Vec2& hi) const {
  if (kind == Kind::Rectangle) {
    lo = min_m;
    hi = max_m;
  } else {
    lo = center_m - Vec2::Constant(radius_m);
    hi = center_m + Vec2::Constant(radius_m);
  }
}

bool Body::contains(const Vec2& p) const {
  if (fill_below_y_m && !(p.y() < *fill_below_y_m)) return false;
  bool in = false;
  for (const Shape& s : add) {
    if (s.contains(p)) {
      in = true;
      break;
    }
  }
  if (!in) return false;
  for (const Shape& s : subtract)
    if (s.contains(p)) return false;
  for (const Shape& s : within)
    if (!s.contains(p)) return false;
  return true;
}

}  // namespace undex
