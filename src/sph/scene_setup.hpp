// Scene + lattice → Simulation: the one place that turns a case's particles and detonation into
// the solver's inputs (used by `undex run`/`check`/`bench` and the tests).
#pragma once
#include "case/scene.hpp"
#include "geometry/lattice.hpp"
#include "geometry/lattice3d.hpp"
#include "sph/simulation.hpp"

namespace undex {

InitialParticles<2> initialParticles(const ParticleLattice& lattice);
// The scene's detonation for the solver of dimension Dim (2: the point's x, y).
template <int Dim>
DetonationSetup<Dim> detonationSetup(const Detonation& detonation);
// `comm`: the processes that share the scene (MPI; default: this process alone).
Simulation<2> makeSimulation(const Scene& scene, const ParticleLattice& lattice,
                             parallel::Communicator comm = {});

// The same for a 3D scene (numerics.geometry = "3d").
InitialParticles<3> initialParticles(const ParticleLattice3& lattice);
Simulation<3> makeSimulation(const Scene& scene, const ParticleLattice3& lattice,
                             parallel::Communicator comm = {});

}  // namespace undex
