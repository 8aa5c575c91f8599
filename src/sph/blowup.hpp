// Blow-up diagnostics outside the solver's step: the domain bound (particles leaving the domain)
// and the dump of the offending neighbourhood that the driver writes when a run stops.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "case/scene.hpp"
#include "sph/simulation.hpp"

namespace undex {

template <int Dim>
struct DomainBox {
  Vec<Dim> lo = Vec<Dim>::Zero(), hi = Vec<Dim>::Zero();
  bool contains(const Vec<Dim>& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};

// The case's box, or the bounding box of `initial` grown by the margin (default: the box's larger
// side, so legitimately moving material — a bulging plate, spreading products — stays inside).
template <int Dim>
DomainBox<Dim> domainBox(const Domain& domain, const std::vector<Vec<Dim>>& initial);

// Throws SolverError naming the first particle outside `box` (id, material, body, position,
// velocity, step, time) and its neighbourhood.
template <int Dim>
void checkInsideDomain(const Simulation<Dim>& sim, const DomainBox<Dim>& box);

// The particle a blow-up is blamed on: the first with a non-finite or non-positive state, else the
// first outside `box`, else (a collapsed time step) the one with the smallest h / (c + |v|).
template <int Dim>
std::size_t offendingParticle(const Simulation<Dim>& sim, const DomainBox<Dim>& box);

// CSV (one row per particle, SI units) of every particle within `radius` of particle `i`, the
// particle itself first (z columns in 3D).
template <int Dim>
std::string neighbourhoodCsv(const Simulation<Dim>& sim, std::size_t i, double radius);

}  // namespace undex
