// Shape and Body membership (declared in case/scene.hpp). Shapes are half-open so that two
// bodies sharing a boundary never both claim a lattice point on it: a disk holds r < R, an
// annulus r_in ≤ r < r_out, a rectangle or box min ≤ p < max, a cylinder r_in ≤ r < R with
// axis_min ≤ a < axis_max along its axis.
#include "case/scene.hpp"

namespace undex {

namespace {
bool inRadii(double r2, double r_in, double r_out) {
  return r2 >= r_in * r_in && r2 < r_out * r_out;
}
}  // namespace

bool Shape::contains(const Vec3& p) const {
  switch (kind) {
    case Kind::Disk:
      return (p.head<2>() - center_m.head<2>()).squaredNorm() < radius_m * radius_m;
    case Kind::Annulus:
      return inRadii((p.head<2>() - center_m.head<2>()).squaredNorm(), inner_radius_m, radius_m);
    case Kind::Rectangle:
      return p.x() >= min_m.x() && p.x() < max_m.x() && p.y() >= min_m.y() && p.y() < max_m.y();
    case Kind::Sphere:
      return inRadii((p - center_m).squaredNorm(), inner_radius_m, radius_m);
    case Kind::Box:
      return (p.array() >= min_m.array()).all() && (p.array() < max_m.array()).all();
    case Kind::Cylinder: {
      const double a = p[axis];
      if (!(a >= axis_min_m && a < axis_max_m)) return false;
      Vec3 d = p - center_m;
      d[axis] = 0.0;
      return inRadii(d.squaredNorm(), inner_radius_m, radius_m);
    }
  }
  return false;
}

void Shape::bounds(Vec3& lo, Vec3& hi) const {
  switch (kind) {
    case Kind::Rectangle:
      lo = Vec3(min_m.x(), min_m.y(), 0.0), hi = Vec3(max_m.x(), max_m.y(), 0.0);
      return;
    case Kind::Box:
      lo = min_m, hi = max_m;
      return;
    case Kind::Disk:
    case Kind::Annulus:
      lo = center_m - Vec3(radius_m, radius_m, 0.0), hi = center_m + Vec3(radius_m, radius_m, 0.0);
      lo.z() = hi.z() = 0.0;
      return;
    case Kind::Sphere:
      lo = center_m - Vec3::Constant(radius_m), hi = center_m + Vec3::Constant(radius_m);
      return;
    case Kind::Cylinder:
      lo = center_m - Vec3::Constant(radius_m), hi = center_m + Vec3::Constant(radius_m);
      lo[axis] = axis_min_m, hi[axis] = axis_max_m;
      return;
  }
}

bool Body::contains(const Vec3& p) const {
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
