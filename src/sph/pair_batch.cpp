// The batched pair loop; see pair_batch.hpp. Compiled with -ffp-contract=off (src/CMakeLists.txt):
// a fused multiply–add rounds once where the scalar loop rounds twice.
#include "sph/pair_batch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include "sph/equations.hpp"
#include "sph/kernel.hpp"
#include "sph/pair_math.hpp"

namespace undex::batch {
namespace {

constexpr unsigned char kStrength = 1;  // as in pair_rates.cpp
constexpr unsigned char kArtStress = 2;
constexpr unsigned char kIsotropic = 16;

// σ̃_i ∇W: the pair's stress on i's side, Hu & Adams's average or i's own.
template <bool DensityWeighted, class M, class V, class R>
[[gnu::always_inline]] inline V pairStressGrad(const M& si, const M& sj, R rhoi, R rhoj,
                                               const V& gradW) {
  if constexpr (DensityWeighted)
    return equations::densityWeightedStress(si, sj, rhoi, rhoj) * gradW;
  else
    return si * gradW;
}

// The kernel of a batch: Kernel for every pair, or, as StrongPairsOther<Kernel>, Kernel but for
// the pairs with keep_stress = 0, which take the other one (BatchSettings::
// other_kernel_for_strong). A type, not a flag tested per pair, so that the batches of the
// default settings compile to the one-kernel loop.
template <class Kernel>
struct StrongPairsOther {};
template <class Kernel>
struct BatchKernel {
  static constexpr bool kMixed = false;
  using Base = Kernel;
  using Other = Kernel;
};
template <class Kernel>
struct BatchKernel<StrongPairsOther<Kernel>> {
  static constexpr bool kMixed = true;
  using Base = Kernel;
  using Other = typename OtherKernel<Kernel>::type;
};

// The artificial-stress weight fⁿ of each queued pair, f = W(r)/W(Δp)
// (equations::artificialStressFactor): the whole powers by squaring over the batch, squaring by
// squaring, so that each step vectorises.
template <class Kernel, class R, int Dim>
[[gnu::always_inline]] inline void computeArtificialStressWeights(const BatchSettings& set,
                                                                  PairBatch<R, Dim>& B) {
  const std::size_t n = B.n;
  const R an = R(set.art_n), inv_hdx = R(set.inv_h_over_dx);
  using Base = typename BatchKernel<Kernel>::Base;
  using Other = typename BatchKernel<Kernel>::Other;
#pragma omp simd
  for (std::size_t p = 0; p < n; ++p) {
    const R r = std::sqrt(B.r2[p]), h = B.h[p];
    const R f = Base::template value<R>(r, h) / Base::template value<R>(h * inv_hdx, h);
    if constexpr (BatchKernel<Kernel>::kMixed) {
      const R g = Other::template value<R>(r, h) / Other::template value<R>(h * inv_hdx, h);
      B.fn[p] = B.keep_stress[p] == R(0) ? g : f;
    } else {
      B.fn[p] = f;
    }
  }
  if (set.art_whole_n > 0) {
    // wholePower(x, n): result = x^(bits so far), base = x^(2^bit).
    R base[PairBatch<R, Dim>::kCapacity];
    bool first = true;
    for (std::size_t p = 0; p < n; ++p) base[p] = B.fn[p];
    for (int e = set.art_whole_n; e > 0; e >>= 1) {
      if (e & 1) {
        if (first) {
#pragma omp simd
          for (std::size_t p = 0; p < n; ++p) B.fn[p] = base[p];
        } else {
#pragma omp simd
          for (std::size_t p = 0; p < n; ++p) B.fn[p] = B.fn[p] * base[p];
        }
        first = false;
      }
      if (e > 1) {
#pragma omp simd
        for (std::size_t p = 0; p < n; ++p) base[p] = base[p] * base[p];
      }
    }
  } else {
    for (std::size_t p = 0; p < n; ++p) B.fn[p] = R(std::pow(B.fn[p], an));
  }
}

// Step 1 for pairs [0, n): what the scalar loop's `interact` computes, lane by lane.
// Isotropic: every particle of the batch has σ = −p I exactly and no artificial stress (water,
// detonation products, steel before it is stressed), so σ∇W is the scalar σ_00 times ∇W: one
// stress value gathered per particle instead of 2 Dim², and no matrix products. The bits are the
// general form's: there each component of σ∇W is σ_aa ∇W_a plus products with the exact zeros
// off the diagonal, and x + (±0) = x for x ≠ 0 (σ_aa is never −0: it is 0 − p).
template <class Kernel, bool Axisymmetric, bool DensityWeighted, bool Isotropic, class R, int Dim>
[[gnu::always_inline]] inline void computePairs(const SlotRecords<R, Dim>& S,
                                                const BatchSettings& set, PairBatch<R, Dim>& B) {
  using V = PlainVec<R, Dim>;
  using M = PlainMat<R, Dim>;
  using Rec = SlotRecords<R, Dim>;
  constexpr bool kRz = Dim == 2 && Axisymmetric;
  // Hu & Adams's one pair stress (σ̃∇W on both sides); r–z builds the force from each particle's
  // own stress instead (equations::pairForceParts).
  constexpr bool kPairStress = DensityWeighted && !kRz;
  // Locals, not members read through S and B each pair: the compiler cannot tell that the
  // results stored into B leave S's pointers and B's count alone.
  const std::size_t n = B.n;
  const R* const in = S.in;
  const std::size_t ns = S.n_slots;
  const double* const xs = S.x;
  const R alpha = R(set.av_alpha), beta = R(set.av_beta);
  const DensityForm form = set.density;
  // A batch without artificial stress (fluid pairs) leaves fⁿ at zero: its particles' R are
  // zero, so σ + fⁿR is σ either way, and the two kernel values per pair are saved.
  bool any_art = false;
  if constexpr (!Isotropic)
    for (std::size_t p = 0; p < n; ++p)
      any_art |= ((S.flags[B.k[p]] | S.flags[B.l[p]]) & kArtStress);
  if (!any_art) {
    std::fill_n(B.fn, n, R(0));
  } else {
    computeArtificialStressWeights<Kernel>(set, B);
  }
  // ivdep, not `omp simd`: the pairs are independent (each writes its own results), and under
  // `omp simd` the compiler keeps the pair's local vectors and matrices as per-lane arrays in
  // memory, which it then cannot vectorise (GCC 12: "not suitable for scatter store"); plain
  // auto-vectorisation scalarises them first.
#pragma GCC ivdep
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t k = B.k[p], l = B.l[p];
    V dx;
    for (int a = 0; a < Dim; ++a) dx[a] = B.dx[a][p];
    const R r2 = B.r2[p], hij = B.h[p];
    const R r = std::sqrt(r2);
    R dW = BatchKernel<Kernel>::Base::template derivative<R>(r, hij);
    if constexpr (BatchKernel<Kernel>::kMixed)
      if (B.keep_stress[p] == R(0)) dW = BatchKernel<Kernel>::Other::template derivative<R>(r, hij);
    const V gradW = (dW / r) * dx;
    // Slot k's and l's values of input column c (columns, not records: GCC 12 vectorises the
    // gathers of columns, not those of records with a stride of 14).
    auto A = [&](int c) { return in[std::size_t(c) * ns + k]; };
    auto Bq = [&](int c) { return in[std::size_t(c) * ns + l]; };
    V vi, vj;
    for (int a = 0; a < Dim; ++a) vi[a] = A(Rec::kV + a), vj[a] = Bq(Rec::kV + a);
    const V vij = vi - vj;
    const R vdot = vij.dot(gradW);
    const R mi = A(Rec::kM), mj = Bq(Rec::kM), rhoi = A(Rec::kRho), rhoj = Bq(Rec::kRho);
    const R Vi = A(Rec::kVol), Vj = Bq(Rec::kVol);
    const auto cont = equations::continuity(form, mi, mj, rhoi, rhoj, Vi, Vj, vdot);
    const auto visc = equations::viscousPressure<R>(dx, vij, r2, hij, A(Rec::kC), Bq(Rec::kC), rhoi,
                                                    rhoj, alpha, beta);
    const R q = visc.q;
    // Each particle's stress with its artificial stress, σ + fⁿR. Added for every pair: R is zero
    // for a particle without one, and a pair of two such adds exactly zero (the scalar loop adds
    // it only where either has one; the one difference, −0 + 0 = +0, is a zero's sign). No branch
    // and no copy of a local matrix: either keeps the loop out of the vector units (the compiler
    // keeps a vector loop's local aggregates as per-lane arrays, and copies between them do not
    // vectorise).
    // Hu & Adams: one stress and one weight for the pair.
    const R wi = DensityWeighted ? equations::densityWeightedWeight(Vi, Vj) : cont.w_i;
    const R wj = DensityWeighted ? wi : cont.w_j;
    // r–z: each particle's own stress ∇W (the force's parts, equations::pairForceParts); else
    // the pair's stress ∇W on each side.
    V si_g, sj_g;
    // A strong pair under a conjugate solid gradient: no stress but the artificial stress, as
    // the scalar loop's zeroed σ (0·σ is ±0, and ±0 + fⁿR is fⁿR but for a zero's sign).
    const R keep = B.keep_stress[p];
    if constexpr (Isotropic) {
      const R pi_own = keep * A(Rec::kSigma), pj_own = keep * Bq(Rec::kSigma);  // σ_00 = −p
      if constexpr (kPairStress) {  // equations::densityWeightedStress, one element
        const R inv = R(1) / (rhoi + rhoj);
        si_g = ((rhoj * inv) * pi_own + (rhoi * inv) * pj_own) * gradW;
        sj_g = si_g;  // the pair's one stress (the sum in the other order has the same bits)
      } else {
        si_g = pi_own * gradW;
        sj_g = pj_own * gradW;
      }
    } else {
      const R fn = B.fn[p];
      M sia, sja, aia, aja;
      for (int a = 0; a < Dim * Dim; ++a) {
        sia.a[a] = keep * A(Rec::kSigma + a), sja.a[a] = keep * Bq(Rec::kSigma + a);
        aia.a[a] = A(Rec::kArt + a), aja.a[a] = Bq(Rec::kArt + a);
      }
      const M si_own = sia + fn * aia;
      const M sj_own = sja + fn * aja;
      si_g = pairStressGrad<kPairStress>(si_own, sj_own, rhoi, rhoj, gradW);
      // Hu & Adams: the pair's one stress, the same bits in either order (a + b = b + a).
      sj_g = kPairStress ? si_g : pairStressGrad<false>(sj_own, si_own, rhoj, rhoi, gradW);
    }
    const R vv = Vi * Vj;
    const R visc_w = equations::viscousWorkHalf(vv, q, vdot);
    for (int a = 0; a < Dim; ++a) B.gradW[a][p] = gradW[a], B.vij[a][p] = vij[a];
    B.drho_i[p] = cont.drho_i, B.drho_j[p] = cont.drho_j;
    B.mu[p] = visc.mu;
    B.a_i[p] = wi / Vi, B.a_j[p] = wj / Vj;
    if constexpr (kRz) {
      // The force from its parts and the rings' sums (pair_rates.cpp, the same operations):
      // r_i − r_j from the doubles, rounded to R once.
      const auto fp = equations::pairForceParts(si_g, sj_g, wi, wj, rhoi, rhoj, vv, q, gradW, vij,
                                                visc_w, DensityWeighted);
      const R ring_i = A(Rec::kRing), ring_j = Bq(Rec::kRing);
      const R r_i = std::abs(ring_i), r_j = std::abs(ring_j);
      R dr;
      if constexpr (std::is_same_v<R, double>)
        dr = r_i - r_j;  // the radii themselves: the same bits as from the positions
      else
        dr = R(std::abs(xs[std::size_t(k) * Dim]) - std::abs(xs[std::size_t(l) * Dim]));
      const R compatible_i = ring_i > R(0) ? R(1) : R(0);
      const R compatible_j = ring_j > R(0) ? R(1) : R(0);
      const auto rp =
          equations::ringPair(r_i, r_j, dr, fp.F, fp.F_i, fp.F_j, fp.F_v, vi, vj, fp.work_i,
                              fp.work_j, compatible_i, compatible_j, DensityWeighted);
      B.F[0][p] = fp.F[0], B.F[1][p] = rp.axial_i, B.Fz_j[p] = rp.axial_j;
      B.de_i[p] = rp.energy_i, B.de_j[p] = rp.energy_j;
    } else {
      const V F = equations::pairForce(wi, wj, si_g, sj_g, vv, q, gradW);
      for (int a = 0; a < Dim; ++a) B.F[a][p] = F[a];
      B.de_i[p] = equations::pairWork(wi, vij, si_g, visc_w);
      B.de_j[p] = equations::pairWork(wj, vij, sj_g, visc_w);
    }
  }
}

// Step 2: the sums, pair by pair in queue order (each slot's additions in the scalar loop's order).
// The queue holds a slot's pairs with one neighbour cell one after the other (PairRates visits
// slot k against the candidates l of a cell in turn), so slot k's own sums stay in registers over
// each run of pairs with the same k and go back to its record once: the same additions in the same
// order (no pair of a run writes to k's record from its l side, as l ≠ k), without the chain of
// store-to-load round trips through k's record that one pair after another would make.
template <class R, int Dim>
[[gnu::always_inline]] inline void addToSlots(const SlotRecords<R, Dim>& S,
                                              const BatchSettings& set, PairBatch<R, Dim>& B) {
  using Rec = SlotRecords<R, Dim>;
  const bool rz = Dim == 2 && set.axisymmetric, correct = set.gradient_correction;
  const bool conj = set.conjugate_solid;
  const std::size_t stride = std::size_t(S.out_stride), n = B.n;
  for (std::size_t p = 0; p < n;) {
    const std::uint32_t k = B.k[p];
    R* oi = S.out + k * stride;
    // Conjugate solid gradient: a strong particle's ρ̇ is SolidStress's (the scalar loop's
    // own_rho).
    const bool drho_k = !(conj && (S.flags[k] & kStrength));
    R dv_k[Dim];
    for (int a = 0; a < Dim; ++a) dv_k[a] = oi[Rec::kDv + a];
    R drho = oi[Rec::kDrho], de = oi[Rec::kDe], mu = oi[Rec::kMu];
    for (; p < n && B.k[p] == k; ++p) {
      const std::uint32_t l = B.l[p];
      R* oj = S.out + l * stride;
      if (drho_k) drho += B.drho_i[p];
      if (!(conj && (S.flags[l] & kStrength))) oj[Rec::kDrho] += B.drho_j[p];
      mu = std::max(mu, B.mu[p]);
      oj[Rec::kMu] = std::max(oj[Rec::kMu], B.mu[p]);
      for (int a = 0; a < Dim; ++a) {
        dv_k[a] += B.F[a][p];
        // r–z: j's axial sum is its own (equations::ringPair)
        oj[Rec::kDv + a] -= (rz && a == 1) ? B.Fz_j[p] : B.F[a][p];
      }
      de += B.de_i[p];
      oj[Rec::kDe] += B.de_j[p];
      if (!conj && ((S.flags[k] | S.flags[l]) & kStrength)) {  // L and M: in the record
        const R ai = B.a_i[p], aj = B.a_j[p];
        for (int a = 0; a < Dim; ++a)
          for (int b = 0; b < Dim; ++b) {
            const R vg = B.vij[a][p] * B.gradW[b][p];
            oi[Rec::kL + a * Dim + b] -= ai * vg;
            oj[Rec::kL + a * Dim + b] -= aj * vg;
          }
        if (correct)
          for (int a = 0; a < Dim; ++a)
            for (int b = 0; b < Dim; ++b) {
              const R xg = B.dx[a][p] * B.gradW[b][p];
              oi[Rec::kM_ + a * Dim + b] -= ai * xg;
              oj[Rec::kM_ + a * Dim + b] -= aj * xg;
            }
      }
    }
    for (int a = 0; a < Dim; ++a) oi[Rec::kDv + a] = dv_k[a];
    oi[Rec::kDrho] = drho, oi[Rec::kDe] = de, oi[Rec::kMu] = mu;
  }
  B.n = 0;
}

// Each pair form compiled for each instruction set as a function of its own (so that the
// vectoriser sees one loop per function; all forms in one function left some unvectorised).
// `flatten` inlines every call into it: left to its size limits GCC 12 kept the pair equations
// out of line in 21 of the 64 AVX-512 forms (among them r–z float32), and a call in the loop
// keeps it scalar (check with -fopt-info-vec: every form's pair loop reports "loop vectorized").
#define UNDEX_PAIR_BATCH_VARIANT(NAME, TARGET)                                              \
  template <class Kernel, bool Axisymmetric, bool DensityWeighted, bool Isotropic, class R, \
            int Dim>                                                                        \
  TARGET __attribute__((noinline, flatten)) void NAME(                                      \
      const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B) {       \
    computePairs<Kernel, Axisymmetric, DensityWeighted, Isotropic>(S, set, B);              \
  }
// Instruction-set extensions, not `arch=`: GCC inlines a function into one of another `arch`
// only if it is always_inline, and the pair equations are plain inline functions.
#define UNDEX_TARGET_V4 "avx512f,avx512vl,avx512bw,avx512dq,avx512cd,avx2,fma,bmi,bmi2,lzcnt,popcnt"
#define UNDEX_TARGET_V3 "avx2,fma,bmi,bmi2,lzcnt,popcnt,f16c,movbe"
UNDEX_PAIR_BATCH_VARIANT(computePairsV4, __attribute__((target(UNDEX_TARGET_V4))))
UNDEX_PAIR_BATCH_VARIANT(computePairsV3, __attribute__((target(UNDEX_TARGET_V3))))
UNDEX_PAIR_BATCH_VARIANT(computePairsBaseline, )
#undef UNDEX_PAIR_BATCH_VARIANT

enum class Isa { V4, V3, Baseline };
Isa detectIsa() {
  __builtin_cpu_init();
  const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                  __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") &&
                  __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("f16c") &&
                  __builtin_cpu_supports("movbe") && __builtin_cpu_supports("lzcnt");
  const bool v4 = v3 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                  __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
                  __builtin_cpu_supports("avx512cd");
  if (v4) return Isa::V4;
  if (v3) return Isa::V3;
  return Isa::Baseline;
}
const Isa kIsa = detectIsa();

template <class Kernel, bool Axisymmetric, bool DensityWeighted, bool Isotropic, class R, int Dim>
void computeOn(const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B) {
  switch (kIsa) {
    case Isa::V4:
      return computePairsV4<Kernel, Axisymmetric, DensityWeighted, Isotropic>(S, set, B);
    case Isa::V3:
      return computePairsV3<Kernel, Axisymmetric, DensityWeighted, Isotropic>(S, set, B);
    default:
      return computePairsBaseline<Kernel, Axisymmetric, DensityWeighted, Isotropic>(S, set, B);
  }
}

template <class Kernel, bool Isotropic, class R, int Dim>
void computeForm(const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B) {
  // The r–z ring sums and the pair-stress form compiled in or out (a plane-strain batch
  // computes no ring sums).
  const bool rz = Dim == 2 && set.axisymmetric, dw = set.density_weighted;
  if constexpr (BatchKernel<Kernel>::kMixed) {  // a conjugate solid gradient: never r–z
    if (dw)
      computeOn<Kernel, false, true, Isotropic>(S, set, B);
    else
      computeOn<Kernel, false, false, Isotropic>(S, set, B);
  } else if (rz && dw) {
    computeOn<Kernel, true, true, Isotropic>(S, set, B);
  } else if (rz) {
    computeOn<Kernel, true, false, Isotropic>(S, set, B);
  } else if (dw) {
    computeOn<Kernel, false, true, Isotropic>(S, set, B);
  } else {
    computeOn<Kernel, false, false, Isotropic>(S, set, B);
  }
}

template <class Kernel, class R, int Dim>
void computeBatch(const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B) {
  // The isotropic form where every particle of the batch is isotropic (most batches of a hull
  // scene: the water and the products), else the general one.
  unsigned char all = kIsotropic;
  for (std::size_t p = 0; p < B.n; ++p) all &= S.flags[B.k[p]] & S.flags[B.l[p]];
  // (Steel not yet stressed is isotropic and strong: its pairs take the other kernel too.)
  if (set.other_kernel_for_strong) {
    if (all)
      computeForm<StrongPairsOther<Kernel>, true>(S, set, B);
    else
      computeForm<StrongPairsOther<Kernel>, false>(S, set, B);
  } else if (all) {
    computeForm<Kernel, true>(S, set, B);
  } else {
    computeForm<Kernel, false>(S, set, B);
  }
}

template <class R, int Dim>
void evaluate(const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B,
              KernelKind kernel) {
  if (kernel == KernelKind::WendlandC2)
    computeBatch<WendlandC2<Dim>>(S, set, B);
  else
    computeBatch<CubicSpline<Dim>>(S, set, B);
  addToSlots(S, set, B);
}

// supportCandidates (pair_batch.hpp): the test over a run in the vector units (each component
// written out: GCC 12 does not vectorise the loop with an inner loop over them), a lane of all
// ones per candidate inside, then those lanes' bits OR-ed together (also in the vector units;
// GCC 12 vectorises neither a shift by the lane index in the first loop nor a packing of bytes).
constexpr std::array<std::uint64_t, kSupportRun> kLaneBit = [] {
  std::array<std::uint64_t, kSupportRun> bits{};
  for (int j = 0; j < kSupportRun; ++j) bits[std::size_t(j)] = std::uint64_t(1) << j;
  return bits;
}();
template <int Dim>
[[gnu::always_inline]] inline std::uint64_t supportRun(const double* xk, double hk, const double* x,
                                                       const double* h, int m, double support) {
  // The components are added in squaredNorm's order ((x² + y²) + z², checked against Eigen 3.4
  // here), but this code is compiled apart, for other instruction sets: the margin keeps the
  // test from resting on its rounding being the scalar test's to the last bit.
  constexpr double kMargin = 1.0 + 1e-12;
  const double x0 = xk[0], x1 = Dim > 1 ? xk[1] : 0.0, x2 = Dim > 2 ? xk[2] : 0.0;
  std::int64_t inside[kSupportRun];  // 64-bit lanes like the doubles' (a byte gives no vector type)
  // Whole blocks of kSupportPad candidates (the slot arrays run on past the last slot), the
  // bits past m dropped at the end: no remainder loop.
  const int mb = (m + kSupportPad - 1) / kSupportPad * kSupportPad;
#pragma omp simd
  for (int j = 0; j < mb; ++j) {
    const double* p = x + j * Dim;
    const double d0 = x0 - p[0];
    double r2 = d0 * d0;
    if constexpr (Dim > 1) {
      const double d1 = x1 - p[1];
      r2 += d1 * d1;
    }
    if constexpr (Dim > 2) {
      const double d2 = x2 - p[2];
      r2 += d2 * d2;
    }
    const double supp = support * (0.5 * (hk + h[j]));
    inside[j] = r2 < supp * supp * kMargin ? -1 : 0;
  }
  std::uint64_t mask = 0;
#pragma omp simd reduction(| : mask)
  for (int j = 0; j < mb; ++j) mask |= std::uint64_t(inside[j]) & kLaneBit[std::size_t(j)];
  return m == kSupportRun ? mask : mask & (kLaneBit[std::size_t(m)] - 1);  // the bits j < m
}
// Each of the slots [0, n) at x, h against the run: one call per cell pair, not per slot.
template <int Dim>
[[gnu::always_inline]] inline void supportCandidatesBody(const double* x, const double* h, int n,
                                                         const double* x_run, const double* h_run,
                                                         int m, double support,
                                                         std::uint64_t* masks) {
  for (int i = 0; i < n; ++i)
    masks[i] = supportRun<Dim>(x + i * Dim, h[i], x_run, h_run, m, support);
}
#define UNDEX_SUPPORT_VARIANT(NAME, TARGET)                                                   \
  template <int Dim>                                                                          \
  TARGET __attribute__((noinline)) void NAME(const double* x, const double* h, int n,         \
                                             const double* x_run, const double* h_run, int m, \
                                             double support, std::uint64_t* masks) {          \
    supportCandidatesBody<Dim>(x, h, n, x_run, h_run, m, support, masks);                     \
  }
UNDEX_SUPPORT_VARIANT(supportV4, __attribute__((target(UNDEX_TARGET_V4))))
UNDEX_SUPPORT_VARIANT(supportV3, __attribute__((target(UNDEX_TARGET_V3))))
UNDEX_SUPPORT_VARIANT(supportBaseline, )
#undef UNDEX_SUPPORT_VARIANT

}  // namespace

template <int Dim>
void supportCandidates(const double* x, const double* h, int n, const double* x_run,
                       const double* h_run, int m, double support, std::uint64_t* masks) {
  switch (kIsa) {
    case Isa::V4:
      return supportV4<Dim>(x, h, n, x_run, h_run, m, support, masks);
    case Isa::V3:
      return supportV3<Dim>(x, h, n, x_run, h_run, m, support, masks);
    default:
      return supportBaseline<Dim>(x, h, n, x_run, h_run, m, support, masks);
  }
}
#define UNDEX_SUPPORT_INSTANCE(DIM)                                                      \
  template void supportCandidates<DIM>(const double*, const double*, int, const double*, \
                                       const double*, int, double, std::uint64_t*);
UNDEX_SUPPORT_INSTANCE(1)
UNDEX_SUPPORT_INSTANCE(2)
UNDEX_SUPPORT_INSTANCE(3)
#undef UNDEX_SUPPORT_INSTANCE

#define UNDEX_PAIR_BATCH_TARGETS __attribute__((target_clones("avx512f", "avx2", "default")))

template <class R, int Dim>
void evaluatePairBatch(const SlotRecords<R, Dim>& S, const BatchSettings& set, PairBatch<R, Dim>& B,
                       KernelKind kernel) {
  evaluate(S, set, B, kernel);
}
template void evaluatePairBatch(const SlotRecords<double, 1>&, const BatchSettings&,
                                PairBatch<double, 1>&, KernelKind);
template void evaluatePairBatch(const SlotRecords<double, 2>&, const BatchSettings&,
                                PairBatch<double, 2>&, KernelKind);
template void evaluatePairBatch(const SlotRecords<float, 1>&, const BatchSettings&,
                                PairBatch<float, 1>&, KernelKind);
template void evaluatePairBatch(const SlotRecords<float, 2>&, const BatchSettings&,
                                PairBatch<float, 2>&, KernelKind);
template void evaluatePairBatch(const SlotRecords<double, 3>&, const BatchSettings&,
                                PairBatch<double, 3>&, KernelKind);
template void evaluatePairBatch(const SlotRecords<float, 3>&, const BatchSettings&,
                                PairBatch<float, 3>&, KernelKind);

UNDEX_PAIR_BATCH_TARGETS void multiplyAddChains(double* s32, long n) {
  double s[32];
  for (int j = 0; j < 32; ++j) s[j] = s32[j];
  for (long i = 0; i < n; ++i) {
#pragma omp simd
    for (int j = 0; j < 32; ++j) s[j] = s[j] * 0.999999999 + 1e-9;
  }
  for (int j = 0; j < 32; ++j) s32[j] = s[j];
}

const char* pairBatchInstructionSet() {
  return kIsa == Isa::V4 ? "AVX-512" : kIsa == Isa::V3 ? "AVX2+FMA" : "SSE2 baseline";
}

}  // namespace undex::batch
