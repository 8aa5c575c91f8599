#include "geometry/lattice3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  Box3 all;
  for (const Box3& b : boxes) all.lo = all.lo.cwiseMin(b.lo), all.hi = all.hi.cwiseMax(b.hi);
  clipToKept(scene, all);
  if (!all.empty()) {
    const Vec3 o = latticeOrigin(scene);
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
          if (owner < 0) continue;
          if (out.size() >= max_particles)
            throw InputError(scene.source_file, scene.numerics.dx_case_line, "numerics.dx",
                             "more than " + std::to_string(max_particles) +
                                 " particles at this dx; coarsen dx or shrink the domain");
          const Body& body = scene.bodies[static_cast<std::size_t>(owner)];
          out.position_m.push_back(p);
          out.volume_m3.push_back(volume);
          out.material.push_back(body.material);
          out.body.push_back(static_cast<int>(owner));
          out.velocity_m_s.push_back(body.initial_velocity_m_s);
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
