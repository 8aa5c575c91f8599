// The rates pass: from the particles' current state (EOS, burn and h already evaluated, ghosts
// appended, the cell grid built) to dv/dt, dρ/dt, de/dt, the Jaumann rate dS/dt, the strain rate
// and the time-step bound of every real particle. Three stages in the pair loop's scalar type R
// (double, or float for numerics.pair_precision = float32):
//   gatherSlots   the working set in cell order (one record per particle, positions and h apart)
//                 and the cells that hold a non-quiescent particle; with skip_quiescent only the
//                 records a pair can reach (cells within one cell of such a cell) and the strong
//                 particles';
//   pairLoop      every pair within the kernel support, calling the pair equations of
//                 sph/equations.hpp (in r–z the rings' axial force and energy, ringPair);
//   scatterRates  slot sums → per-particle rates, with the gradient correction, the r–z rings of
//                 sph/geometry.hpp, the Jaumann rate and the time-step bound; for the corrector's
//                 evaluation (revert_hdt > 0) the real particles are taken back to
//                 qⁿ = q* − revert_hdt·q̇(previous rates) as the rates are replaced
//                 (PredictorCorrector::revertToStart), so the step needs no saved copy of x, v, e,
//                 S.
// Simulation owns one and calls evaluate() once per derivative evaluation; a vectorised or
// distributed pair loop replaces this class, not the solver.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "case/scene.hpp"
#include "materials/material.hpp"
#include "sph/geometry.hpp"
#include "sph/grid.hpp"
#include "sph/integrator.hpp"
#include "sph/pair_batch.hpp"
#include "sph/particles.hpp"
#include "sph/solid_stress.hpp"

namespace undex {

template <int Dim>
class PairRates {
 public:
  PairRates(std::vector<Material> materials, Numerics numerics);

  struct Result {
    double dt_bound_s;  // min over this process's particles of the signal and force bounds
    std::size_t pairs;  // interacting pairs
    // numerics.solid_dt_bound = "two_hop" only (else +inf, and the row-sum bound is in
    // dt_bound_s): the min over this process's strong particles of the row-sum bound and of the
    // two-hop bound; the step takes the larger of the two global minima (Simulation).
    double dt_solid_row_sum_s = std::numeric_limits<double>::infinity();
    double dt_solid_two_hop_s = std::numeric_limits<double>::infinity();
  };
  // P holds the real particles [0, n_real) and their ghosts; `grid` is built over all of them.
  // `dormant` (optional, one flag per real particle; used with numerics.skip_quiescent only):
  // on entry which particles the last evaluation left dormant, on return which this one does. A
  // dormant particle is a fluid at exact rest whose rates of this and the last evaluation are
  // exactly zero and whose pairs the loop skipped: until a non-quiescent particle comes within a
  // cell of it, its predictor, EOS, evaluation and corrector change none of its bits, so
  // Simulation skips them, and this pass takes only its time-step bound (the same value as in
  // full).
  Result evaluate(Particles<Dim>& P, const CellGrid<Dim>& grid, PredictorCorrector<Dim>& integrator,
                  double revert_hdt, std::vector<unsigned char>* dormant = nullptr);

  void release();  // frees the working set (rebuilt by the next evaluation)
  // Particle i is quiescent: (nearly) at rest and stress-free (numerics.quiescent_tolerance of
  // its material's scales), so that with numerics.skip_quiescent its pairs with other such
  // particles are skipped. Needs its p from the last evaluation.
  bool quiescent(const Particles<Dim>& P, std::size_t i) const {
    const Mat<Dim> sigma = P.S[i] - P.p[i] * Mat<Dim>::Identity();
    return P.v[i].cwiseAbs().maxCoeff() <= quiet_v_[P.mat[i]] &&
           sigma.cwiseAbs().maxCoeff() <= quiet_sigma_[P.mat[i]];
  }
  std::size_t bytes() const;

 private:
  template <class R>
  void gatherSlots();  // pair-loop working set in cell order, and the active cells
  template <class Kernel, class R>
  void pairLoop();  // numerics.pair_kernel = scalar: one pair at a time
  template <class R>
  void pairLoopBatched();  // numerics.pair_kernel = vector: batches (sph/pair_batch.hpp)
  // Either loop, solid_gradient ≠ kernel (sph/solid_stress.hpp): whether slots k, l (with these
  // flags) are two strong particles of one material, whose stress divergence SolidStress
  // computes; its pass begun over n slots (`flags(k)`: slot k's flags); and finished: the fits
  // and their force.
  bool strongSameMaterial(unsigned char flags_k, unsigned char flags_l, std::uint32_t k,
                          std::uint32_t l) const;
  template <class SlotFlags>
  void beginSolidStress(std::size_t n_slots, SlotFlags&& flags);
  template <class R>
  void finishSolidStress();
  // Both loops' traversal: `body(stripe)` for every stripe of kStripeRows cell rows (even stripes
  // in parallel, then odd), summing the pair counts it returns; and, within a stripe, f(k, l,
  // x_kl, r², h_kl) for each slot pair within `support`·h_kl (in units of h).
  static constexpr std::int64_t kStripeRows = 2;
  template <class StripeBody>
  std::size_t overStripes(StripeBody&& body);
  std::int64_t stripeCount() const;  // stripes of this evaluation's grid
  template <class PairFn>
  void forEachPairInSupport(std::int64_t stripe, double support, PairFn&& f) const;
  // forEachPairInSupport's test on one cell pair of the grid.
  template <class PairFn>
  [[gnu::always_inline]] void testCellPair(const typename CellGrid<Dim>::CellPair& c,
                                           double support, PairFn& f) const;
  // The same pairs in the same order, the candidates tested in the vector units
  // (forEachPairInSupportVectorTest).
  template <class PairFn>
  [[gnu::always_inline]] void vectorTestCellPair(const typename CellGrid<Dim>::CellPair& c,
                                                 double support, PairFn& f) const;
  // A stripe's cell rows [row0, row1) in this evaluation's grid, and the active cells where
  // quiescent ones are skipped (else null): what both traversals hand the grid.
  struct StripeCells {
    std::int64_t row0, row1;
    const unsigned char* active;
  };
  StripeCells stripeCells(std::int64_t stripe) const;
  // The same pairs in the same order, the support test done a cell pair at a time in the vector
  // units (batch::supportCandidates) and repeated exactly on the candidates it keeps.
  template <class PairFn>
  void forEachPairInSupportVectorTest(std::int64_t stripe, double support, PairFn&& f) const;
  template <class R>
  void scatterRates(double revert_hdt);  // slot sums → per-particle rates (and qⁿ, see above)

  std::vector<Material> mats_;
  Numerics num_;
  GeometryPolicy geom_;
  // The evaluation in progress (set by evaluate()).
  Particles<Dim>* P_ = nullptr;
  const CellGrid<Dim>* grid_ = nullptr;
  PredictorCorrector<Dim>* integrator_ = nullptr;
  double dt_bound_ = 0.0;
  double dt_solid_row_sum_ = 0.0, dt_solid_two_hop_ = 0.0;  // Result's
  std::size_t pairs_ = 0;

  // Pair-loop working set, gathered in cell order (slot k holds particle grid_->order()[k]) at each
  // evaluation: the neighbour test streams through positions and h, the pair through one record.
  // Positions and h stay double in both precisions: x_k − x_l is taken before any rounding to
  // float, so a float pair loop sees the separation to float precision, not the position.
  template <class R>
  struct SlotIn {
    Eigen::Matrix<R, Dim, 1> v;
    R m, rho, V, c;                         // mass, density, volume m/ρ, signal speed
    Eigen::Matrix<R, Dim, Dim> sigma, art;  // total stress, artificial stress
    unsigned char flags;
  };
  template <class R>
  struct SlotOut {  // accumulated rates
    Eigen::Matrix<R, Dim, 1> dv = Eigen::Matrix<R, Dim, 1>::Zero();
    R drho = 0, de = 0, mu_max = 0;  // mu_max: max viscous μ over neighbours [m/s]
    Eigen::Matrix<R, Dim, Dim> L = Eigen::Matrix<R, Dim, Dim>::Zero();  // ∂v_a/∂x_b [1/s]
  };
  std::vector<Vec<Dim>> slot_x_;
  std::vector<double> slot_h_;
  // The per-slot records of one precision; the solver's precision has its set in use, the other
  // stays empty.
  template <class R>
  struct SlotSet {
    std::vector<SlotIn<R>> in;
    std::vector<SlotOut<R>> out;
    // M_i of the gradient correction; sized only while numerics.gradient_correction is on.
    std::vector<Eigen::Matrix<R, Dim, Dim>> M;
    // The batched loop's working set instead of in/out/M: the same values as plain records
    // (batch::SlotRecords: one input record and one record of sums per slot), the flags, and
    // one pair batch per thread (allocated once).
    std::vector<R> cols_in, cols_out;
    std::vector<unsigned char> flags;
    std::vector<batch::PairBatch<R, Dim>> batches;
    void release() { *this = SlotSet{}; }
    std::size_t bytes() const {
      return in.capacity() * sizeof(SlotIn<R>) + out.capacity() * sizeof(SlotOut<R>) +
             M.capacity() * sizeof(M[0]) + (cols_in.capacity() + cols_out.capacity()) * sizeof(R) +
             flags.capacity() + batches.capacity() * sizeof(batch::PairBatch<R, Dim>);
    }
  };
  SlotSet<double> slots64_;
  SlotSet<float> slots32_;
  template <class R>
  SlotSet<R>& slots() {
    if constexpr (std::is_same_v<R, float>)
      return slots32_;
    else
      return slots64_;
  }
  // The batched loop's view of SlotSet::cols_in / cols_out (batch::SlotRecords).
  template <class R>
  batch::SlotRecords<R, Dim> records();
  bool batched() const { return usesVectorPairLoop(num_); }
  // numerics.solid_gradient ≠ kernel: the stress divergence of same-material pairs that both carry
  // strength, their velocity gradient and density rate (sph/solid_stress.hpp).
  bool conjugateSolid() const { return num_.solid_gradient != SolidGradient::Kernel; }
  // numerics.solid_kernel ≠ kernel: the strong pairs take the other kernel (OtherKernel).
  bool solidPairsTakeOtherKernel() const {
    return conjugateSolid() && solidKernel(num_) != num_.kernel;
  }
  SolidStress<Dim> solid_;
  // Particle i's rates in P are exact +0 (velocity, density and energy rates).
  bool zeroRates(std::size_t i) const;
  // Particle i, outside the pair loop's reach, whose last and new rates are exact +0, stays
  // dormant (evaluate): a fluid at exact rest, so that every stage of its next step would leave
  // its bits as they are.
  bool dormantAfterRates(std::size_t i, const Material& mat) const;
  std::vector<unsigned char> cell_active_;  // cell holds a non-quiescent particle
  // Within one cell of an active cell: its slots take part in pairs (gatherSlots).
  std::vector<unsigned char> cell_needed_;
  // Per cell the largest h of its slots [m], rounded up to a float (gatherSlots; set where the pair
  // loop reads a cell): the traversal skips a slot's neighbour cell that no support of the pair
  // can reach.
  std::vector<float> cell_h_max_;
  double slots_per_cell_ = 0.0;       // mean slots of the cells the pair loop reads (gatherSlots)
  unsigned char* dormant_ = nullptr;  // evaluate's `dormant` while it runs
  std::vector<double> quiet_v_, quiet_sigma_;  // per material: quiescence thresholds [m/s], [Pa]
};

extern template class PairRates<1>;
extern template class PairRates<2>;
extern template class PairRates<3>;

}  // namespace undex
