#include "geometry/lattice3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace undex {

namespace {

struct Box3 {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  bool inside(const Vec3& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  bool empty() const { return !(lo.array() < hi.array()).all(); }
};

Box3 bodyBox(const Body& b) {
  Box3 box;
  for (const Shape& s : b.add) {
    Vec3 lo, hi;
    s.bounds(lo, hi);
    box.lo = box.lo.cwiseMin(lo), box.hi = box.hi.cwiseMax(hi);
  }
  if (b.fill_below_y_m) box.hi.y() = std::min(box.hi.y(), *b.fill_below_y_m);
  for (const Shape& s : b.within) {
    Vec3 lo, hi;
    s.bounds(lo, hi);
    box.lo = box.lo.cwiseMax(lo), box.hi = box.hi.cwiseMin(hi);
  }
  return box;
}

void clipToKept(const Scene& scene, Box3& box) {
  for (const SymmetryPlane& pl : scene.numerics.symmetry) pl.clip(box.lo[pl.axis], box.hi[pl.axis]);
}

std::string bodyKey(std::size_t i) {
  return "bodies[" + std::to_string(i) + "]";
}

std::string point(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.4g, %.4g, %.4g) m", p.x(), p.y(), p.z());
  return buf;
}

// The lattice origin: on each axis the first symmetry plane's offset. A second plane on the same
// axis (a slab) must then lie a whole number of dx away, or it would cut through a layer.
Vec3 latticeOrigin(const Scene& scene) {
  Vec3 o = Vec3::Zero();
  bool set[3] = {false, false, false};
  for (std::size_t k = 0; k < scene.numerics.symmetry.size(); ++k) {
    const SymmetryPlane& pl = scene.numerics.symmetry[k];
    if (!set[pl.axis]) {
      o[pl.axis] = pl.offset_m, set[pl.axis] = true;
      continue;
    }
    const double layers = std::abs(pl.offset_m - o[pl.axis]) / scene.numerics.dx_m;
    if (std::abs(layers - std::round(layers)) > 1e-6) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "the slab between the planes %c = %.6g m and %c = %.6g m is %.4g dx thick; "
                    "it must be a whole number of dx (dx = %.6g m) so that both planes fall "
                    "midway between particle layers",
                    "xyz"[pl.axis], o[pl.axis], "xyz"[pl.axis], pl.offset_m, layers,
                    scene.numerics.dx_m);
      throw InputError(scene.source_file, scene.numerics.dx_case_line,
                       "numerics.symmetry[" + std::to_string(k) + "]", buf);
    }
  }
  return o;
}

}  // namespace

ParticleEstimate estimateParticleCount3d(const Scene& scene) {
  const double dx = scene.numerics.dx_m;
  ParticleEstimate est;
  double total = 0.0;
  for (const Body& b : scene.bodies) {
    Box3 box = bodyBox(b);
    clipToKept(scene, box);
    if (box.empty()) continue;
    const Vec3 ext = box.hi - box.lo;
    const double step = std::max(dx, ext.maxCoeff() / 128.0);
    long n[3];
    for (int a = 0; a < 3; ++a) n[a] = std::max(1L, std::lround(std::ceil(ext[a] / step)));
    const Vec3 s(ext.x() / n[0], ext.y() / n[1], ext.z() / n[2]);
    long hits = 0;
    for (long k = 0; k < n[2]; ++k)
      for (long j = 0; j < n[1]; ++j)
        for (long i = 0; i < n[0]; ++i) {
          const Vec3 p = box.lo + Vec3((i + 0.5) * s.x(), (j + 0.5) * s.y(), (k + 0.5) * s.z());
          if (b.contains(p)) ++hits;
        }
    total += hits * s.prod() / (dx * dx * dx);
  }
  est.total = total;
  est.particles = static_cast<long long>(std::llround(std::min(total, 9e18)));
  est.bytes = total * kBytesPerParticle3d;
  return est;
}

ParticleLattice3 buildParticles3d(const Scene& scene, std::size_t max_particles) {
  checkBodyResolution(scene);
  const double dx = scene.numerics.dx_m;
  const std::size_t nb = scene.bodies.size();
  std::vector<Box3> boxes(nb);
  for (std::size_t b = 0; b < nb; ++b) boxes[b] = bodyBox(scene.bodies[b]);
  const ParticleEstimate est = estimateParticleCount3d(scene);
  if (static_cast<double>(est.particles) > 1.2 * static_cast<double>(max_particles) + 1000.0)
    throw InputError(scene.source_file, scene.numerics.dx_case_line, "numerics.dx",
                     "about " + std::to_string(est.particles) + " particles at this dx (limit " +
                         std::to_string(max_particles) + "); coarsen dx or shrink the domain");
  ParticleLattice3 out;
  out.position_m.reserve(static_cast<std::size_t>(est.particles * 1.05) + 16);
  auto push = [&](std::size_t b, const Vec3& p, double volume) {
    if (out.size() >= max_particles)
      throw InputError(scene.source_file, scene.numerics.dx_case_line, "numerics.dx",
                       "more than " + std::to_string(max_particles) +
                           " particles at this dx; coarsen dx or shrink the domain");
    const Body& body = scene.bodies[b];
    out.position_m.push_back(p);
    out.volume_m3.push_back(volume);
    out.material.push_back(body.material);
    out.body.push_back(static_cast<int>(b));
    out.velocity_m_s.push_back(body.initial_velocity_m_s);
  };
  const Vec3 o = latticeOrigin(scene);
  Box3 all;
  for (std::size_t b = 0; b < nb; ++b)
    if (scene.bodies[b].lattice == Body::Lattice::Square)
      all.lo = all.lo.cwiseMin(boxes[b].lo), all.hi = all.hi.cwiseMax(boxes[b].hi);
  clipToKept(scene, all);
  if (!all.empty()) {
    long i0[3], i1[3];
    for (int a = 0; a < 3; ++a) {
      i0[a] = std::lround(std::floor((all.lo[a] - o[a]) / dx - 0.5));
      i1[a] = std::lround(std::ceil((all.hi[a] - o[a]) / dx - 0.5));
    }
    const double volume = dx * dx * dx;
    for (long k = i0[2]; k <= i1[2]; ++k)
      for (long j = i0[1]; j <= i1[1]; ++j)
        for (long i = i0[0]; i <= i1[0]; ++i) {
          const Vec3 p = o + dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
          if (!all.inside(p) || !keptBySymmetry(scene, p)) continue;
          long owner = -1;
          for (std::size_t b = 0; b < nb; ++b) {
            if (!boxes[b].inside(p) || !scene.bodies[b].contains(p)) continue;
            if (owner >= 0) {
              const Body& later = scene.bodies[b];
              throw InputError(scene.source_file, later.case_line, bodyKey(b),
                               "bodies '" + scene.bodies[owner].name + "' and '" + later.name +
                                   "' overlap near " + point(p) +
                                   "; remove one from the other (subtract_bodies = [\"" +
                                   scene.bodies[owner].name + "\"])");
            }
            owner = static_cast<long>(b);
          }
          if (owner < 0 || scene.bodies[owner].lattice != Body::Lattice::Square) continue;
          push(static_cast<std::size_t>(owner), p, volume);
        }
  }
  // Polar cylinders: the rings of geometry/lattice.hpp in the cross-section, in layers along the
  // axis at half offsets from the lattice origin (a mirror plane across the axis falls between
  // two layers), each particle of volume r·dr·dθ·s: a pipe's wall is then smooth, not stepped.
  for (std::size_t b = 0; b < nb; ++b) {
    const Body& body = scene.bodies[b];
    if (body.lattice != Body::Lattice::Polar) continue;
    for (std::size_t k = 0; k < body.add.size(); ++k) {
      const Shape& s = body.add[k];
      if (s.kind != Shape::Kind::Cylinder)
        throw InputError(
            scene.source_file, body.case_line, bodyKey(b) + ".lattice",
            "a polar lattice in 3D needs cylinder shapes, body '" + body.name + "' has another");
      const double spacing = polarSpacing(s, dx);
      const Rings rings = ringsOf(s, spacing);
      // In-plane axes of the cross-section: (u, v) = (x, y) for a cylinder along z, (z, x) along
      // y, (y, z) along x; angles from +v as in the plane lattice.
      const int a = s.axis, u = (a + 1) % 3, v = (a + 2) % 3;
      const long l0 = std::lround(std::floor((s.axis_min_m - o[a]) / spacing - 0.5));
      const long l1 = std::lround(std::ceil((s.axis_max_m - o[a]) / spacing - 0.5));
      for (long l = l0; l <= l1; ++l) {
        const double along = o[a] + (l + 0.5) * spacing;
        for (int ring = 0; ring < rings.count; ++ring) {
          const double r = rings.r_in + (ring + 0.5) * rings.dr;
          const int n = particlesOnRing(r, spacing);
          const double dth = 2.0 * std::numbers::pi / n;
          for (int q = 0; q < n; ++q) {
            const double th = (q + 0.5) * dth;
            Vec3 p;
            p[a] = along;
            p[u] = s.center_m[u] + r * std::sin(th);
            p[v] = s.center_m[v] + r * std::cos(th);
            if (!keptBySymmetry(scene, p) || !body.contains(p)) continue;
            bool earlier = false;
            for (std::size_t e = 0; e < k && !earlier; ++e) earlier = body.add[e].contains(p);
            if (earlier) continue;
            for (std::size_t c = 0; c < nb; ++c)
              if (c != b && boxes[c].inside(p) && scene.bodies[c].contains(p))
                throw InputError(scene.source_file, body.case_line, bodyKey(b),
                                 "bodies '" + scene.bodies[c].name + "' and '" + body.name +
                                     "' overlap near " + point(p) +
                                     "; remove one from the other (subtract_bodies)");
            push(b, p, r * rings.dr * dth * spacing);
          }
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
