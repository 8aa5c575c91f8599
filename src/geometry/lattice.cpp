#include "geometry/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/human_units.hpp"
#include "geometry/lattice3d.hpp"

namespace undex {

namespace {

struct Box {
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  bool inside(const Vec2& p) const {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  }
  bool empty() const { return !(lo.x() < hi.x() && lo.y() < hi.y()); }
};

Box bodyBox(const Body& b) {
  Box box;
  for (const Shape& s : b.add) {
    Vec2 lo, hi;
    s.bounds(lo, hi);
    box.lo = box.lo.cwiseMin(lo);
    box.hi = box.hi.cwiseMax(hi);
  }
  if (b.fill_below_y_m) box.hi.y() = std::min(box.hi.y(), *b.fill_below_y_m);
  for (const Shape& s : b.within) {
    Vec2 lo, hi;
    s.bounds(lo, hi);
    box.lo = box.lo.cwiseMax(lo);
    box.hi = box.hi.cwiseMin(hi);
  }
  return box;
}

// Clip a box to the kept side of the symmetry planes.
void clipToKept(const Scene& scene, Box& box) {
  for (const SymmetryPlane& pl : scene.numerics.symmetry) pl.clip(box.lo[pl.axis], box.hi[pl.axis]);
}

// Lattice origin: the symmetry planes' offsets (so they fall midway between lattice lines).
Vec2 latticeOrigin(const Scene& scene) {
  Vec2 o = Vec2::Zero();
  for (const SymmetryPlane& pl : scene.numerics.symmetry) o[pl.axis] = pl.offset_m;
  return o;
}

std::string bodyKey(std::size_t i) {
  return "bodies[" + std::to_string(i) + "]";
}

std::string point(const Vec2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g) m", p.x(), p.y());
  return buf;
}

[[noreturn]] void overlap(const Scene& scene, std::size_t a, std::size_t b, const Vec2& p) {
  if (a > b) std::swap(a, b);
  const Body& later = scene.bodies[b];
  throw InputError(scene.source_file, later.case_line, bodyKey(b),
                   "bodies '" + scene.bodies[a].name + "' and '" + later.name + "' overlap near " +
                       point(p) + "; remove one from the other (subtract_bodies = [\"" +
                       scene.bodies[a].name + "\"])");
}

}  // namespace

Rings ringsOf(const Shape& s, double spacing) {
  const double r_in = s.kind == Shape::Kind::Disk ? 0.0 : s.inner_radius_m;
  const double t = s.radius_m - r_in;
  const int n = std::max(1, static_cast<int>(std::lround(t / spacing)));
  return {r_in, t / n, n};
}
int particlesOnRing(double r, double dx) {
  const long n4 = std::lround(2.0 * std::numbers::pi * r / (4.0 * dx));
  return static_cast<int>(std::max(4L, 4 * n4));
}

double polarSpacing(const Shape& s, double dx) {
  const double across = s.kind == Shape::Kind::Disk || s.inner_radius_m <= 0.0
                            ? 2.0 * s.radius_m
                            : s.radius_m - s.inner_radius_m;
  return std::min(dx, across / 3.0);
}

bool keptBySymmetry(const Scene& scene, const Vec3& p) {
  for (const SymmetryPlane& pl : scene.numerics.symmetry)
    if (!pl.keeps(p[pl.axis])) return false;
  return true;
}

ParticleEstimate estimateParticleCount(const Scene& scene) {
  const double dx = scene.numerics.dx_m;
  ParticleEstimate est;
  if (!(dx > 0.0)) return est;
  if (scene.numerics.geometry == GeometryKind::ThreeD) return estimateParticleCount3d(scene);
  double total = 0.0;
  for (const Body& b : scene.bodies) {
    Box box = bodyBox(b);
    clipToKept(scene, box);
    if (box.empty()) continue;
    const Vec2 ext = box.hi - box.lo;
    const double step = std::max(dx, std::max(ext.x(), ext.y()) / 1024.0);
    const long nx = std::max(1L, std::lround(std::ceil(ext.x() / step)));
    const long ny = std::max(1L, std::lround(std::ceil(ext.y() / step)));
    const double sx = ext.x() / nx, sy = ext.y() / ny;
    long hits = 0;
    for (long j = 0; j < ny; ++j)
      for (long i = 0; i < nx; ++i) {
        const Vec2 p(box.lo.x() + (i + 0.5) * sx, box.lo.y() + (j + 0.5) * sy);
        if (b.contains(p)) ++hits;
      }
    double spacing = dx;  // polar bodies: their own (possibly finer) spacing
    if (b.lattice == Body::Lattice::Polar)
      for (const Shape& s : b.add)
        if (s.kind != Shape::Kind::Rectangle) spacing = std::min(spacing, polarSpacing(s, dx));
    total += hits * sx * sy / (spacing * spacing);
  }
  est.total = total;
  est.particles = static_cast<long long>(std::llround(std::min(total, 9e18)));
  est.bytes = total * kBytesPerParticle;
  return est;
}

void checkParticleBudget(const Scene& scene, bool force, long long limit) {
  const ParticleEstimate est = estimateParticleCount(scene);
  if (est.particles <= limit || force) return;
  throw InputError(scene.source_file, scene.numerics.dx_case_line, "numerics.dx",
                   "about " + humanCount(est.total) + " particles (~" + humanBytes(est.bytes) +
                       " of memory) at this dx: above the limit of " + humanCount(double(limit)) +
                       "; coarsen dx (or --resolution 2), or pass --force to run anyway");
}

void checkBodyResolution(const Scene& scene) {
  const double dx = scene.numerics.dx_m;
  for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
    const Body& b = scene.bodies[i];
    if (b.lattice == Body::Lattice::Polar) continue;  // at least 3 rings at any dx (polarSpacing)
    for (const Shape& s : b.add) {
      double t = 0.0;
      const char* what = "";
      switch (s.kind) {
        case Shape::Kind::Disk:
          t = 2.0 * s.radius_m, what = "disk diameter";
          break;
        case Shape::Kind::Annulus:
          t = s.radius_m - s.inner_radius_m, what = "annulus thickness";
          break;
        case Shape::Kind::Rectangle:
          t = std::min(s.max_m.x() - s.min_m.x(), s.max_m.y() - s.min_m.y());
          what = "rectangle's smaller side";
          break;
        case Shape::Kind::Sphere:
          t = s.inner_radius_m > 0.0 ? s.radius_m - s.inner_radius_m : 2.0 * s.radius_m;
          what = s.inner_radius_m > 0.0 ? "spherical shell's thickness" : "sphere diameter";
          break;
        case Shape::Kind::Box:
          t = (s.max_m - s.min_m).minCoeff(), what = "box's smallest side";
          break;
        case Shape::Kind::Cylinder:
          t = s.inner_radius_m > 0.0 ? s.radius_m - s.inner_radius_m : 2.0 * s.radius_m;
          what = s.inner_radius_m > 0.0 ? "pipe wall thickness" : "cylinder diameter";
          if (s.axis_max_m - s.axis_min_m < t)
            t = s.axis_max_m - s.axis_min_m, what = "cylinder's length (span)";
          break;
      }
      const double across = t / dx;
      if (across < 3.0) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "body '%s' is only %.2f particles across (%s %.4g m at dx = %.4g m); at "
                      "least 3 are needed: refine dx or thicken the body",
                      b.name.c_str(), across, what, t, dx);
        throw InputError(scene.source_file, b.case_line, bodyKey(i), buf);
      }
    }
  }
}

ParticleLattice buildParticles(const Scene& scene, std::size_t max_particles) {
  checkBodyResolution(scene);
  const double dx = scene.numerics.dx_m;
  const std::size_t nb = scene.bodies.size();
  std::vector<Box> boxes(nb);
  for (std::size_t b = 0; b < nb; ++b) boxes[b] = bodyBox(scene.bodies[b]);

  ParticleLattice out;
  auto push = [&](std::size_t b, const Vec2& p, double area) {
    if (out.size() >= max_particles)
      throw InputError(scene.source_file, 0, "numerics.dx",
                       "more than " + std::to_string(max_particles) +
                           " particles at this dx; coarsen dx or shrink the domain");
    const Body& body = scene.bodies[b];
    out.position_m.push_back(p);
    out.area_m2.push_back(area);
    out.material.push_back(body.material);
    out.body.push_back(static_cast<int>(b));
    out.velocity_m_s.push_back(xy(body.initial_velocity_m_s));
  };
  const ParticleEstimate est = estimateParticleCount(scene);
  if (static_cast<double>(est.particles) > 1.2 * static_cast<double>(max_particles) + 1000.0)
    throw InputError(scene.source_file, 0, "numerics.dx",
                     "about " + std::to_string(est.particles) + " particles at this dx (limit " +
                         std::to_string(max_particles) + "); coarsen dx or shrink the domain");
  out.position_m.reserve(static_cast<std::size_t>(est.particles * 1.05) + 16);

  // Square lattice, shared by all square bodies.
  Box sq;
  for (std::size_t b = 0; b < nb; ++b) {
    if (scene.bodies[b].lattice != Body::Lattice::Square) continue;
    sq.lo = sq.lo.cwiseMin(boxes[b].lo);
    sq.hi = sq.hi.cwiseMax(boxes[b].hi);
  }
  clipToKept(scene, sq);
  if (!sq.empty()) {
    const Vec2 o = latticeOrigin(scene);
    const long i0 = std::lround(std::floor((sq.lo.x() - o.x()) / dx - 0.5));
    const long i1 = std::lround(std::ceil((sq.hi.x() - o.x()) / dx - 0.5));
    const long j0 = std::lround(std::floor((sq.lo.y() - o.y()) / dx - 0.5));
    const long j1 = std::lround(std::ceil((sq.hi.y() - o.y()) / dx - 0.5));
    const double area = dx * dx;
    for (long j = j0; j <= j1; ++j) {
      for (long i = i0; i <= i1; ++i) {
        const Vec2 p(o.x() + (i + 0.5) * dx, o.y() + (j + 0.5) * dx);
        if (!sq.inside(p) || !keptBySymmetry(scene, p)) continue;
        long owner = -1;
        for (std::size_t b = 0; b < nb; ++b) {
          if (!boxes[b].inside(p) || !scene.bodies[b].contains(p)) continue;
          if (owner >= 0) overlap(scene, static_cast<std::size_t>(owner), b, p);
          owner = static_cast<long>(b);
        }
        if (owner >= 0 && scene.bodies[owner].lattice == Body::Lattice::Square)
          push(static_cast<std::size_t>(owner), p, area);
      }
    }
  }

  // Polar bodies: rings about each disk/annulus centre.
  for (std::size_t b = 0; b < nb; ++b) {
    const Body& body = scene.bodies[b];
    if (body.lattice != Body::Lattice::Polar) continue;
    for (std::size_t k = 0; k < body.add.size(); ++k) {
      const Shape& s = body.add[k];
      if (s.kind == Shape::Kind::Rectangle)
        throw InputError(scene.source_file, body.case_line, bodyKey(b) + ".lattice",
                         "a polar lattice needs disk or annulus shapes, body '" + body.name +
                             "' has a rectangle");
      const double spacing = polarSpacing(s, dx);
      const Rings rings = ringsOf(s, spacing);
      for (int ring = 0; ring < rings.count; ++ring) {
        const double r = rings.r_in + (ring + 0.5) * rings.dr;
        const int n = particlesOnRing(r, spacing);
        const double dth = 2.0 * std::numbers::pi / n;
        for (int q = 0; q < n; ++q) {
          const double th = (q + 0.5) * dth;
          const Vec2 p = xy(s.center_m) + r * Vec2(std::sin(th), std::cos(th));
          if (!keptBySymmetry(scene, p) || !body.contains(p)) continue;
          bool earlier = false;  // already covered by an earlier add shape of this body
          for (std::size_t e = 0; e < k && !earlier; ++e) earlier = body.add[e].contains(p);
          if (earlier) continue;
          for (std::size_t c = 0; c < nb; ++c)
            if (c != b && boxes[c].inside(p) && scene.bodies[c].contains(p))
              overlap(scene, c, b, p);
          push(b, p, r * rings.dr * dth);
        }
      }
    }
  }

  std::vector<long> per_body(nb, 0);
  for (int b : out.body) ++per_body[static_cast<std::size_t>(b)];
  for (std::size_t b = 0; b < nb; ++b)
    if (per_body[b] == 0)
      throw InputError(scene.source_file, scene.bodies[b].case_line, bodyKey(b),
                       "body '" + scene.bodies[b].name +
                           "' has no particles: it lies on the discarded side of a symmetry "
                           "plane, or subtract/within/fill_below_y removes all of it");
  return out;
}

}  // namespace undex
