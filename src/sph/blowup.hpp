// Blow-up diagnostics outside the solver's step: the domain bound (particles leaving the domain)
// and the dump of the offending neighbourhood that the driver writes when a run stops.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "case/scene.hpp"
#include "sph/simulation.hpp"

namespace undex {

struct DomainBox {
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  bool contains(const Vec2& p) const {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  }
};

// The case's box, or the bounding box of `initial` grown by the margin (default: the box's larger
// side, so legitimately moving material — a bulging plate, spreading products — stays inside).
DomainBox domainBox(const Domain& domain, const std::vector<Vec2>& initial);

// Throws SolverError naming the first particle outside `box` (id, material, body, position,
// velocity, step, time) and its neighbourhood.
void checkInsideDomain(const Simulation<2>& sim, const DomainBox& box);

// The particle a blow-up is blamed on: the first with a non-finite or non-positive state, else the
// first outside `box`, else (a collapsed time step) the one with the smallest h / (c + |v|).
std::size_t offendingParticle(const Simulation<2>& sim, const DomainBox& box);

// CSV (one row per particle, SI units) of every particle within `radius` of particle `i`, the
// particle itself first.
std::string neighbourhoodCsv(const Simulation<2>& sim, std::size_t i, double radius);

}  // namespace undex
