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

template <int Dim>
DetonationSetup<Dim> detonationSetup(const Detonation& detonation) {
  DetonationSetup<Dim> s;
  s.mode = detonation.mode;
  s.point = detonation.point_m.head<Dim>();  // z = 0 in the plane scenes
  s.burn_width_h = detonation.burn_width_h;
  return s;
}
template DetonationSetup<2> detonationSetup<2>(const Detonation&);
template DetonationSetup<3> detonationSetup<3>(const Detonation&);

Simulation<2> makeSimulation(const Scene& scene, const ParticleLattice& lattice,
                             parallel::Communicator comm) {
  return Simulation<2>(scene.materials, scene.numerics, initialParticles(lattice),
                       detonationSetup<2>(scene.detonation), comm);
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

Simulation<3> makeSimulation(const Scene& scene, const ParticleLattice3& lattice,
                             parallel::Communicator comm) {
  return Simulation<3>(scene.materials, scene.numerics, initialParticles(lattice),
                       detonationSetup<3>(scene.detonation), comm);
}

}  // namespace undex
