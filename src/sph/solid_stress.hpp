// The stress divergence between particles that both carry strength, as the energy-conjugate force
// of a consistent velocity gradient (numerics.solid_gradient = "linear" | "quadratic"; "kernel"
// keeps the SPH pair form of the rest of the solver and does not use this class).
//
// Why: a plate a few particles thick bends too softly in the SPH pair form (46 / 32 % too long a
// period at 2 / 4 particles across). Near a free surface the kernel estimate of ∂u/∂x in bending
// (u = −κxy) is the strain at the centroid of the cut support, not at the particle: the outer
// rows see 40–60 % of their strain. Normalising the gradient (Bonet & Lok 1999) makes it exact for
// linear fields only, and bending is bilinear (xy), so it barely helps. A least-squares fit on the
// second-order Taylor basis (the generalized finite difference method: Liszka & Orkisz 1980,
// Benito, Ureña & Gavete 2001; in SPH: Zhang & Batra 2004's MSPH) is exact for quadratic fields,
// cut support or not.
//
// The gradient of any such estimator is linear in the neighbours' velocities,
//   L_i = Σ_j (v_j − v_i) ⊗ g_ij          (g_ij: geometry only),
// and the force that conserves energy exactly with the internal-energy rate m_i ė_i = V_i σ_i : L_i
// is its conjugate (Bonet & Lok 1999, the variational form):
//   m_i a_i = Σ_j (V_i σ_i g_ij − V_j σ_j g_ji).
// It conserves linear momentum for any g, and angular momentum where the estimator is exact for
// linear fields (both estimators here are). The density of a particle with strength follows from
// the same gradient, dρ_i/dt = −ρ_i tr L_i, so that its pressure work and its density agree.
// The fit is over the neighbours of the same material that carry strength (a failed particle or
// another material is a free surface to it); pairs with other particles keep the pair form.
//
// Per-evaluation use (PairRates): begin(stripes) → the pair loop calls addPair(stripe, k, l) for
// every pair of slots within the support that both carry strength (ghosts too: a mirror ghost
// needs its own fit for g_ji) → finish(...) → rates(k) per real slot.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "case/scene.hpp"
#include "core/types.hpp"

namespace undex {

template <int Dim>
class SolidStress {
 public:
  explicit SolidStress(SolidGradient kind = SolidGradient::Quadratic) : kind_(kind) {}
  // Whether finish() also computes Rates::two_hop (one more pass over the strong pairs).
  void twoHop(bool on) { two_hop_ = on; }

  // One slot that carries strength, at the state the rates are evaluated at.
  struct Node {
    Vec<Dim> x = Vec<Dim>::Zero(), v = Vec<Dim>::Zero();  // position [m], velocity [m/s]
    double h = 0.0;                                       // smoothing length [m]
    double V = 0.0;  // pair volume [m^Dim] (as the pair loop's)
    double rho = 0.0;
    Mat<Dim> sigma = Mat<Dim>::Zero();  // total stress S − pI [Pa]
    int mat = 0;  // material index (the fit takes neighbours of the same material)
  };
  struct Rates {
    Mat<Dim> L;      // velocity gradient ∂v_a/∂x_b [1/s]
    Vec<Dim> force;  // m_i a_i from the conjugate stress divergence [N per unit depth^(3−Dim)]
    double power;    // V_i σ_i : L_i [W per unit depth^(3−Dim)]
    double drho;     // −ρ_i tr L_i [kg/m³/s]
    // Σ_j |g_ij| + |Σ_j g_ij| [1/m]: a Gershgorin bound on the square root of the largest
    // eigenvalue of the gradient operator at i, for the time-step bound (PairRates).
    double stiffness;
    // With twoHop(true) only: Σ_j |g_ji| s_j [1/m²], s_j the neighbours' `stiffness`: the
    // Gershgorin row sum of the second-order operator GᵀG (the elastic stiffness) at i, which also
    // sees how strongly the neighbours' fits lean on i (numerics.solid_dt_bound = "two_hop").
    double two_hop = 0.0;
  };

  // Starts an evaluation over `n_slots` slots, of which those with strong(k) carry strength;
  // `stripes`: how many stripes the pair loop has (each stripe's pairs are collected apart, so that
  // the stripes may run in parallel).
  template <class IsStrong>
  void begin(std::size_t n_slots, IsStrong&& strong, std::size_t stripes) {
    index_.resize(n_slots);
    strong_.clear();
    for (std::size_t k = 0; k < n_slots; ++k) {
      index_[k] = strong(k) ? std::int32_t(strong_.size()) : -1;
      if (index_[k] >= 0) strong_.push_back(std::uint32_t(k));
    }
    if (stripe_pairs_.size() < stripes) stripe_pairs_.resize(stripes);
    for (auto& p : stripe_pairs_) p.clear();  // keeps their room: no allocation per step
  }
  // A pair of strong slots within the kernel support (any order, each pair once).
  void addPair(std::size_t stripe, std::uint32_t k, std::uint32_t l) {
    stripe_pairs_[stripe].emplace_back(k, l);
  }
  // node(k) gives slot k's Node (called once per strong slot); real(k): whether slot k is a real
  // particle (ghosts get a fit, but no rates). `kernel`: which kernel weights the fit.
  template <class NodeOf, class IsReal>
  void finish(NodeOf&& node, IsReal&& real, KernelKind kernel) {
    nodes_.resize(strong_.size());
    real_.resize(strong_.size());
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < strong_.size(); ++s) {
      nodes_[s] = node(strong_[s]);
      real_[s] = real(strong_[s]) ? 1 : 0;
    }
    buildNeighbours();
    fitWeights(kernel);
    conjugateRates();
    if (two_hop_) twoHopStiffness();
  }
  // Slot k's rates (zero for a slot without strength).
  bool has(std::size_t k) const {
    return index_[k] >= 0;
  }
  const Rates& rates(std::size_t k) const {
    return rates_[std::size_t(index_[k])];
  }

  std::size_t bytes() const;
  void release();

  // The gradient weights of particle `i` (nodes[0]) for its neighbours nodes[1..]: g[j − 1], as
  // fitWeights computes them; exposed for the unit tests of the estimator.
  static std::vector<Vec<Dim>> gradientWeights(SolidGradient kind, KernelKind kernel,
                                               const std::vector<Node>& nodes);

 private:
  void buildNeighbours();
  void fitWeights(KernelKind kernel);
  void conjugateRates();
  void twoHopStiffness();
  const Vec<Dim>& weightInRowOf(std::uint32_t b, std::uint32_t a) const;
  double rowStiffness(std::size_t a) const;

  SolidGradient kind_;
  bool two_hop_ = false;
  std::vector<std::int32_t> index_;    // slot → strong index (−1: no strength)
  std::vector<std::uint32_t> strong_;  // strong index → slot
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> stripe_pairs_;
  std::vector<Node> nodes_;
  std::vector<unsigned char> real_;
  // Neighbours of each strong node (strong indices, ascending) and their weights g_ij.
  std::vector<std::uint32_t> row_, fill_, nbr_;
  std::vector<Vec<Dim>> g_;
  std::vector<Rates> rates_;
  std::vector<double> row_stiffness_;  // every node's Rates::stiffness, ghosts too (two_hop)
};

extern template class SolidStress<1>;
extern template class SolidStress<2>;
extern template class SolidStress<3>;

}  // namespace undex
