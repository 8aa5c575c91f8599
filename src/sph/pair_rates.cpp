// The rates pass; see pair_rates.hpp.
#include "sph/pair_rates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include <Eigen/LU>  // determinant, inverse (gradient correction)

#include "materials/strength/strength.hpp"
#include "sph/equations.hpp"
#include "sph/kernel.hpp"

namespace undex {
namespace {

// Both traversals' support test of slots k and l (positions xs, smoothing lengths hs): f(k, l,
// x_kl, r², h_kl) where the pair lies inside `support`·h_kl and its particles do not coincide.
template <int Dim, class PairFn>
[[gnu::always_inline]] inline void ifInSupport(const Vec<Dim>* xs, const double* hs,
                                               std::uint32_t k, std::uint32_t l, double support,
                                               PairFn& f) {
  const Vec<Dim> dx = xs[k] - xs[l];
  const double r2 = dx.squaredNorm();
  const double hij = 0.5 * (hs[k] + hs[l]);
  const double supp = support * hij;
  if (r2 >= supp * supp || r2 < 1e-24 * hij * hij) return;
  f(k, l, dx, r2, hij);
}

// Whether a slot at x_k with smoothing length h_k can have a pair within `support`·h_kl with any
// slot of a cell of box `box` whose largest h is h_b: else the traversal skips that cell for it,
// which leaves the pairs and their order as they are (ifInSupport's h_kl and support·h_kl are
// rounded alike, from h_l ≤ h_b, so never above this reach).
template <int Dim>
[[gnu::always_inline]] inline bool reaches(const typename CellGrid<Dim>::CellBox& box,
                                           const Vec<Dim>& x_k, double h_k, double h_b,
                                           double support) {
  return box.reaches(x_k, support * (0.5 * (h_k + h_b)));
}

constexpr unsigned char kStrength = 1;   // particle carries deviatoric stress
constexpr unsigned char kArtStress = 2;  // particle has a non-zero artificial stress
constexpr unsigned char kGhost = 4;      // mirror ghost (rates discarded)
constexpr unsigned char kActive = 8;     // moving or stressed (not quiescent)
// σ = −p I exactly (S = 0, no artificial stress): the batched loop's isotropic form (pair_batch)
constexpr unsigned char kIsotropic = 16;
// r–z: the ring takes the compatible axial force (equations::ringPair): a fluid ring everywhere,
// one with shear strength at r ≥ 2h (sph/geometry.hpp, areaAxialForce), unless
// numerics.rz_axial_force = "area"
constexpr unsigned char kCompatibleAxial = 32;
// The slot's record was gathered (gatherSlots): its cell is within one cell of a non-quiescent
// particle's, or it carries strength. A slot without it takes part in no pair.
constexpr unsigned char kNeeded = 64;
// h Σ_j V_j |∇W_ij| inside a 2D lattice for the cubic spline (2πh ∫|W'| r dr = 15/7): the
// kernel form's stiffness, which its signal-speed time-step bound is stable for.
constexpr double kKernelStiffness = 15.0 / 7.0;
// Calibrated on the plate of `undex study stability --only shell` (quadratic fit, no bound):
// stable at CFL 0.2 for 3–6 particles across, blown up at 0.25 (3 across) and 0.3 (3 and 4).
// With the factor 1.5 the worst surface particle runs at an effective CFL 0.16 (margin 1.25)
// and interior particles keep the kernel form's bound.
constexpr double kSolidStiffnessScale = 1.5;
// numerics.solid_dt_bound = "two_hop": the bound kTwoHopScale·(15/7)/(h √τ), τ = Σ_j |g_ji| s_j
// (SolidStress::Rates::two_hop). Measured on the same plate without any bound (stable: a drift
// of the total energy ≤ 1e-3): CFL·h√τ_max is stable to 1.18 / 1.33 / 1.23 / 1.23 and not from
// 1.29 / 1.42 / 1.31 / 1.31 at 3 / 4 / 6 / 12 across (h√τ_max 5.37 / 4.74 / 4.10 / 4.10), where
// CFL·h s_max (5.94 at every thickness) spreads over 1.31 … 1.78: τ sees what makes a thin plate
// stiffer, the row sum does not. The factor puts CFL·h√τ at 0.3·1.35·(15/7) = 0.87, the row-sum
// bound's margin (1.36) below the smallest stable value (1.18, 3 across).
constexpr double kTwoHopScale = 1.35;

}  // namespace

template <int Dim>
PairRates<Dim>::PairRates(std::vector<Material> materials, Numerics numerics)
    : mats_(std::move(materials)),
      num_(std::move(numerics)),
      geom_{num_.geometry, num_.rz_axial_force},
      solid_(num_.solid_gradient == SolidGradient::Linear ? SolidGradient::Linear
                                                          : SolidGradient::Quadratic) {
  solid_.twoHop(num_.solid_dt_bound == SolidDtBound::TwoHop);
  // Quiescence thresholds per material, from its reference state (see Numerics::skip_quiescent).
  for (const Material& mat : mats_) {
    const double c2 = eos::evaluate(mat.eos, mat.density0_kg_m3, mat.e0_J_kg).sound_speed2;
    const double c0 = std::sqrt(std::max(c2, 0.0));
    quiet_v_.push_back(num_.quiescent_tolerance * c0);
    quiet_sigma_.push_back(num_.quiescent_tolerance * mat.density0_kg_m3 * c0 * c0);
  }
}

template <int Dim>
typename PairRates<Dim>::Result PairRates<Dim>::evaluate(Particles<Dim>& P,
                                                         const CellGrid<Dim>& grid,
                                                         PredictorCorrector<Dim>& integrator,
                                                         double revert_hdt,
                                                         std::vector<unsigned char>* dormant) {
  P_ = &P, grid_ = &grid, integrator_ = &integrator;
  dormant_ = dormant && num_.skip_quiescent ? dormant->data() : nullptr;
  const bool wendland = num_.kernel == KernelKind::WendlandC2;
  if (num_.pair_precision == PairPrecision::Float32) {
    if (batched())
      pairLoopBatched<float>();
    else
      wendland ? pairLoop<WendlandC2<Dim>, float>() : pairLoop<CubicSpline<Dim>, float>();
    scatterRates<float>(revert_hdt);
  } else {
    if (batched())
      pairLoopBatched<double>();
    else
      wendland ? pairLoop<WendlandC2<Dim>, double>() : pairLoop<CubicSpline<Dim>, double>();
    scatterRates<double>(revert_hdt);
  }
  P_ = nullptr, grid_ = nullptr, integrator_ = nullptr, dormant_ = nullptr;
  return {dt_bound_, pairs_, dt_solid_row_sum_, dt_solid_two_hop_};
}

template <int Dim>
void PairRates<Dim>::release() {
  auto release = [](auto& a) { std::decay_t<decltype(a)>().swap(a); };
  release(slot_x_), release(slot_h_), release(cell_active_), release(cell_needed_),
      release(cell_h_max_);
  slots64_.release(), slots32_.release();
  solid_.release();
}

namespace {
// +0 exactly (not −0: x + (+0) turns −0 into +0, and an unchanged state is the point).
bool plusZero(double x) {
  return x == 0.0 && !std::signbit(x);
}
bool noMinusZero(double x) {
  return !(x == 0.0 && std::signbit(x));
}
}  // namespace

template <int Dim>
bool PairRates<Dim>::zeroRates(std::size_t i) const {
  const Particles<Dim>& P = *P_;
  for (int a = 0; a < Dim; ++a)
    if (!plusZero(P.dv[i][a])) return false;
  return plusZero(P.drho[i]) && plusZero(P.de[i]);
}

template <int Dim>
bool PairRates<Dim>::dormantAfterRates(std::size_t i, const Material& mat) const {
  if (mat.hasStrength() || mat.explosive) return false;
  const Particles<Dim>& P = *P_;
  for (int a = 0; a < Dim; ++a)
    if (!plusZero(P.v[i][a]) || !noMinusZero(P.x[i][a])) return false;
  return noMinusZero(P.e[i]) && P.rho[i] >= num_.min_density_ratio * mat.density0_kg_m3;
}

template <int Dim>
std::size_t PairRates<Dim>::bytes() const {
  auto b = [](const auto& a) { return a.capacity() * sizeof(a[0]); };
  return b(slot_x_) + b(slot_h_) + slots64_.bytes() + slots32_.bytes() + b(cell_active_) +
         b(cell_needed_) + b(cell_h_max_) + solid_.bytes();
}

template <int Dim>
template <class R>
void PairRates<Dim>::gatherSlots() {
  const std::size_t n = P_->size(), nr = P_->n_real;
  const auto& order = grid_->order();
  SlotSet<R>& set = slots<R>();
  auto& slot_in = set.in;
  auto& slot_out = set.out;
  const bool batched = this->batched();
  // Past the last slot, batch::kSupportPad slots far from every particle: the vector support
  // test reads whole blocks of candidates (forEachPairInSupportVectorTest).
  slot_x_.resize(n + batch::kSupportPad);
  slot_h_.resize(n + batch::kSupportPad);
  std::fill(slot_x_.begin() + std::ptrdiff_t(n), slot_x_.end(),
            Vec<Dim>::Constant(std::numeric_limits<double>::infinity()));
  std::fill(slot_h_.begin() + std::ptrdiff_t(n), slot_h_.end(), 0.0);
  using Rec = batch::SlotRecords<R, Dim>;
  const std::size_t out_stride = std::size_t(Rec::outStride(num_.gradient_correction));
  if (batched) {
    set.cols_in.resize(std::size_t(Rec::inColumns(geom_.axisymmetric())) * n);
    set.cols_out.resize(out_stride * n);
  } else {
    slot_in.resize(n);
    slot_out.resize(n);
  }
  set.flags.resize(n);  // both loops: scatterRates and the solid stress read them here
  // Slot k's whole record (particle i = order[k]), with kNeeded among its flags.
  auto gatherSlot = [&](std::size_t k) {
    const std::uint32_t i = order[k];
    slot_x_[k] = P_->x[i];
    slot_h_[k] = P_->h[i];
    SlotIn<R> s;
    const Vec<Dim> v = P_->v[i];
    // The pair loop's mass: per metre of depth of the model plane (ρ A; in r–z the ring mass over
    // 2π r, sph/geometry.hpp).
    const double m = geom_.pairMass(P_->m[i], P_->x[i][0]), rho = P_->rho[i];
    double V = m / rho;
    s.v = v.template cast<R>();
    s.m = R(m);
    s.rho = R(rho);
    s.c = R(P_->c[i]);
    // A particle's volume in the pair weights is capped at ratio^(2D) V0 (ratio =
    // adaptive_h_max_ratio; 16 V0 in 2D: products below ρ0/16, cavitated water below ρ0/16),
    // what a kernel of the largest h would still resolve at a particle spacing of ratio·h. Without
    // it a particle at the density floor carries V = m/ρ_floor = 1000 V0 and the V² weights of its
    // pairs blow up (coarse charges 5 particles across did). Used in force and energy alike, so
    // conservation stays exact; the EOS keeps the particle's own density.
    const double h_cap = num_.adaptive_h_max_ratio * num_.adaptive_h_max_ratio * P_->h0[i];
    V = std::min(V, std::pow(h_cap / num_.h_over_dx, static_cast<double>(Dim)));
    s.V = R(V);
    // Total stress σ = S − pI and artificial stress R(σ) live only here (not per particle): for a
    // ghost both follow from its mirrored S and copied p (R is covariant under reflection).
    const Material& mat = mats_[P_->mat[i]];
    const bool strong = mat.hasStrength() && !P_->failed[i];
    const Mat<Dim> sigma = P_->S[i] - P_->p[i] * Mat<Dim>::Identity();
    const Mat<Dim> art = strong && mat.artificial_stress
                             ? equations::artificialStress<Dim>(sigma, num_.artificial_stress_eps)
                             : Mat<Dim>::Zero();
    s.sigma = sigma.template cast<R>();
    s.art = art.template cast<R>();
    unsigned char f = 0;
    if (strong) f |= kStrength;
    if (art.squaredNorm() > 0.0) f |= kArtStress;
    if (i >= nr) f |= kGhost;
    if (!(f & kArtStress) && (P_->S[i].array() == 0.0).all()) f |= kIsotropic;
    // Quiescent: (nearly) at rest and stress-free, so every term of a pair of two such particles
    // vanishes or is negligible: v_ij ≈ 0 (continuity, viscosity, L) and σ ≈ R ≈ 0 (force).
    if (!quiescent(*P_, i)) f |= kActive;
    const bool compatible_axial =
        geom_.axisymmetric() && !areaAxialForce(P_->x[i][0], P_->h[i], geom_.axial_force, strong);
    if (compatible_axial) f |= kCompatibleAxial;
    f |= kNeeded;
    s.flags = f;
    set.flags[k] = f;
    if (batched) {  // the same values in columns (batch::SlotRecords); the sums zeroed
      R* in = set.cols_in.data();
      auto put = [&](int c, R value) { in[std::size_t(c) * n + k] = value; };
      for (int a = 0; a < Dim; ++a) put(Rec::kV + a, s.v[a]);
      put(Rec::kM, s.m), put(Rec::kRho, s.rho), put(Rec::kVol, s.V), put(Rec::kC, s.c);
      if (geom_.axisymmetric()) {
        const R r = R(std::abs(P_->x[i][0]));
        put(Rec::kRing, compatible_axial ? r : -r);
      }
      for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) {
          put(Rec::kSigma + a * Dim + b, s.sigma(a, b));
          put(Rec::kArt + a * Dim + b, s.art(a, b));
        }
      std::fill_n(set.cols_out.data() + k * out_stride, out_stride, R(0));
    } else {
      slot_in[k] = s;
      slot_out[k] = SlotOut<R>{};
    }
  };
  const std::size_t ncell = grid_->cellCount();
  cell_h_max_.resize(ncell);
  // Cell c's largest h; returns the slots it holds (counted, with the cells holding any, for
  // slots_per_cell_).
  auto cellHMax = [&](std::size_t c) -> std::size_t {
    double h_max = 0.0;
    for (std::uint32_t k = grid_->cellBegin(c); k < grid_->cellBegin(c + 1); ++k)
      h_max = std::max(h_max, slot_h_[k]);
    // In float, rounded up: never below the largest h (and half the bytes of a double per cell,
    // 19 B per particle in the 3D bench's slab, whose grid holds ~5 cells per particle).
    float h_up = float(h_max);
    if (double(h_up) < h_max) h_up = std::nextafter(h_up, std::numeric_limits<float>::infinity());
    cell_h_max_[c] = h_up;
    return grid_->cellBegin(c + 1) - grid_->cellBegin(c);
  };
  std::size_t cells_held = 0, slots_held = 0;
  if (!num_.skip_quiescent) {  // the pair loop then visits every cell pair: every slot is needed
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) gatherSlot(k);
#pragma omp parallel for schedule(static) reduction(+ : cells_held, slots_held)
    for (std::size_t c = 0; c < ncell; ++c) {
      const std::size_t held = cellHMax(c);
      cells_held += held > 0, slots_held += held;
    }
    slots_per_cell_ = cells_held > 0 ? double(slots_held) / double(cells_held) : 0.0;
    return;
  }
  // With quiescent pairs skipped, the pair loop reads only the slots of cells within one cell of
  // a cell holding a non-quiescent particle (CellGrid::dilateCells); the others' records are
  // neither gathered nor their (zero) sums read back (scatterRates), which on a scene mostly at
  // rest is most of the particles. Strong slots are gathered wherever they are: SolidStress
  // takes a node of each.
  cell_active_.assign(ncell, 0);
  cell_needed_.resize(ncell);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < ncell; ++c)
    for (std::uint32_t k = grid_->cellBegin(c); k < grid_->cellBegin(c + 1); ++k)
      if (!quiescent(*P_, order[k])) {
        cell_active_[c] = 1;
        break;
      }
  grid_->dilateCells(cell_active_.data(), cell_needed_.data());
  // Dynamic: the needed cells lie together (around the charge), so static blocks would give one
  // thread most of the records to gather.
#pragma omp parallel for schedule(dynamic, 512) reduction(+ : cells_held, slots_held)
  for (std::size_t c = 0; c < ncell; ++c) {
    for (std::uint32_t k = grid_->cellBegin(c); k < grid_->cellBegin(c + 1); ++k) {
      const std::uint32_t i = order[k];
      if (cell_needed_[c] || (mats_[P_->mat[i]].hasStrength() && !P_->failed[i]))
        gatherSlot(k);
      else
        set.flags[k] = i >= nr ? kGhost : 0;
    }
    // Every slot of a needed cell was gathered; the pair loop reads no other cell.
    if (cell_needed_[c]) {
      const std::size_t held = cellHMax(c);
      cells_held += held > 0, slots_held += held;
    }
  }
  slots_per_cell_ = cells_held > 0 ? double(slots_held) / double(cells_held) : 0.0;
}

template <int Dim>
template <class Kernel, class R>
void PairRates<Dim>::pairLoop() {
  using VecR = Eigen::Matrix<R, Dim, 1>;
  using MatR = Eigen::Matrix<R, Dim, Dim>;
  gatherSlots<R>();
  auto& slot_in = slots<R>().in;
  auto& slot_out = slots<R>().out;
  const DensityForm form = num_.density;
  const bool density_weighted = num_.density_weighted_stress;
  const R alpha = R(num_.av_alpha), beta = R(num_.av_beta);
  const R an = R(num_.artificial_stress_n);
  const int whole_n = equations::wholeExponent(num_.artificial_stress_n);
  const R inv_hdx = R(1.0 / num_.h_over_dx);
  const bool correct = num_.gradient_correction;
  const bool axisymmetric = geom_.axisymmetric();
  // r–z: each pair's force from its parts and the rings' sums (equations::ringPair) instead of
  // the plane pair force and work.
  const bool ring_sums = Dim == 2 && axisymmetric;
  auto& slot_M = slots<R>().M;
  if (correct) slot_M.assign(slot_in.size(), MatR::Zero());
  // numerics.solid_gradient ≠ kernel: pairs of strong particles of one material get their stress
  // divergence from SolidStress (collected here, evaluated after the loop); a strong particle's
  // density rate and velocity gradient come from there too, so the loop leaves them out.
  const bool conj = conjugateSolid();
  auto strongPair = [&](std::uint32_t k, std::uint32_t l) {
    return strongSameMaterial(slot_in[k].flags, slot_in[l].flags, k, l);
  };
  const unsigned char* flags = slots<R>().flags.data();  // every slot's, gathered or not
  if (conj) beginSolidStress(slot_in.size(), [&](std::size_t k) { return flags[k]; });
  // numerics.solid_kernel ≠ kernel: the strong pairs take the other kernel (same 2h support).
  using Other = typename OtherKernel<Kernel>::type;
  const bool other_for_strong = solidPairsTakeOtherKernel();
  // One pair (slots k, l) within the kernel support, `strong` whether SolidStress has its stress
  // (strongPair): returns whether it interacted.
  auto interact = [&](std::uint32_t k, std::uint32_t l, const VecR& dx, R r2, R hij,
                      bool strong) -> bool {
    const SlotIn<R>& A = slot_in[k];
    const SlotIn<R>& B = slot_in[l];
    if (A.flags & B.flags & kGhost) return false;  // ghost–ghost pairs act on no real particle
    SlotOut<R>& oa = slot_out[k];
    SlotOut<R>& ob = slot_out[l];
    const R r = std::sqrt(r2);
    // The pair's kernel (numerics.solid_kernel for a strong pair, else numerics.kernel).
    const bool other = other_for_strong && strong;
    auto W = [other](R q, R h) {
      return other ? Other::template value<R>(q, h) : Kernel::template value<R>(q, h);
    };
    const R dW =
        other ? Other::template derivative<R>(r, hij) : Kernel::template derivative<R>(r, hij);
    const VecR gradW = dx * (dW / r);
    const VecR vij = A.v - B.v;
    const R vdot = vij.dot(gradW);
    const R Vi = A.V, Vj = B.V;
    const auto cont = equations::continuity(form, A.m, B.m, A.rho, B.rho, Vi, Vj, vdot);
    const bool own_rho_i = conj && (A.flags & kStrength), own_rho_j = conj && (B.flags & kStrength);
    if (!own_rho_i) oa.drho += cont.drho_i;
    if (!own_rho_j) ob.drho += cont.drho_j;
    R wi = cont.w_i, wj = cont.w_j;
    const auto visc_p =
        equations::viscousPressure<R>(dx, vij, r2, hij, A.c, B.c, A.rho, B.rho, alpha, beta);
    const R q = visc_p.q;
    oa.mu_max = std::max(oa.mu_max, visc_p.mu);
    ob.mu_max = std::max(ob.mu_max, visc_p.mu);
    MatR si = A.sigma, sj = B.sigma;
    if (strong) si.setZero(), sj.setZero();  // SolidStress has their stress
    if ((A.flags | B.flags) & kArtStress) {
      const R fn = equations::artificialStressFactor(W(r, hij), W(hij * inv_hdx, hij), an, whole_n);
      si += fn * A.art;
      sj += fn * B.art;
    }
    if (density_weighted) wi = wj = equations::densityWeightedWeight(Vi, Vj);  // Hu & Adams
    const R vv = Vi * Vj;
    const R visc = equations::viscousWorkHalf(vv, q, vdot);
    if (ring_sums) {
      if constexpr (Dim == 2) {
        const VecR si_g = si * gradW, sj_g = sj * gradW;  // each particle's own stress
        const auto fp = equations::pairForceParts(si_g, sj_g, wi, wj, A.rho, B.rho, vv, q, gradW,
                                                  vij, visc, density_weighted);
        // r_i − r_j from the doubles (before any rounding to float, as for x_ij).
        const double x_i = std::abs(slot_x_[k][0]), x_j = std::abs(slot_x_[l][0]);
        const R r_i = R(x_i), r_j = R(x_j);
        const R compatible_i = (A.flags & kCompatibleAxial) ? R(1) : R(0);
        const R compatible_j = (B.flags & kCompatibleAxial) ? R(1) : R(0);
        const auto rp =
            equations::ringPair(r_i, r_j, R(x_i - x_j), fp.F, fp.F_i, fp.F_j, fp.F_v, A.v, B.v,
                                fp.work_i, fp.work_j, compatible_i, compatible_j, density_weighted);
        oa.dv[0] += fp.F[0], ob.dv[0] -= fp.F[0];
        oa.dv[1] += rp.axial_i, ob.dv[1] -= rp.axial_j;
        oa.de += rp.energy_i, ob.de += rp.energy_j;
      }
    } else {
      if (density_weighted) {  // Hu & Adams: one stress for the pair
        const MatR sbar = equations::densityWeightedStress(si, sj, A.rho, B.rho);
        si = sbar, sj = sbar;
      }
      const VecR si_g = si * gradW, sj_g = sj * gradW;
      const VecR F = equations::pairForce(wi, wj, si_g, sj_g, vv, q, gradW);
      oa.dv += F;
      ob.dv -= F;
      oa.de += equations::pairWork(wi, vij, si_g, visc);
      ob.de += equations::pairWork(wj, vij, sj_g, visc);
    }
    if (!conj && ((A.flags | B.flags) & kStrength)) {
      const MatR vg = vij * gradW.transpose();
      const R ai = wi / Vi, aj = wj / Vj;
      equations::addVelocityGradient(oa.L, ai, vg);
      equations::addVelocityGradient(ob.L, aj, vg);
      if (correct) {  // the same sum with x_ij for v_ij: M_i (see scatterRates)
        const MatR xg = dx * gradW.transpose();
        slot_M[k] -= ai * xg;
        slot_M[l] -= aj * xg;
      }
    }
    return true;
  };
  pairs_ = overStripes([&](std::int64_t stripe) {
    std::size_t local = 0;
    // The support test inline (about 3 candidates per interacting pair), the pair out of line.
    forEachPairInSupport(
        stripe, Kernel::kSupport,
        [&](std::uint32_t k, std::uint32_t l, const Vec<Dim>& dx, double r2, double hij) {
          const bool strong = conj && strongPair(k, l);
          if (strong) solid_.addPair(std::size_t(stripe), k, l);
          if constexpr (std::is_same_v<R, double>)
            local += interact(k, l, dx, r2, hij, strong);
          else
            local += interact(k, l, dx.template cast<R>(), R(r2), R(hij), strong);
        });
    return local;
  });
  if (conj) finishSolidStress<R>();
}

template <int Dim>
template <class StripeBody>
std::size_t PairRates<Dim>::overStripes(StripeBody&& body) {
  // Stripes of kStripeRows cell rows; a stripe writes to its rows and the first row of the next,
  // so the even stripes are disjoint and run in parallel, then the odd ones. The partition does
  // not depend on the thread count: results are identical for any number of threads.
  // Stripes and their phases are counted on the grid's lattice (CellGrid::firstRow; 0 in one
  // process), so that an MPI rank's grid, a piece of the one-process grid, cuts its rows into the
  // same stripes in the same phases: every particle then receives its pairs in the same order.
  const std::int64_t stripes = stripeCount(), first = grid_->firstRow() / kStripeRows;
  std::size_t pairs = 0;
  for (std::int64_t phase = 0; phase < 2; ++phase) {
    const std::int64_t start = (first + phase) % 2;  // the first local stripe of this phase
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : pairs)
    for (std::int64_t s = start; s < stripes; s += 2) pairs += body(s);
  }
  return pairs;
}

template <int Dim>
std::int64_t PairRates<Dim>::stripeCount() const {
  const std::int64_t offset = grid_->firstRow() % kStripeRows;
  return (grid_->rows() + offset + kStripeRows - 1) / kStripeRows;
}

template <int Dim>
template <class PairFn>
void PairRates<Dim>::forEachPairInSupport(std::int64_t stripe, double support, PairFn&& f) const {
  const StripeCells cells = stripeCells(stripe);
  grid_->forEachCellPair(
      cells.row0, cells.row1,
      cells.active, [&](const typename CellGrid<Dim>::CellPair& c) __attribute__((always_inline)) {
        testCellPair(c, support, f);
      });
}

template <int Dim>
template <class PairFn>
[[gnu::always_inline]] inline void PairRates<Dim>::testCellPair(
    const typename CellGrid<Dim>::CellPair& c, double support, PairFn& f) const {
  const Vec<Dim>* const xs = slot_x_.data();
  const double* const hs = slot_h_.data();
  if (c.same) {
    for (std::uint32_t k = c.a0; k < c.a1; ++k)
      for (std::uint32_t l = k + 1; l < c.b1; ++l) ifInSupport<Dim>(xs, hs, k, l, support, f);
    return;
  }
  // A neighbour cell out of a slot's reach (reaches) is skipped for it. Where the cells are larger
  // than most supports (an expanded charge's h sets the cell size) most neighbour cells are out of
  // reach of most slots. Not in 3D (see vectorTestCellPair): there every slot takes every
  // neighbour cell.
  const double h_b = double(cell_h_max_[c.b]);
  for (std::uint32_t k = c.a0; k < c.a1; ++k)
    if (Dim == 3 || reaches<Dim>(c.box, xs[k], hs[k], h_b, support))
      for (std::uint32_t l = c.b0; l < c.b1; ++l) ifInSupport<Dim>(xs, hs, k, l, support, f);
}

template <int Dim>
typename PairRates<Dim>::StripeCells PairRates<Dim>::stripeCells(std::int64_t stripe) const {
  const std::int64_t offset = grid_->firstRow() % kStripeRows;  // local row of lattice row 0
  return {std::max<std::int64_t>(0, stripe * kStripeRows - offset),
          (stripe + 1) * kStripeRows - offset, num_.skip_quiescent ? cell_active_.data() : nullptr};
}

template <int Dim>
template <class PairFn>
void PairRates<Dim>::forEachPairInSupportVectorTest(std::int64_t stripe, double support,
                                                    PairFn&& f) const {
  const StripeCells cells = stripeCells(stripe);
  grid_->forEachCellPair(
      cells.row0, cells.row1, cells.active,
      // always_inline: left to GCC's limits this visitor stayed a function of its own, called
      // per cell pair, and the 3D steps were 8 % slower.
      [&](const typename CellGrid<Dim>::CellPair& c)
          __attribute__((always_inline)) { vectorTestCellPair(c, support, f); });
}

template <int Dim>
template <class PairFn>
[[gnu::always_inline]] inline void PairRates<Dim>::vectorTestCellPair(
    const typename CellGrid<Dim>::CellPair& c, double support, PairFn& f) const {
  const Vec<Dim>* const xs = slot_x_.data();
  const double* const hs = slot_h_.data();
  constexpr std::uint32_t kRun = batch::kSupportRun;
  const std::uint32_t a0 = c.a0, a1 = c.a1, b0 = c.b0, b1 = c.b1;
  const bool same = c.same;
  const double h_b = double(cell_h_max_[c.b]);
  // testCellPair's test, exactly, on a candidate the vector test kept
  auto exact = [&](std::uint32_t k, std::uint32_t l) {
    ifInSupport<Dim>(xs, hs, k, l, support, f);
  };
  // The candidates in runs of kRun, each against up to kRun slots of the cell at a time; for each
  // slot its runs in order, so the pairs come in testCellPair's order.
  std::uint64_t masks[kRun];
  for (std::uint32_t k0 = a0; k0 < a1; k0 += kRun) {
    const std::uint32_t n = std::min(kRun, a1 - k0);
    if (b1 - b0 <= kRun) {  // one run (nearly always: a cell holds ~18 particles in 3D)
      // The slots that reach the other cell (all of the own cell's; testCellPair), their
      // positions and h side by side for the one call.
      std::uint32_t reached[kRun];
      alignas(64) double x_reached[kRun * Dim], h_reached[kRun];
      std::uint32_t nr = 0;
      // All slots in place for the own cell, and in 3D, which has no skip (testCellPair): the 3D
      // cells are 2 h wide and most slots reach most neighbour cells; with it the 3D bench gained
      // nothing (209 k: vector 0.290–0.293 against 0.287–0.291 s/step, scalar 0.532–0.535
      // against 0.525–0.527).
      if (same || Dim == 3) {
        for (std::uint32_t i = 0; i < n; ++i) reached[i] = k0 + i;
        nr = n;
        batch::supportCandidates<Dim>(xs[k0].data(), hs + k0, int(n), xs[b0].data(), hs + b0,
                                      int(b1 - b0), support, masks);
      } else {
        for (std::uint32_t k = k0; k < k0 + n; ++k)
          if (reaches<Dim>(c.box, xs[k], hs[k], h_b, support)) {
            for (int a = 0; a < Dim; ++a) x_reached[nr * Dim + std::uint32_t(a)] = xs[k][a];
            h_reached[nr] = hs[k];
            reached[nr++] = k;
          }
        if (nr == 0) continue;
        batch::supportCandidates<Dim>(x_reached, h_reached, int(nr), xs[b0].data(), hs + b0,
                                      int(b1 - b0), support, masks);
      }
      for (std::uint32_t i = 0; i < nr; ++i) {
        const std::uint32_t k = reached[i];
        std::uint64_t bits = masks[i];
        // The own cell: only l > k (bit k − b0 and those below it dropped).
        if (same) bits &= ~((std::uint64_t(2) << (k - b0)) - 1);
        for (; bits; bits &= bits - 1) exact(k, b0 + std::uint32_t(__builtin_ctzll(bits)));
      }
    } else {
      for (std::uint32_t k = k0; k < k0 + n; ++k)
        for (std::uint32_t c0 = same ? k + 1 : b0; c0 < b1; c0 += kRun) {
          const std::uint32_t m = std::min(kRun, b1 - c0);
          std::uint64_t bits;
          batch::supportCandidates<Dim>(xs[k].data(), hs + k, 1, xs[c0].data(), hs + c0, int(m),
                                        support, &bits);
          for (; bits; bits &= bits - 1) exact(k, c0 + std::uint32_t(__builtin_ctzll(bits)));
        }
    }
  }
}

template <int Dim>
bool PairRates<Dim>::strongSameMaterial(unsigned char flags_k, unsigned char flags_l,
                                        std::uint32_t k, std::uint32_t l) const {
  const auto& order = grid_->order();
  return (flags_k & flags_l & kStrength) && P_->mat[order[k]] == P_->mat[order[l]];
}

template <int Dim>
template <class SlotFlags>
void PairRates<Dim>::beginSolidStress(std::size_t n_slots, SlotFlags&& flags) {
  solid_.begin(
      n_slots, [&](std::size_t k) { return bool(flags(k) & kStrength); },
      std::size_t(stripeCount()));
}

template <int Dim>
template <class R>
batch::SlotRecords<R, Dim> PairRates<Dim>::records() {
  using Rec = batch::SlotRecords<R, Dim>;
  SlotSet<R>& set = slots<R>();
  const bool correct = num_.gradient_correction;
  batch::SlotRecords<R, Dim> S{};
  S.in = set.cols_in.data();
  S.n_slots = set.flags.size();
  S.out = set.cols_out.data();
  S.out_stride = Rec::outStride(correct);
  S.flags = set.flags.data();
  S.x = slot_x_.data()->data();
  return S;
}

template <int Dim>
template <class R>
void PairRates<Dim>::pairLoopBatched() {
  gatherSlots<R>();
  SlotSet<R>& set = slots<R>();
  const batch::SlotRecords<R, Dim> S = records<R>();
  const batch::BatchSettings settings{num_.density,
                                      num_.density_weighted_stress,
                                      geom_.axisymmetric(),
                                      num_.gradient_correction,
                                      conjugateSolid(),
                                      num_.av_alpha,
                                      num_.av_beta,
                                      num_.artificial_stress_n,
                                      1.0 / num_.h_over_dx,
                                      equations::wholeExponent(num_.artificial_stress_n),
                                      solidPairsTakeOtherKernel()};
  const KernelKind kernel = num_.kernel;
  const double support = num_.kernel == KernelKind::WendlandC2 ? WendlandC2<Dim>::kSupport
                                                               : CubicSpline<Dim>::kSupport;
  const std::size_t threads = std::size_t(std::max(1, omp_get_max_threads()));
  if (set.batches.size() < threads) set.batches.resize(threads);
  const unsigned char* flags = set.flags.data();
  // numerics.solid_gradient ≠ kernel: the strong pairs of one material go to SolidStress too, in
  // the scalar loop's order (pairLoop), and the batch leaves their stress out.
  const bool conj = conjugateSolid();
  if (conj) beginSolidStress(set.flags.size(), [&](std::size_t k) { return flags[k]; });
  // The support test in the vector units in 3D, where a slot meets ~18 candidates per
  // neighbour cell and 15 % of them interact: 1.31× faster vector steps (bench, 209 k particles,
  // one thread). In 2D it pays where the cells hold many slots: cells of 2 h_max hold ~7
  // particles at a uniform h, where the scalar test is faster (0.160 against 0.175 s/step at
  // 701 k), but ~27 on the paper's hulls once the charge's products have doubled their h, where
  // the vector test gives 6 % more steps per second than the scalar one (7.66–7.78 against 7.30,
  // single hull from 1.25 ms, one thread). The choice changes no pair and no order.
  constexpr double kVectorTestSlotsPerCell = 12.0;
  const bool vector_test = Dim == 3 || slots_per_cell_ >= kVectorTestSlotsPerCell;
  // The scalar loop's stripes and visiting order (pairLoop); each thread queues its stripe's
  // interacting pairs in that order and has them evaluated a batch at a time.
  pairs_ = overStripes([&](std::int64_t stripe) {
    batch::PairBatch<R, Dim>& B = set.batches[std::size_t(omp_get_thread_num())];
    B.n = 0;
    std::size_t local = 0;
    auto queue = [&](std::uint32_t k, std::uint32_t l, const Vec<Dim>& dx, double r2, double hij) {
      const bool strong = conj && strongSameMaterial(flags[k], flags[l], k, l);
      if (strong) solid_.addPair(std::size_t(stripe), k, l);
      if (flags[k] & flags[l] & kGhost) return;  // acts on no real particle
      const std::size_t p = B.n++;
      B.k[p] = k, B.l[p] = l;
      B.keep_stress[p] = strong ? R(0) : R(1);
      for (int a = 0; a < Dim; ++a) B.dx[a][p] = R(dx[a]);
      B.r2[p] = R(r2), B.h[p] = R(hij);
      ++local;
      if (B.full()) batch::evaluatePairBatch(S, settings, B, kernel);
    };
    if (vector_test)
      forEachPairInSupportVectorTest(stripe, support, queue);
    else
      forEachPairInSupport(stripe, support, queue);
    if (B.n > 0) batch::evaluatePairBatch(S, settings, B, kernel);
    return local;
  });
  if (conj) finishSolidStress<R>();
}

template <int Dim>
template <class R>
void PairRates<Dim>::finishSolidStress() {
  // The fits' nodes from the slots' values as the pair loop saw them (in R, as the pair sums):
  // the scalar loop's records or the batched loop's columns.
  SlotSet<R>& set = slots<R>();
  const auto& order = grid_->order();
  const bool batched = this->batched();
  using Rec = batch::SlotRecords<R, Dim>;
  const std::size_t ns = batched ? set.flags.size() : set.in.size();
  auto column = [&](int c, std::size_t k) { return double(set.cols_in[std::size_t(c) * ns + k]); };
  solid_.finish(
      [&](std::size_t k) {
        typename SolidStress<Dim>::Node node;
        node.x = slot_x_[k], node.h = slot_h_[k];
        node.mat = P_->mat[order[k]];
        if (batched) {
          for (int a = 0; a < Dim; ++a) node.v[a] = column(Rec::kV + a, k);
          node.V = column(Rec::kVol, k), node.rho = column(Rec::kRho, k);
          for (int a = 0; a < Dim; ++a)
            for (int b = 0; b < Dim; ++b) node.sigma(a, b) = column(Rec::kSigma + a * Dim + b, k);
        } else {
          const SlotIn<R>& s = set.in[k];
          node.v = s.v.template cast<double>();
          node.V = double(s.V), node.rho = double(s.rho);
          node.sigma = s.sigma.template cast<double>();
        }
        return node;
      },
      [&](std::size_t k) { return !(set.flags[k] & kGhost); }, solidKernel(num_));
}

template <int Dim>
template <class R>
void PairRates<Dim>::scatterRates(double revert_hdt) {
  // One pass over the slots: the rates of the real particles go back to particle order (ghost
  // slots are dropped), with what follows from them (the Jaumann rate, the strain rate and the
  // time-step bound), and for the corrector the way back from q* to qⁿ while the old rates are at
  // hand.
  const auto& order = grid_->order();
  const std::size_t n = P_->size(), nr = P_->n_real;
  const double alpha = num_.av_alpha, beta = num_.av_beta;
  const double hdt = revert_hdt;
  const SlotSet<R>& set = slots<R>();
  // The batched loop's sums, from its records (sph/pair_batch.hpp).
  using Rec = batch::SlotRecords<R, Dim>;
  const std::size_t out_stride = std::size_t(Rec::outStride(num_.gradient_correction));
  auto record = [&](std::size_t k) { return set.cols_out.data() + k * out_stride; };
  auto columnMat = [&](int c0, std::size_t k) {
    Mat<Dim> m;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) m(a, b) = double(record(k)[c0 + a * Dim + b]);
    return m;
  };
  auto outFromColumns = [&](std::size_t k) {
    const R* o = record(k);
    SlotOut<R> so;
    for (int a = 0; a < Dim; ++a) so.dv[a] = o[Rec::kDv + a];
    so.drho = o[Rec::kDrho], so.de = o[Rec::kDe], so.mu_max = o[Rec::kMu];
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) so.L(a, b) = o[Rec::kL + a * Dim + b];
    return so;
  };
  double dt_bound = std::numeric_limits<double>::infinity();
  double dt_row_sum = std::numeric_limits<double>::infinity(), dt_two_hop = dt_row_sum;
  const bool two_hop = conjugateSolid() && num_.solid_dt_bound == SolidDtBound::TwoHop;
  // Dynamic: a dormant particle costs a few loads, one in the active region a Jaumann rate and
  // more; they lie in blocks (cell order), which static blocks would hand to one thread.
  // Monaghan (1992) signal-speed condition with the viscous term (μ_max: the largest viscous μ over
  // the neighbours), and the force condition for acceleration |a|. One expression for the full
  // pass and the dormant particles', so that both give the same bits.
  auto signalDt = [&](double h, double c, double mu_max) {
    return h / (c + 0.6 * (alpha * c + beta * mu_max));
  };
  auto forceDt = [](double h, double a, double dt_cv) {
    return a > 0.0 ? std::sqrt(h / a) : dt_cv * 1e3;
  };
#pragma omp parallel for schedule(dynamic, 4096) reduction(min : dt_bound, dt_row_sum, dt_two_hop)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = order[k];
    if (i >= nr) continue;
    // A slot outside the pair loop's reach (gatherSlots) has zero sums. If its particle was
    // dormant already, the rates below would come out as they are (zero) and revertToStart would
    // change nothing: only its time-step bound is taken, from the same expression.
    const bool needed = set.flags[k] & kNeeded;
    if (!needed && dormant_ && dormant_[i]) {
      const double h = P_->h[i], dt_cv = signalDt(h, P_->c[i], 0.0);
      dt_bound = std::min({dt_bound, dt_cv, forceDt(h, 0.0, dt_cv)});
      continue;
    }
    const SlotOut<R> so = !needed ? SlotOut<R>{} : batched() ? outFromColumns(k) : set.out[k];
    // Dormancy needs the last rates to be exact zeros too: then this step's predictor left the
    // particle at qⁿ, so the p, c and h it keeps while dormant are those of its state.
    const bool rested = dormant_ && !needed && zeroRates(i);
    Vec<Dim> o_dv = so.dv.template cast<double>();
    Mat<Dim> o_L = so.L.template cast<double>();
    double o_drho = so.drho, o_de = so.de;
    const double o_mu_max = so.mu_max;
    const Material& mat = mats_[P_->mat[i]];
    const bool strong = mat.hasStrength() && !P_->failed[i];
    if (conjugateSolid() && strong) {  // sph/solid_stress.hpp: L, ρ̇ and the stress force
      const auto& sr = solid_.rates(k);
      o_L = sr.L, o_drho += sr.drho;
      o_dv += sr.force, o_de += sr.power;
    } else if (strong && num_.gradient_correction) {
      // Normalised velocity gradient (Randles & Libersky 1996; Bonet & Lok 1999): L_i M_i⁻¹ with
      // M_i = −Σ_j (w_i/V_i) x_ij ⊗ ∇W_ij, so that a linear velocity field gives its exact
      // gradient also where the kernel support is cut by a free surface (M ≈ I inside). Where
      // the support is nearly empty (det M < 0.1: a fragment of a few particles) L stays raw.
      const Mat<Dim> M = batched() ? columnMat(Rec::kM_, k) : set.M[k].template cast<double>();
      if (M.determinant() >= 0.1) o_L = o_L * M.inverse();
    }
    // Jaumann rate from S* (the state the rates were evaluated at), before S goes back to Sⁿ.
    // r–z: the rings' rates from their pair sums with the hoop terms (sph/geometry.hpp), at the
    // state the rates were evaluated at.
    RingRates ring;
    if constexpr (Dim == 2) {
      if (geom_.axisymmetric())
        ring = ringRates(P_->S[i], P_->rho[i], P_->v[i], P_->x[i][0], P_->h[i], P_->m[i], o_dv,
                         o_drho, o_de, geom_.axial_force, strong);
    }
    const Mat<Dim> dS = strong ? strength::jaumannRate<Dim>(mat.shear_modulus_pa, P_->S[i], o_L,
                                                            ring.strain_rate_out)
                               : Mat<Dim>::Zero();
    if (hdt > 0.0) integrator_->revertToStart(*P_, i, hdt);  // before the old rates go
    if constexpr (Dim == 2) {
      if (geom_.axisymmetric()) {
        P_->dv[i] = ring.dv;
        P_->drho[i] = ring.drho;
        P_->de[i] = ring.de;
      }
    }
    if (!geom_.axisymmetric()) {  // plane strain and 3D: exactly the pair sums
      const double m_pair = P_->m[i];
      P_->dv[i] = o_dv / m_pair;
      P_->drho[i] = o_drho;
      P_->de[i] = o_de / m_pair;
    }
    P_->dS[i] = dS;
    P_->strain_rate[i] =
        strong ? strength::equivalentStrainRate<Dim>(o_L, ring.strain_rate_out) : 0.0;
    const double h = P_->h[i];  // slot_h_[k] where gathered
    const double dt_cv = signalDt(h, P_->c[i], o_mu_max);
    dt_bound = std::min({dt_bound, dt_cv, forceDt(h, P_->dv[i].norm(), dt_cv)});
    if (conjugateSolid() && strong) {
      // The consistent gradient's operator is stiffer than the kernel's where the support is cut
      // (h Σ|g| 5.9 at a plate's surface, 2.2 inside, against the kernel form's 15/7): the
      // signal-speed bound scaled by kSolidStiffnessScale·(15/7)/(h Σ|g|) where that is below 1.
      const auto& sr = solid_.rates(k);
      const double ratio = kSolidStiffnessScale * kKernelStiffness / (h * sr.stiffness);
      if (!two_hop) {
        if (ratio < 1.0) dt_bound = std::min(dt_bound, dt_cv * ratio);
      } else {
        // Both bounds over the whole model, then the larger (Simulation::computeRates): the
        // two-hop bound is the better-founded one, but where its minimum is the shorter step
        // (the shocked shell under a charge, where the surface fits lean hard on the row below
        // it: h√τ up to 7.1 on the paper's single hull) the row-sum bound is what every run was
        // stable with before it. A particle-wise max would not do: the particle the two-hop
        // bound finds critical (a thin plate's inner row) is one the row sum leaves unbounded.
        dt_row_sum = std::min(dt_row_sum, dt_cv * std::min(ratio, 1.0));
        const double ratio_two_hop =
            sr.two_hop > 0.0 ? kTwoHopScale * kKernelStiffness / (h * std::sqrt(sr.two_hop)) : 1.0;
        dt_two_hop = std::min(dt_two_hop, dt_cv * std::min(ratio_two_hop, 1.0));
      }
    }
    if (dormant_) dormant_[i] = rested && zeroRates(i) && dormantAfterRates(i, mat);
  }
  dt_bound_ = dt_bound;  // this process's; Simulation reduces it
  dt_solid_row_sum_ = dt_row_sum, dt_solid_two_hop_ = dt_two_hop;
}

template class PairRates<1>;
template class PairRates<2>;
template class PairRates<3>;

}  // namespace undex
