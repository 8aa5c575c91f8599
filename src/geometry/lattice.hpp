// Scene → initial particles. All square-lattice bodies share one lattice of spacing dx with
// points at half offsets, ((i + ½) dx, (j + ½) dx) from the symmetry planes (or the origin), so
// that a plane x = offset falls midway between two columns; only the kept side of every symmetry
// plane is filled (x ≤ offset for "x=offset", y ≤ offset for "y=offset": the half model keeps
// x < 0). Polar bodies get concentric rings about the centre of each disk/annulus: radial spacing
// dr = thickness / round(thickness/ds) with ds = polarSpacing (dx, or thickness/3 if finer), ring
// k at r = r_in + (k + ½) dr with n = round(2πr/ds) particles rounded to a multiple of 4 (so no
// particle lies on either axis through the centre; at least 4), at angles (j + ½) 2π/n from +y,
// each of area r·dr·2π/n (their sum is the annulus area exactly). A lattice point inside two bodies
// is an error.
#pragma once
#include <cstddef>
#include <vector>

#include "case/scene.hpp"
#include "core/types.hpp"

namespace undex {

struct ParticleLattice {
  std::vector<Vec2> position_m;
  std::vector<double> area_m2;  // particle mass = ρ0 · area (per metre of depth)
  std::vector<int> material;    // index into Scene::materials
  std::vector<int> body;        // index into Scene::bodies
  std::vector<Vec2> velocity_m_s;
  std::size_t size() const { return position_m.size(); }
};

// A rough size of the particle set, computed without allocating from each body's area (sampled
// on at most 1024 × 1024 points over its bounds, kept half only) divided by dx².
struct ParticleEstimate {
  long long particles = 0;  // capped at 9e18
  double total = 0.0;       // the estimate itself, not capped
  double bytes = 0.0;       // at kBytesPerParticle
};
inline constexpr double kBytesPerParticle = 600.0;
// 3D: the solver holds 3×3 tensors and about 37 neighbours a particle (undex bench --geometry 3d
// measured 1183-1228 B at 1 M particles).
inline constexpr double kBytesPerParticle3d = 1250.0;
ParticleEstimate estimateParticleCount(const Scene& scene);

// Above this many (estimated) particles a run or check is refused unless --force.
inline constexpr long long kParticleLimit = 5'000'000;
// Estimates the particle count and memory before anything is allocated and throws InputError
// (case file, numerics.dx and its line) above `limit` unless `force`.
void checkParticleBudget(const Scene& scene, bool force, long long limit = kParticleLimit);

// Spacing of a polar body's rings and of the particles along them: dx, or finer where the shape
// is less than 3·dx across (annulus thickness, disk diameter), so that a thin shell keeps at least
// 3 particles across its thickness at any resolution (coarse runs of the hull scenes: the shell
// is then finer than the water around it; mass and h follow each particle's own area).
double polarSpacing(const Shape& shape, double dx);

// The rings of a polar shape (disk, annulus; a cylinder's cross-section) at `spacing`: radial
// spacing dr = t / round(t / spacing) over the thickness t (the radius of a solid one), ring k at
// r = r_in + (k + ½) dr; and the particles on a ring of radius r, round(2πr / spacing) rounded to
// a multiple of 4 (at least 4), at angles (j + ½) 2π/n, so that none lies on an axis through the
// centre.
struct Rings {
  double r_in, dr;
  int count;
};
Rings ringsOf(const Shape& shape, double spacing);
int particlesOnRing(double r, double spacing);

// True when `p` lies on the kept side of every symmetry plane of the scene.
bool keptBySymmetry(const Scene& scene, const Vec3& p);
inline bool keptBySymmetry(const Scene& scene, const Vec2& p) {
  return keptBySymmetry(scene, xyz(p));
}

// Checks that every square-lattice body is at least 3 particles across (disk diameter, annulus
// thickness, rectangle's smaller side, over dx); polar bodies always are (polarSpacing). Throws
// InputError naming the body's case line and key "bodies[<index>]", with the count across.
void checkBodyResolution(const Scene& scene);

// Builds the particles. Throws InputError for an under-resolved body (checkBodyResolution), two
// bodies claiming one lattice point ("bodies 'a' and 'b' overlap near (x, y)", on the later
// body's line), a body left with no particles, or more than `max_particles` lattice points.
ParticleLattice buildParticles(const Scene& scene, std::size_t max_particles = 200000000);

}  // namespace undex
