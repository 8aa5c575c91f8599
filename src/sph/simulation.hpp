// The SPH solver: multi-material, dimension-generic (1D uniaxial strain, 2D plane strain or
// axisymmetric r–z: sph/geometry.hpp).
//
// One step: the predictor–corrector of sph/integrator.hpp (one derivative evaluation per step, no
// saved copy of qⁿ), the rates in between (EOS and burn per particle, mirror ghosts from
// sph/boundaries.hpp, the pair loop over the cell grid calling the pair equations of
// sph/equations.hpp, the scatter with the Jaumann rate and the time-step bound), then the
// constitutive update of materials/constitutive.hpp, the blow-up check and, every
// numerics.sort_interval steps, a re-sort into cell order.
//
// The pair loop's physics (paper §1.1): continuity Eq. 6 (default), Eq. 3 or the standard Σ m_j
// form with the momentum and energy weights consistent with it, and by default the Hu & Adams
// (2006) density-weighted pair stress; momentum to round-off and Σ(½mv² + m e) exactly in
// continuous time (equations.hpp says how).
#pragma once
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "case/scene.hpp"
#include "materials/burn/programmed_burn.hpp"
#include "materials/material.hpp"
#include "parallel/communicator.hpp"
#include "parallel/decomposition.hpp"
#include "parallel/reduce.hpp"
#include "sph/boundaries.hpp"
#include "sph/energy_guard.hpp"
#include "sph/geometry.hpp"
#include "sph/grid.hpp"
#include "sph/integrator.hpp"
#include "sph/pair_rates.hpp"
#include "sph/particle_view.hpp"
#include "sph/particles.hpp"

namespace undex {

template <int Dim>
struct InitialParticles {
  std::vector<Vec<Dim>> x, v;
  std::vector<double> volume;  // m^Dim (area in 2D)
  std::vector<int> mat, body;
  // Optional initial overrides (empty: material reference state).
  std::vector<double> rho, e;
};

template <int Dim>
struct DetonationSetup {
  Detonation::Mode mode = Detonation::Mode::None;
  Vec<Dim> point = Vec<Dim>::Zero();
  double burn_width_h = 1.5;
};

struct StepTimings {  // accumulated wall seconds by phase
  double eos = 0, ghosts = 0, grid = 0, pairs = 0, integrate = 0, sort = 0;
  double halos = 0, migrate = 0;  // MPI: halo exchange, migration and rebalancing
};

template <int Dim>
class Simulation {
 public:
  // `init` is the whole scene. With a distributed communicator (MPI) every rank passes the same
  // scene and keeps the particles of its region (parallel/decomposition.hpp); ids are the scene's
  // indices on every rank count.
  Simulation(std::vector<Material> materials, Numerics numerics, const InitialParticles<Dim>& init,
             DetonationSetup<Dim> detonation = {}, parallel::Communicator comm = {});

  void step();
  // Advance until time ≥ t_end (the last step is not shortened).
  void advanceTo(double t_end);

  double time() const { return time_; }
  long stepCount() const { return step_; }
  double dt() const { return dt_; }
  const Particles<Dim>& particles() const { return P_; }
  // Any change made through it is unknown to the solver: it forgets which particles were dormant.
  Particles<Dim>& mutableParticles() {
    dormant_.clear();
    return P_;
  }
  const std::vector<Material>& materials() const { return mats_; }
  const parallel::Reduction& reduction() const { return reduce_; }
  const Numerics& numerics() const { return num_; }
  EnergyBudget energy() const;
  Vec<Dim> momentum() const;
  double totalMass() const;
  const StepTimings& timings() const { return timings_; }
  std::size_t pairCount() const { return pairs_; }
  // Real particles the last evaluation left dormant (skipped by the next step; dormant_ below).
  std::size_t dormantCount() const {
    return std::size_t(std::count(dormant_.begin(), dormant_.end(), 1));
  }
  // MPI: this rank's share; halo copies in the last evaluation; rebalances so far.
  const parallel::Communicator& communicator() const { return reduce_.communicator(); }
  std::size_t haloCount() const { return halos_; }
  std::size_t haloBytesSent() const { return decomp_ ? decomp_->haloBytesSent() : 0; }
  long rebalanceCount() const { return rebalances_; }
  long migratedCount() const { return migrated_; }  // particles this rank sent to others so far
  // Σ cost weight of this rank's particles (the load the decomposition balances).
  double localLoad() const;
  // MPI: cut the regions again now (collective; between steps): after a resume on another
  // number of ranks.
  void rebalanceNow();
  // MPI: the regions of the ranks (6 numbers each; empty in one process), which a checkpoint
  // keeps, and their restoration on as many ranks (then the run continues bit for bit).
  std::vector<double> regions() const {
    return decomp_ ? decomp_->regions() : std::vector<double>{};
  }
  void restoreRegions(const std::vector<double>& boxes) {
    if (decomp_) decomp_->restoreRegions(boxes);
  }

  // --- checkpoint/restart (src/io/checkpoint) ---
  // Besides the particle arrays (all of them, including the previous evaluation's rates that the
  // predictor–corrector reuses), these scalars are the whole evolving state: restoring both
  // continues a run bit for bit. Everything else (ghosts, grid, the pair working set) is rebuilt
  // every step.
  struct ClockState {
    double time = 0.0, dt = 0.0;
    long step = 0;
    bool have_rates = false;
  };
  ClockState clock() const { return {time_, dt_, step_, have_rates_}; }
  void restoreClock(const ClockState& c) {
    time_ = c.time, dt_ = c.dt, step_ = c.step, have_rates_ = c.have_rates;
  }

  // SPH interpolation (Shepard-normalised) of pressure at a point; NaN if no particle is near.
  double samplePressure(const Vec<Dim>& point) const;

  // Fill a read-only view for observers; valid until the simulation next advances. Scalar and
  // integer fields point straight at the particle arrays; positions, vectors and the stress tensor
  // (padded to 3D) live in buffers of this object. Frees the pair working set first (see
  // releaseScratch), so an output frame costs no more than a pair-loop evaluation does.
  // Under MPI the view holds this rank's particles (`scope` Local: its piece of the .pvtp) or, on
  // rank 0, every rank's particles in id order (Gathered: frames, damage metrics; empty on the
  // other ranks; collective). In one process both are the particles themselves.
  enum class Scope { Local, Gathered };
  ParticleView view(const std::string& case_name, const std::vector<std::string>& body_names,
                    Scope scope = Scope::Local);
  // Every particle: in one process the particles themselves; under MPI (collective) a copy of
  // all ranks' particles in id order on rank 0 (`to_all`: on every rank), valid until the next
  // call.
  const Particles<Dim>& gathered(bool to_all = false);
  // What the last gathered() (or Gathered view) collected; the particles themselves in one
  // process.
  const Particles<Dim>& lastGathered() const { return decomp_ ? gathered_ : P_; }

  // Frees the pair-loop working set and the cell grid (about 230 B per particle in 2D); the next
  // evaluation rebuilds both. For output and checkpoint times, not for every step.
  void releaseScratch();
  // Bytes held by the solver's arrays (capacities), for the benchmark's memory account.
  std::size_t memoryBytes() const;

 private:
  void initialize(const InitialParticles<Dim>& init);
  // The programmed burn of an explosive material (its D, P_CJ and ρ0, the case's burn width).
  burn::ProgrammedBurn programmedBurn(const Material& mat) const;
  void computeDerived(std::size_t n);  // p, c, S (zeroed without strength), h for real particles
  double maxSmoothingLength() const;   // over the real particles
  // Everything the step needs from the particles' current state before the pair loop (EOS,
  // burn, h), then the ghosts, the grid and the rates (PairRates); with revert_hdt > 0 the real
  // particles are also taken back to qⁿ (PairRates::evaluate).
  void computeRates(double revert_hdt);
  void sortParticles();
  // MPI: migrate the particles that left this rank's region, or rebalance when the load is more
  // uneven than numerics' threshold (at the start of a step, when no stage is in flight).
  void redistribute();
  // The decomposition's estimate of a particle's pair-loop cost, relative to a water particle.
  double costWeight(std::size_t i) const;
  void checkState() const;
  double nextDt() const;

  parallel::Reduction reduce_;  // every reduction over particles goes through it
  std::vector<Material> mats_;
  Numerics num_;
  DetonationSetup<Dim> det_;
  GeometryPolicy geom_;  // plane strain or r–z: masses, the pair mass, the hoop terms
  Particles<Dim> P_;
  CellGrid<Dim> grid_;
  MirrorGhosts<Dim> ghosts_;  // mirror images across the symmetry planes, rebuilt every evaluation
  PairRates<Dim> rates_;      // the pair loop and its working set
  double time_ = 0.0, dt_ = 0.0;
  double dt_bound_ = 0.0;  // min over particles of the signal and force bounds (before CFL) [s]
  long step_ = 0;
  bool have_rates_ = false;
  std::size_t pairs_ = 0;
  StepTimings timings_;
  std::unique_ptr<parallel::Decomposition<Dim>> decomp_;  // MPI only (more than one rank)
  std::size_t halos_ = 0;
  long rebalances_ = 0;
  long migrated_ = 0;
  double halo_margin_m_ = 0.0;          // how far a particle moved since the step's migration [m]
  PredictorCorrector<Dim> integrator_;  // holds ρⁿ between its stages
  // One flag per real particle: dormant after the last evaluation (PairRates::evaluate), so its
  // predictor, EOS and corrector are skipped (they would leave its bits as they are). Derived,
  // not state: empty (none dormant) after a restore or any change through mutableParticles(),
  // and the next step computes every particle in full. With numerics.skip_quiescent in one
  // process only (a migrating particle would need its flag sent along).
  std::vector<unsigned char> dormant_;
  bool dormancy() const { return num_.skip_quiescent && num_.skip_dormant && !decomp_; }
  const unsigned char* dormantFlags() const {
    return dormant_.size() == P_.n_real && !dormant_.empty() ? dormant_.data() : nullptr;
  }
  // view buffers (3D-padded positions, velocity, displacement, stress; von Mises)
  std::vector<double> vb_pos_, vb_vel_, vb_disp_, vb_sig_, vb_vm_;
  std::vector<double> vb_mpair_;  // r–z: the pair mass ρA per particle (mass_kg_m)
  Particles<Dim> gathered_;       // MPI: gathered() and Scope::Gathered views
  // samplePressure: each thread's particles within 2h of the probe (kProbeHitsPerThread each)
  static constexpr std::size_t kProbeHitsPerThread = 1024;
  mutable std::vector<std::uint32_t> probe_hits_;
  mutable std::vector<std::size_t> probe_hit_count_;
};

extern template class Simulation<1>;
extern template class Simulation<2>;
extern template class Simulation<3>;

}  // namespace undex
