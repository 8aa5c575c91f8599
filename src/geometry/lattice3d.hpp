// 3D scene → initial particles: one cubic lattice of spacing dx shared by all bodies, points at
// ((i + ½) dx, (j + ½) dx, (k + ½) dx) from the symmetry planes (or the origin), so that every
// plane falls midway between two layers (a slab between two planes on one axis must be a whole
// number of dx thick), filled on the kept side of every plane only; each particle's volume dx³.
// The 3D kin of geometry/lattice.hpp (which builds the plane and r–z scenes).
#pragma once
#include <cstddef>
#include <vector>

#include "case/scene.hpp"
#include "core/types.hpp"
#include "geometry/lattice.hpp"

namespace undex {

struct ParticleLattice3 {
  std::vector<Vec3> position_m;
  std::vector<double> volume_m3;  // particle mass = ρ0 · volume
  std::vector<int> material;      // index into Scene::materials
  std::vector<int> body;          // index into Scene::bodies
  std::vector<Vec3> velocity_m_s;
  std::size_t size() const { return position_m.size(); }
};

// estimateParticleCount for a 3D scene: each body's volume, sampled on at most 128³ points over
// its bounds (kept side only), over dx³.
ParticleEstimate estimateParticleCount3d(const Scene& scene);

// Builds the particles of a 3D scene. Throws InputError for an under-resolved body, two bodies
// claiming one lattice point, a body left with no particles, a slab between two planes that is
// not a whole number of dx thick, or more than `max_particles` points.
ParticleLattice3 buildParticles3d(const Scene& scene, std::size_t max_particles = 200000000);

}  // namespace undex
