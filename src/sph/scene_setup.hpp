// Scene + lattice → Simulation: the one place that turns a case's particles and detonation into
// the solver's inputs (used by `undex run`/`check`/`bench` and the tests).
#pragma once
#include "case/scene.hpp"
#include "geometry/lattice.hpp"
#include "sph/simulation.hpp"

namespace undex {

InitialParticles<2> initialParticles(const ParticleLattice& lattice);
DetonationSetup<2> detonationSetup(const Detonation& detonation);
Simulation<2> makeSimulation(const Scene& scene, const ParticleLattice& lattice);

}  // namespace undex
