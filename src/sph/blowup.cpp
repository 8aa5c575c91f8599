#include "sph/blowup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"

namespace undex {

// "(x, y)" or "(x, y, z)" with `spec` for each component.
template <int Dim>
std::string components(const Vec<Dim>& v) {
  std::string out = "(";
  for (int a = 0; a < Dim; ++a) out += fmt::format("{}{:.6g}", a ? ", " : "", v[a]);
  return out + ")";
}

template <int Dim>
DomainBox<Dim> domainBox(const Domain& domain, const std::vector<Vec<Dim>>& initial) {
  if (domain.given) return {domain.min_m.template head<Dim>(), domain.max_m.template head<Dim>()};
  DomainBox<Dim> b{Vec<Dim>::Constant(std::numeric_limits<double>::infinity()),
                   Vec<Dim>::Constant(-std::numeric_limits<double>::infinity())};
  for (const Vec<Dim>& p : initial) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  const double margin = domain.margin_m >= 0.0 ? domain.margin_m : (b.hi - b.lo).maxCoeff();
  b.lo -= Vec<Dim>::Constant(margin);
  b.hi += Vec<Dim>::Constant(margin);
  return b;
}

namespace {

template <int Dim>
std::string describe(const Simulation<Dim>& sim, std::size_t i) {
  const Particles<Dim>& P = sim.particles();
  return fmt::format(
      "particle {} (material '{}', body {}) at x = {} m, v = {} m/s, rho = {:.6g} kg/m3, p = "
      "{:.6g} Pa",
      P.id[i], sim.materials()[P.mat[i]].name, P.body[i], components<Dim>(P.x[i]),
      components<Dim>(P.v[i]), P.rho[i], P.p[i]);
}

template <int Dim>
bool badState(const Particles<Dim>& P, std::size_t i) {
  return !(std::isfinite(P.rho[i]) && P.rho[i] > 0.0 && std::isfinite(P.e[i]) &&
           P.x[i].allFinite() && P.v[i].allFinite());
}

}  // namespace

template <int Dim>
void checkInsideDomain(const Simulation<Dim>& sim, const DomainBox<Dim>& box) {
  const Particles<Dim>& P = sim.particles();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (box.contains(P.x[i])) continue;
    throw SolverError(fmt::format(
        "particle left the domain at step {}, t = {:.6g} s: {} is outside the domain box "
        "{} to {} m (numerics.domain / domain_margin); material thrown out for real (spall "
        "from a free surface, spray, fragments) needs a larger numerics.domain, a particle far "
        "faster than the flow round it means an unstable run (reduce cfl or dx) or a missing "
        "body",
        sim.stepCount(), sim.time(), describe(sim, i), components<Dim>(box.lo),
        components<Dim>(box.hi)));
  }
}

template <int Dim>
std::size_t offendingParticle(const Simulation<Dim>& sim, const DomainBox<Dim>& box) {
  const Particles<Dim>& P = sim.particles();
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

template <int Dim>
std::string neighbourhoodCsv(const Simulation<Dim>& sim, std::size_t i, double radius) {
  const Particles<Dim>& P = sim.particles();
  std::ostringstream os;
  const char* axes = "xyz";
  os << "id,material,body";
  for (int a = 0; a < Dim; ++a) os << "," << axes[a] << "_m";
  for (int a = 0; a < Dim; ++a) os << ",v" << axes[a] << "_m_s";
  os << ",rho_kg_m3,e_J_kg,p_Pa,h_m,distance_m,damage,failed\n";
  auto row = [&](std::size_t j) {
    os << fmt::format("{},{},{}", P.id[j], sim.materials()[P.mat[j]].name, P.body[j]);
    for (int a = 0; a < Dim; ++a) os << fmt::format(",{:.17g}", P.x[j][a]);
    for (int a = 0; a < Dim; ++a) os << fmt::format(",{:.17g}", P.v[j][a]);
    os << fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", P.rho[j], P.e[j],
                      P.p[j], P.h[j], (P.x[j] - P.x[i]).norm(), P.damage[j], P.failed[j]);
  };
  row(i);
  for (std::size_t j = 0; j < P.n_real; ++j)
    if (j != i && (P.x[j] - P.x[i]).norm() < radius) row(j);
  return os.str();
}

#define UNDEX_BLOWUP(D)                                                                 \
  template DomainBox<D> domainBox<D>(const Domain&, const std::vector<Vec<D>>&);        \
  template void checkInsideDomain<D>(const Simulation<D>&, const DomainBox<D>&);        \
  template std::size_t offendingParticle<D>(const Simulation<D>&, const DomainBox<D>&); \
  template std::string neighbourhoodCsv<D>(const Simulation<D>&, std::size_t, double);
UNDEX_BLOWUP(2)
UNDEX_BLOWUP(3)
#undef UNDEX_BLOWUP

}  // namespace undex
