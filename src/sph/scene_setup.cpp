// See scene_setup.hpp.
#include "sph/scene_setup.hpp"

namespace undex {

InitialParticles<2> initialParticles(const ParticleLattice& lattice) {
  InitialParticles<2> init;
  init.x = lattice.position_m;
  init.v = lattice.velocity_m_s;
  init.volume = lattice.area_m2;
  init.mat = lattice.material;
  init.body = lattice.body;
  return init;
}

DetonationSetup<2> detonationSetup(const Detonation& detonation) {
  DetonationSetup<2> s;
  s.mode = detonation.mode;
  s.point = xy(detonation.point_m);
  s.burn_width_h = detonation.burn_width_h;
  return s;
}

Simulation<2> makeSimulation(const Scene& scene, const ParticleLattice& lattice) {
  return Simulation<2>(scene.materials, scene.numerics, initialParticles(lattice),
                       detonationSetup(scene.detonation));
}

InitialParticles<3> initialParticles(const ParticleLattice3& lattice) {
  InitialParticles<3> init;
  init.x = lattice.position_m;
  init.v = lattice.velocity_m_s;
  init.volume = lattice.volume_m3;
  init.mat = lattice.material;
  init.body = lattice.body;
  return init;
}

DetonationSetup<3> detonationSetup3d(const Detonation& detonation) {
  DetonationSetup<3> s;
  s.mode = detonation.mode;
  s.point = detonation.point_m;
  s.burn_width_h = detonation.burn_width_h;
  return s;
}

Simulation<3> makeSimulation(const Scene& scene, const ParticleLattice3& lattice) {
  return Simulation<3>(scene.materials, scene.numerics, initialParticles(lattice),
                       detonationSetup3d(scene.detonation));
}

}  // namespace undex
