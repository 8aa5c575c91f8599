#include "sph/blowup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace undex {

DomainBox domainBox(const Domain& domain, const std::vector<Vec2>& initial) {
  if (domain.given) return {domain.min_m, domain.max_m};
  DomainBox b{Vec2::Constant(std::numeric_limits<double>::infinity()),
              Vec2::Constant(-std::numeric_limits<double>::infinity())};
  for (const Vec2& p : initial) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  const Vec2 ext = b.hi - b.lo;
  const double margin = domain.margin_m >= 0.0 ? domain.margin_m : std::max(ext.x(), ext.y());
  b.lo -= Vec2::Constant(margin);
  b.hi += Vec2::Constant(margin);
  return b;
}

namespace {

std::string describe(const Simulation<2>& sim, std::size_t i) {
  const Particles<2>& P = sim.particles();
  return fmt::format(
      "particle {} (material '{}', body {}) at x = ({:.6g}, {:.6g}) m, v = ({:.6g}, {:.6g}) m/s, "
      "rho = {:.6g} kg/m3, p = {:.6g} Pa",
      P.id[i], sim.materials()[P.mat[i]].name, P.body[i], P.x[i].x(), P.x[i].y(), P.v[i].x(),
      P.v[i].y(), P.rho[i], P.p[i]);
}

bool badState(const Particles<2>& P, std::size_t i) {
  return !(std::isfinite(P.rho[i]) && P.rho[i] > 0.0 && std::isfinite(P.e[i]) &&
           P.x[i].allFinite() && P.v[i].allFinite());
}

}  // namespace

void checkInsideDomain(const Simulation<2>& sim, const DomainBox& box) {
  const Particles<2>& P = sim.particles();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (box.contains(P.x[i])) continue;
    throw SolverError(fmt::format(
        "particle left the domain at step {}, t = {:.6g} s: {} is outside the domain box "
        "({:.6g}, {:.6g}) to ({:.6g}, {:.6g}) m (numerics.domain / domain_margin); runaway "
        "particles usually mean an unstable run (reduce cfl or dx) or a missing body",
        sim.stepCount(), sim.time(), describe(sim, i), box.lo.x(), box.lo.y(), box.hi.x(),
        box.hi.y()));
  }
}

std::size_t offendingParticle(const Simulation<2>& sim, const DomainBox& box) {
  const Particles<2>& P = sim.particles();
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (badState(P, i)) return i;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!box.contains(P.x[i])) return i;
  std::size_t worst = 0;
  double worst_dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double dt = P.h[i] / (P.c[i] + P.v[i].norm());
    if (dt < worst_dt) worst_dt = dt, worst = i;
  }
  return worst;
}

std::string neighbourhoodCsv(const Simulation<2>& sim, std::size_t i, double radius) {
  const Particles<2>& P = sim.particles();
  std::ostringstream os;
  os << "id,material,body,x_m,y_m,vx_m_s,vy_m_s,rho_kg_m3,e_J_kg,p_Pa,h_m,distance_m,damage,"
        "failed\n";
  auto row = [&](std::size_t j) {
    os << fmt::format(
        "{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},"
        "{:.17g},{:.17g},{}\n",
        P.id[j], sim.materials()[P.mat[j]].name, P.body[j], P.x[j].x(), P.x[j].y(), P.v[j].x(),
        P.v[j].y(), P.rho[j], P.e[j], P.p[j], P.h[j], (P.x[j] - P.x[i]).norm(), P.damage[j],
        P.failed[j]);
  };
  row(i);
  for (std::size_t j = 0; j < P.n_real; ++j)
    if (j != i && (P.x[j] - P.x[i]).norm() < radius) row(j);
  return os.str();
}

}  // namespace undex
