// Implementation of the SPH solver; see simulation.hpp for the scheme.
#include "sph/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>

#include <omp.h>

#include "core/error.hpp"
#include "parallel/reduce.hpp"
#include "sph/boundaries.hpp"
#include "sph/geometry.hpp"
#include "sph/integrator.hpp"
#include "sph/kernel.hpp"

namespace undex {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

template <int Dim>
burn::ProgrammedBurn Simulation<Dim>::programmedBurn(const Material& mat) const {
  return {mat.detonation_speed_m_s, mat.cj_pressure_pa, mat.density0_kg_m3, det_.burn_width_h};
}

template <int Dim>
Simulation<Dim>::Simulation(std::vector<Material> materials, Numerics numerics,
                            const InitialParticles<Dim>& init, DetonationSetup<Dim> detonation,
                            parallel::Communicator comm)
    : reduce_(comm),
      mats_(std::move(materials)),
      num_(std::move(numerics)),
      det_(detonation),
      geom_{num_.geometry, num_.rz_axial_force},
      ghosts_(num_.symmetry),
      rates_(mats_, num_) {
  if (Dim != 2 && geom_.axisymmetric())
    throw InputError("", 0, "numerics.geometry", "axisymmetric geometry is a 2D (r-z) model");
  if (comm.distributed()) decomp_ = std::make_unique<parallel::Decomposition<Dim>>(comm);
  initialize(init);
}

template <int Dim>
void Simulation<Dim>::initialize(const InitialParticles<Dim>& init) {
  const std::size_t n_all = init.x.size();
  if (n_all == 0) throw InputError("", 0, "bodies", "the scene has no particles");
  // Under MPI each rank starts from an equal slice of the scene; the first rebalance below moves
  // every particle to the rank whose region holds it.
  const auto& comm = reduce_.communicator();
  const std::size_t first = n_all * std::size_t(comm.rank()) / std::size_t(comm.size());
  const std::size_t n = n_all * std::size_t(comm.rank() + 1) / std::size_t(comm.size()) - first;
  P_.resize(n);
  P_.n_real = n;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k;  // the scene's index: the particle's id
    const Material& mat = mats_.at(init.mat[i]);
    P_.x[k] = init.x[i];
    P_.x0[k] = init.x[i];
    P_.v[k] = init.v.empty() ? Vec<Dim>::Zero() : init.v[i];
    P_.rho[k] = init.rho.empty() ? mat.density0_kg_m3 : init.rho[i];
    P_.e[k] = init.e.empty() ? mat.e0_J_kg : init.e[i];
    // ρ A per metre in plane strain, 2π r ρ A (the ring) in r–z.
    const double rho0 = init.rho.empty() ? mat.density0_kg_m3 : init.rho[i];
    P_.m[k] = geom_.massFromArea(rho0, init.volume[i], init.x[i][0]);
    // h0 from the particle's own volume (square lattice: h_over_dx·dx; polar rings and
    // equal-mass set-ups get theirs).
    const double h0 = num_.h_over_dx * std::pow(init.volume[i], 1.0 / Dim);
    P_.h0[k] = h0;
    P_.h[k] = h0;
    P_.mat[k] = init.mat[i];
    P_.body[k] = init.body.empty() ? 0 : init.body[i];
    P_.id[k] = static_cast<int>(i);
    P_.S[k].setZero();
    P_.eps_p[k] = P_.damage[k] = 0.0;
    P_.failed[k] = 0;
    P_.light_time[k] = std::numeric_limits<double>::infinity();
    if (mat.explosive) {
      if (det_.mode == Detonation::Mode::Instantaneous) {
        P_.light_time[k] = 0.0;
      } else if (det_.mode == Detonation::Mode::Programmed) {
        P_.light_time[k] = programmedBurn(mat).lightingTime((init.x[i] - det_.point).norm());
      }
    }
  }
  if (decomp_) {
    std::vector<double> w(P_.n_real);
    for (std::size_t i = 0; i < P_.n_real; ++i) w[i] = costWeight(i);
    decomp_->rebalance(P_, w);
    ++rebalances_;
  }
  sortParticles();
}

template <int Dim>
double Simulation<Dim>::costWeight(std::size_t i) const {
  // Relative cost per particle and step, a water particle in motion = 1.
  // - Quiescent (with numerics.skip_quiescent): its pairs with other quiescent particles are
  //   skipped; what is left (EOS, gather, scatter, integration) measured 0.23 of an active
  //   particle on the 700 k hull bench (0.076 against 0.324 s/step, skip against all pairs, with
  //   nearly all water still at rest: an upper bound).
  // - With strength: it gathers and scatters a stress tensor, its artificial stress and the
  //   Jaumann rate and goes through the radial return, where water and products take the
  //   isotropic form (one pressure). 2 is an estimate, not a fit: the isotropic form alone made
  //   the vector loop 1.45x faster on the hull bench, and the strength terms add about as much.
  // The weights only move the cuts: the particles' states are the same on any decomposition.
  constexpr double kQuiescentCost = 0.25, kStrengthCost = 2.0;
  if (num_.skip_quiescent && rates_.quiescent(P_, i)) return kQuiescentCost;
  return mats_[P_.mat[i]].hasStrength() && !P_.failed[i] ? kStrengthCost : 1.0;
}

template <int Dim>
double Simulation<Dim>::localLoad() const {
  double load = 0.0;
  for (std::size_t i = 0; i < P_.n_real; ++i) load += costWeight(i);
  return load;
}

template <int Dim>
void Simulation<Dim>::rebalanceNow() {
  if (!decomp_) return;
  const auto t0 = Clock::now();
  std::vector<double> w(P_.n_real);
  for (std::size_t i = 0; i < P_.n_real; ++i) w[i] = costWeight(i);
  migrated_ += long(decomp_->rebalance(P_, w));
  ++rebalances_;
  timings_.migrate += secondsSince(t0);
}

template <int Dim>
void Simulation<Dim>::redistribute() {
  const auto t0 = Clock::now();
  const auto& comm = reduce_.communicator();
  const double load = localLoad();
  const std::vector<double> loads = comm.allGather(&load, 1);
  double most = 0.0, total = 0.0;
  for (double l : loads) most = std::max(most, l), total += l;
  const double mean = total / comm.size();
  if (most > num_.rebalance_imbalance * mean) {
    rebalanceNow();
    return;
  }
  migrated_ += long(decomp_->migrate(P_));
  timings_.migrate += secondsSince(t0);
}

template <int Dim>
void Simulation<Dim>::computeDerived(std::size_t n) {
  const double t = time_;
  const unsigned char* dormant = n == P_.n_real ? dormantFlags() : nullptr;
  // Dynamic: the dormant particles (skipped) lie in blocks, cell order.
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::size_t i = 0; i < n; ++i) {
    if (dormant && dormant[i]) continue;  // its state, hence h, p, c and S, did not change
    const Material& mat = mats_[P_.mat[i]];
    double h = P_.h0[i];
    if (mat.adaptive_h) {
      // h = h0 (ρ_ref/ρ)^(1/Dim) (Monaghan 2005 §2.4), bounded to [h0/ratio, ratio·h0] so the
      // cell size (2 h_max) and the neighbour count stay bounded. ρ_ref = ρ_i at t = 0 = m/V0
      // (in r–z the pair mass at the initial radius over the initial area). In r–z this follows
      // the density, not the particle's area in the plane (an expanding ring's h comes out
      // √(r/r0) larger than its area's); following the area instead blew up the Sedov test.
      const double rho_ref =
          geom_.pairMass(P_.m[i], P_.x0[i][0]) / std::pow(P_.h0[i] / num_.h_over_dx, Dim);
      const double grow = std::pow(rho_ref / P_.rho[i], 1.0 / Dim);
      const double r = num_.adaptive_h_max_ratio;
      h *= std::clamp(grow, 1.0 / r, r);
    }
    P_.h[i] = h;
    double burn = 1.0;
    if (mat.explosive) {
      if (det_.mode == Detonation::Mode::Instantaneous) {
        burn = 1.0;
      } else if (det_.mode == Detonation::Mode::Programmed) {
        burn = programmedBurn(mat).fraction(t, P_.light_time[i], P_.h0[i], P_.rho[i]);
      } else {
        burn = 0.0;
      }
    }
    const eos::State st = eos::evaluate(mat.eos, P_.rho[i], P_.e[i]);
    double p = burn * st.pressure_pa;
    p = std::max(p, mat.p_min_pa);
    if (P_.failed[i]) p = std::max(p, 0.0);  // failed material carries no tension
    P_.p[i] = p;
    const bool strong = mat.hasStrength() && !P_.failed[i];
    double c2 = st.sound_speed2;
    if (strong) c2 += 4.0 * mat.shear_modulus_pa / (3.0 * P_.rho[i]);
    P_.c[i] = std::sqrt(c2);
    if (!strong) P_.S[i].setZero();
  }
}

template <int Dim>
double Simulation<Dim>::maxSmoothingLength() const {
  return reduce_.maxOver(P_.n_real, [&](std::size_t i) { return P_.h[i]; });
}

template <int Dim>
void Simulation<Dim>::computeRates(double revert_hdt) {
  auto t0 = Clock::now();
  const std::size_t nr = P_.n_real;
  if (dormancy() && dormant_.size() != nr) dormant_.assign(nr, 0);  // none known dormant yet
  computeDerived(nr);
  timings_.eos += secondsSince(t0);
  t0 = Clock::now();
  const double hmax = maxSmoothingLength();  // ghosts copy h, so this holds for them too
  // The kernel support 2 h; with a consistent solid gradient (sph/solid_stress.hpp) a ghost within
  // the support of a real particle needs its own fit, which reaches another 2 h.
  const double reach = num_.solid_gradient == SolidGradient::Kernel ? 2.0 : 4.0;
  // MPI: the cell grid every rank bins into is the one a single process would build, from the
  // lowest corner of all real particles and their mirror ghosts (found with this rank's own
  // ghosts, then dropped); whole cells of the other ranks' particles come in as halos, and the
  // mirror ghosts are then built from real and halo particles. One process: ghosts, then the grid
  // from their lowest corner.
  std::optional<typename parallel::Decomposition<Dim>::CellLattice> cells;
  Vec<Dim> hi_all = Vec<Dim>::Zero();  // MPI: the upper corner of the same set
  if (decomp_) {
    ghosts_.build(P_, reach * hmax);
    constexpr double inf = std::numeric_limits<double>::infinity();
    double box[2 * Dim];  // this rank's lowest corner, then minus its highest
    for (int d = 0; d < Dim; ++d) box[d] = inf, box[Dim + d] = inf;
    for (std::size_t i = 0; i < P_.size(); ++i)
      for (int d = 0; d < Dim; ++d)
        box[d] = std::min(box[d], P_.x[i][d]), box[Dim + d] = std::min(box[Dim + d], -P_.x[i][d]);
    P_.resize(nr);
    const auto& comm = reduce_.communicator();
    const std::vector<double> all = comm.allGather(box, 2 * Dim);
    Vec<Dim> lo = Vec<Dim>::Constant(inf);
    hi_all = Vec<Dim>::Constant(-inf);
    for (int r = 0; r < comm.size(); ++r)
      for (int d = 0; d < Dim; ++d) {
        lo[d] = std::min(lo[d], all[std::size_t(r) * 2 * Dim + d]);
        hi_all[d] = std::max(hi_all[d], -all[std::size_t(r) * 2 * Dim + Dim + d]);
      }
    cells = typename parallel::Decomposition<Dim>::CellLattice{lo, 2.0 * hmax};
    timings_.ghosts += secondsSince(t0);
    t0 = Clock::now();
    halos_ = decomp_->appendHalos(P_, reach * hmax, halo_margin_m_, &*cells);
    timings_.halos += secondsSince(t0);
    t0 = Clock::now();
  }
  ghosts_.build(P_, reach * hmax);
  timings_.ghosts += secondsSince(t0);
  const std::size_t n = P_.size();
  typename PairRates<Dim>::Result result{std::numeric_limits<double>::infinity(), 0};
  if (n > 0) {  // a rank whose region holds no particle has nothing to evaluate
    t0 = Clock::now();
    // Each cell's particles in id order; under MPI on the one-process grid's lattice.
    typename CellGrid<Dim>::Layout layout;
    layout.key = P_.id.data();
    if (cells) layout.origin = &cells->origin, layout.extent_hi = &hi_all;
    grid_.build(P_.x, n, 2.0 * hmax, layout);
    timings_.grid += secondsSince(t0);
    t0 = Clock::now();
    result = rates_.evaluate(P_, grid_, integrator_, revert_hdt, dormancy() ? &dormant_ : nullptr);
  }
  dt_bound_ = reduce_.min(result.dt_bound_s);
  if (num_.solid_dt_bound == SolidDtBound::TwoHop)  // PairRates::Result: the larger global minimum
    dt_bound_ = std::min(dt_bound_, std::max(reduce_.min(result.dt_solid_row_sum_s),
                                             reduce_.min(result.dt_solid_two_hop_s)));
  pairs_ = result.pairs;
  timings_.pairs += secondsSince(t0);
  P_.resize(nr);  // drop the ghosts (capacity is kept: no allocation per step)
}

template <int Dim>
double Simulation<Dim>::nextDt() const {
  double dt = dt_bound_ * num_.cfl;              // the bound of the last evaluation (scatterRates)
  if (dt_ > 0.0) dt = std::min(dt, 1.25 * dt_);  // gentle growth
  return dt;
}

template <int Dim>
void Simulation<Dim>::step() {
  if (decomp_) redistribute();  // no stage in flight: every particle is at qⁿ
  if (!have_rates_) {
    halo_margin_m_ = 0.0;
    computeRates(0.0);
    have_rates_ = true;
    dt_ = nextDt();
  }
  if (!(dt_ >= num_.dt_floor_s) || !std::isfinite(dt_)) {
    std::ostringstream os;
    os << "time step collapsed to " << dt_ << " s (floor " << num_.dt_floor_s << " s) at step "
       << step_ << ", t = " << time_ << " s";
    throw SolverError(os.str());
  }
  auto t0 = Clock::now();
  const double dt = dt_;
  const double hdt = 0.5 * dt;
  if (decomp_)  // the predictor moves each particle by ½dt·v before the halos are chosen
    halo_margin_m_ =
        hdt * reduce_.maxOver(P_.n_real, [&](std::size_t i) { return P_.v[i].norm(); });
  integrator_.predict(P_, dt, mats_, num_.min_density_ratio, dormantFlags());
  timings_.integrate += secondsSince(t0);
  const double t_start = time_;
  time_ = t_start + hdt;  // rates at the midpoint (burn fractions use it)
  computeRates(hdt);      // and the particles back at qⁿ
  time_ = t_start;
  t0 = Clock::now();
  integrator_.correct(P_, dt, mats_, num_.min_density_ratio, dormantFlags());
  time_ = t_start + dt;
  ++step_;
  dt_ = nextDt();
  timings_.integrate += secondsSince(t0);
  checkState();
  if (num_.sort_interval > 0 && step_ % num_.sort_interval == 0) {
    t0 = Clock::now();
    sortParticles();
    timings_.sort += secondsSince(t0);
  }
}

template <int Dim>
void Simulation<Dim>::advanceTo(double t_end) {
  while (time_ < t_end * (1.0 - 1e-12) && step_ < num_.max_steps) step();
}

template <int Dim>
void Simulation<Dim>::checkState() const {
  const std::size_t bad = reduce_.firstWhere(P_.n_real, [&](std::size_t i) {
    return !(std::isfinite(P_.rho[i]) && P_.rho[i] > 0.0 && std::isfinite(P_.e[i]) &&
             P_.x[i].allFinite() && P_.v[i].allFinite());
  });
  const bool here = bad < P_.n_real;
  if (!reduce_.any(here)) return;
  if (!here)
    throw SolverError(
        "numerical blow-up in another process's particles (its message names the particle)");
  const std::size_t i = bad;
  std::ostringstream os;
  os << "numerical blow-up at step " << step_ << ", t = " << time_ << " s: particle " << P_.id[i]
     << " (material '" << mats_[P_.mat[i]].name << "', body " << P_.body[i] << ") at x = ("
     << P_.x[i].transpose() << ") m has rho = " << P_.rho[i] << " kg/m3, e = " << P_.e[i]
     << " J/kg, v = (" << P_.v[i].transpose() << ") m/s, p = " << P_.p[i] << " Pa.\n"
     << "Neighbourhood (within 2h):\n";
  int shown = 0;
  for (std::size_t j = 0; j < P_.n_real && shown < 12; ++j) {
    if (j == i || !((P_.x[j] - P_.x[i]).norm() < 2.0 * P_.h[i])) continue;
    os << "  particle " << P_.id[j] << " '" << mats_[P_.mat[j]].name << "' x = ("
       << P_.x[j].transpose() << ") rho = " << P_.rho[j] << " p = " << P_.p[j] << " v = ("
       << P_.v[j].transpose() << ")\n";
    ++shown;
  }
  throw SolverError(os.str());
}

template <int Dim>
void Simulation<Dim>::sortParticles() {
  const std::size_t n = P_.n_real;
  const double hmax = maxSmoothingLength();  // collective: every rank calls it
  if (n == 0) return;
  grid_.build(P_.x, n, 2.0 * std::max(hmax, 1e-12));
  const auto& order = grid_.order();
  auto permute = [&](auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    std::vector<T> tmp(n);
    for (std::size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
    std::copy(tmp.begin(), tmp.end(), a.begin());  // not swap: `a` keeps its room for ghosts
  };
  P_.forEachArray(permute);
  if (dormant_.size() == n) permute(dormant_);
}

template <int Dim>
EnergyBudget Simulation<Dim>::energy() const {
  EnergyBudget b;
  for (std::size_t i = 0; i < P_.n_real; ++i) {
    const double kinetic = 0.5 * P_.m[i] * P_.v[i].squaredNorm();
    b.kinetic_J += kinetic;
    b.internal_J += P_.m[i] * P_.e[i];
    b.magnitude_J += std::abs(P_.m[i] * P_.e[i]) + kinetic;
  }
  b.kinetic_J = reduce_.sum(b.kinetic_J);
  b.internal_J = reduce_.sum(b.internal_J);
  b.magnitude_J = reduce_.sum(b.magnitude_J);
  return b;
}

template <int Dim>
Vec<Dim> Simulation<Dim>::momentum() const {
  Vec<Dim> s = Vec<Dim>::Zero();
  for (std::size_t i = 0; i < P_.n_real; ++i) s += P_.m[i] * P_.v[i];
  return reduce_.sum<Dim>(s);
}

template <int Dim>
double Simulation<Dim>::totalMass() const {
  return reduce_.sumOver(P_.n_real, [&](std::size_t i) { return P_.m[i]; });
}

template <int Dim>
double Simulation<Dim>::samplePressure(const Vec<Dim>& point) const {
  double num = 0.0, den = 0.0;
  auto add = [&](std::size_t j) {
    const double r = (P_.x[j] - point).norm();
    const double h = P_.h[j];
    if (r >= 2.0 * h) return;
    const double w = (num_.kernel == KernelKind::WendlandC2 ? WendlandC2<Dim>::value(r, h)
                                                            : CubicSpline<Dim>::value(r, h)) *
                     geom_.pairMass(P_.m[j], P_.x[j][0]) / P_.rho[j];
    num += w * P_.p[j];
    den += w;
  };
  // The scan for the particles within 2h runs on every thread (a probe is sampled after every
  // step: on one thread this O(N) scan per probe was a serial part of each step), each thread
  // over one contiguous block of indices; the sums then run over the blocks' hits in index
  // order, the same additions in the same order as the serial loop, so the same bits on any
  // thread count. A block with more hits than its buffer (a probe in a dense 3D support) makes
  // the whole sum serial.
  const std::size_t n = P_.n_real;
  const std::size_t threads = std::size_t(omp_get_max_threads());
  probe_hits_.resize(threads * kProbeHitsPerThread);
  probe_hit_count_.assign(threads, 0);
  bool overflow = false;
#pragma omp parallel num_threads(int(threads)) reduction(|| : overflow)
  {
    const std::size_t t = std::size_t(omp_get_thread_num()),
                      blocks = std::size_t(omp_get_num_threads());
    std::uint32_t* const mine = probe_hits_.data() + t * kProbeHitsPerThread;
    std::size_t found = 0;
    for (std::size_t j = n * t / blocks; j < n * (t + 1) / blocks; ++j) {
      if ((P_.x[j] - point).norm() >= 2.0 * P_.h[j]) continue;
      if (found == kProbeHitsPerThread) {
        overflow = true;
        break;
      }
      mine[found++] = std::uint32_t(j);
    }
    probe_hit_count_[t] = found;
  }
  if (overflow) {
    for (std::size_t j = 0; j < n; ++j) add(j);
  } else {
    for (std::size_t t = 0; t < threads; ++t)
      for (std::size_t k = 0; k < probe_hit_count_[t]; ++k)
        add(probe_hits_[t * kProbeHitsPerThread + k]);
  }
  num = reduce_.sum(num), den = reduce_.sum(den);  // a probe's kernel sum may span processes
  return den > 0.0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

template <int Dim>
void Simulation<Dim>::releaseScratch() {
  rates_.release();
  integrator_.release();
  grid_.release();
}

template <int Dim>
std::size_t Simulation<Dim>::memoryBytes() const {
  auto b = [](const auto& a) { return a.capacity() * sizeof(a[0]); };
  return P_.bytes() + grid_.bytes() + ghosts_.bytes() + rates_.bytes() + integrator_.bytes() +
         b(dormant_) + b(vb_pos_) + b(vb_vel_) + b(vb_disp_) + b(vb_sig_) + b(vb_vm_) +
         b(vb_mpair_);
}

template <int Dim>
const Particles<Dim>& Simulation<Dim>::gathered(bool to_all) {
  if (!decomp_) return P_;
  decomp_->gather(P_, gathered_, to_all);
  return gathered_;
}

template <int Dim>
ParticleView Simulation<Dim>::view(const std::string& case_name,
                                   const std::vector<std::string>& body_names, Scope scope) {
  releaseScratch();
  const Particles<Dim>& Q = scope == Scope::Gathered ? gathered() : P_;
  const std::size_t n = Q.n_real;
  vb_pos_.assign(3 * n, 0.0);
  vb_vel_.assign(3 * n, 0.0);
  vb_disp_.assign(3 * n, 0.0);
  vb_sig_.assign(6 * n, 0.0);
  vb_vm_.resize(n);
  if (geom_.axisymmetric()) {
    vb_mpair_.resize(n);
    for (std::size_t i = 0; i < n; ++i) vb_mpair_[i] = geom_.pairMass(Q.m[i], Q.x[i][0]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) {
      vb_pos_[3 * i + d] = Q.x[i][d];
      vb_vel_[3 * i + d] = Q.v[i][d];
      vb_disp_[3 * i + d] = Q.x[i][d] - Q.x0[i][d];
    }
    const Mat<Dim>& S = Q.S[i];
    const double p = Q.p[i];
    const double s_out = Dim < 3 ? -S.trace() / (3 - Dim) : 0.0;
    // 6 components xx yy zz xy yz xz; out-of-plane diagonal from tr S = 0.
    vb_sig_[6 * i + 0] = S(0, 0) - p;
    vb_sig_[6 * i + 1] = (Dim >= 2 ? S(1, 1) : s_out) - p;
    vb_sig_[6 * i + 2] = (Dim == 3 ? S(Dim - 1, Dim - 1) : s_out) - p;
    if constexpr (Dim >= 2) vb_sig_[6 * i + 3] = S(0, 1);
    if constexpr (Dim == 3) {
      vb_sig_[6 * i + 4] = S(1, Dim - 1);
      vb_sig_[6 * i + 5] = S(0, Dim - 1);
    }
    vb_vm_[i] = strength::vonMises<Dim>(S);
  }
  ParticleView pv;
  pv.count = n;
  pv.dim = Dim;
  pv.time_s = time_;
  pv.step = step_;
  pv.position_m = vb_pos_.data();
  // Scalars and integers straight from the particle arrays (no copy).
  pv.fields = {{"pressure_Pa", 1, Q.p.data()},
               {"density_kg_m3", 1, Q.rho.data()},
               {"velocity_m_s", 3, vb_vel_.data()},
               {"displacement_m", 3, vb_disp_.data()},
               {"internal_energy_J_kg", 1, Q.e.data()},
               {"plastic_strain", 1, Q.eps_p.data()},
               {"von_mises_Pa", 1, vb_vm_.data()},
               {"stress_Pa", 6, vb_sig_.data()},
               {"damage", 1, Q.damage.data()},
               {"smoothing_length_m", 1, Q.h.data()},
               // m per unit depth in 2D (kg/m): with the density, each particle's area (the
               // frames size their splats by it; render/poly_data.hpp point_arrays::kMass). In
               // r–z the pair mass ρA (the ring's mass over 2π r); the ring's own mass follows.
               {Dim == 2   ? "mass_kg_m"
                : Dim == 1 ? "mass_kg_m2"
                           : "mass_kg",
                1, geom_.axisymmetric() ? vb_mpair_.data() : Q.m.data()}};
  if (geom_.axisymmetric()) pv.fields.push_back({"ring_mass_kg", 1, Q.m.data()});
  pv.int_fields = {{"material_id", Q.mat.data()},
                   {"body_id", Q.body.data()},
                   {"failed", Q.failed.data()},
                   {"particle_id", Q.id.data()}};  // render/poly_data.hpp kParticleId
  for (const auto& m : mats_) pv.material_names.push_back(m.name);
  pv.body_names = body_names;
  pv.particle_spacing_m = num_.dx_m;
  pv.case_name = case_name;
  return pv;
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

}  // namespace undex
