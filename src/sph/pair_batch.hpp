// The batched pair loop (numerics.pair_kernel = "vector"): the physics of a batch of pairs in the
// vector units, one pair per lane. PairRates walks the cell grid as the scalar loop does, tests
// the kernel support and queues each interacting pair (slots k, l, x_kl, r², h_kl) into a
// PairBatch; evaluatePairBatch then
//   1. computes every queued pair at once (a `#pragma omp simd` loop over the batch that calls the
//      same named pair equations as the scalar loop, sph/equations.hpp, on the plain vectors of
//      sph/pair_math.hpp) and stores each pair's contributions to both particles, and
//   2. adds them to the slots' sums in the order the pairs were queued (one scalar pass).
// Step 2 keeps every slot's sum in the scalar loop's order, and each lane does the scalar loop's
// operations in its order (no fused multiply–add: the batch is compiled with -ffp-contract=off),
// so the two loops give the same bits: on every machine, at any thread count, whatever vector
// width the CPU has.
//
// In 3D the traversal's support test is done here too, a cell pair at a time (supportCandidates,
// below; PairRates::forEachPairInSupportVectorTest), with the scalar test repeated on the pairs
// it keeps: the same pairs in the same order.
//
// Dispatch: each form of step 1 is compiled for AVX-512, AVX2 + FMA and the SSE2 baseline (GCC
// `target` attributes on functions of its own, the rest of the translation unit baseline), and
// the best the CPU runs is chosen once at start-up (__builtin_cpu_supports); the binary runs on
// any x86-64. The code shared with other translation units (Eigen, the equations' inline
// functions) is compiled for the baseline everywhere, so no copy of it needs a newer CPU.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "case/scene.hpp"

namespace undex::batch {

// The slots' working set: one column per input component (component c of slot k at
// in[c·n_slots + k]; columns because GCC 12 vectorises their gathers, not those of records), and
// one record of sums per slot (out + k·out_stride: the ordered adds of a pair then touch one or
// two cache lines per particle). Matrices row-major: (a, b) at offset a·Dim + b.
template <class R, int Dim>
struct SlotRecords {
  // The input columns: velocity, pair mass, density, volume (capped), signal speed, total stress,
  // artificial stress (zero where none).
  static constexpr int kV = 0, kM = Dim, kRho = Dim + 1, kVol = Dim + 2, kC = Dim + 3,
                       kSigma = Dim + 4, kArt = Dim + 4 + Dim * Dim;
  static constexpr int kInColumns = Dim + 4 + 2 * Dim * Dim;
  // r–z only, one more column: the ring's radius |x|, negated where it takes the area-mass axial
  // force (within 2h of the axis, or everywhere with rz_axial_force = "area"; equations::ringPair;
  // −0 on the axis itself).
  static constexpr int kRing = kInColumns;
  static constexpr int inColumns(bool axisymmetric) { return kInColumns + (axisymmetric ? 1 : 0); }
  // The sums: dv (times the pair mass), dρ/dt, de/dt (times the pair mass), max μ, L; then M
  // (gradient correction only). In r–z the axial dv and de hold the rings' sums instead
  // (equations::ringPair).
  static constexpr int kDv = 0, kDrho = Dim, kDe = Dim + 1, kMu = Dim + 2, kL = Dim + 3,
                       kM_ = Dim + 3 + Dim * Dim;
  static constexpr int outStride(bool correct) { return kM_ + (correct ? Dim * Dim : 0); }
  const R* in;
  std::size_t n_slots;
  R* out;
  int out_stride;
  // PairRates' kStrength | kArtStress | kGhost | kActive | kIsotropic
  const unsigned char* flags;
  const double* x;  // slot positions, Dim per slot (x_k at x[k·Dim]); r–z in float: |x_k| − |x_l|
};

struct BatchSettings {
  DensityForm density;
  bool density_weighted, axisymmetric, gradient_correction;
  // numerics.solid_gradient ≠ kernel: SolidStress has the strong particles' stress divergence,
  // density rate and velocity gradient (PairRates::pairLoop), so the batch leaves them out: a
  // pair with keep_stress = 0 uses no stress but its artificial stress, a strong slot takes no
  // dρ/dt, and no slot its L.
  bool conjugate_solid;
  double av_alpha, av_beta, art_n, inv_h_over_dx;
  int art_whole_n;  // equations::wholeExponent(art_n)
  // numerics.solid_kernel ≠ kernel (with conjugate_solid): the pairs with keep_stress = 0 take
  // the other kernel (OtherKernel, sph/kernel.hpp) for their ∇W and artificial stress weight.
  bool other_kernel_for_strong = false;
};

// Queued pairs and their per-pair results (sized once per thread; capacity kBatch).
template <class R, int Dim>
struct PairBatch {
  static constexpr std::size_t kCapacity = 256;
  std::size_t n = 0;
  std::uint32_t k[kCapacity], l[kCapacity];
  R dx[Dim][kCapacity], r2[kCapacity], h[kCapacity];
  // 0 for a pair of two strong particles of one material under a conjugate solid gradient
  // (their stress is SolidStress's; BatchSettings::conjugate_solid), else 1.
  R keep_stress[kCapacity];
  // Results of step 1.
  R F[Dim][kCapacity], drho_i[kCapacity], drho_j[kCapacity], de_i[kCapacity], de_j[kCapacity];
  R mu[kCapacity];
  R Fz_j[kCapacity];  // r–z: the axial sum of j (equations::ringPair; F[1] holds i's)
  R gradW[Dim][kCapacity], vij[Dim][kCapacity], a_i[kCapacity], a_j[kCapacity];
  R fn[kCapacity];  // artificial-stress weight
  bool full() const { return n == kCapacity; }
};

// Evaluates the batch's pairs and adds them to the slot sums (see above); empties the batch.
// Instantiated for R = double, float and Dim = 1, 2.
template <class R, int Dim>
void evaluatePairBatch(const SlotRecords<R, Dim>&, const BatchSettings&, PairBatch<R, Dim>&,
                       KernelKind);

// The support test of the slots of one cell against the run of candidates of another in the
// vector units: bit j of masks[i] is set where candidate j < m (position x_run[j·Dim …],
// smoothing length h_run[j]) may lie inside the support of the pair with slot i < n (x[i·Dim …],
// h[i]): r² < (support·h_kl)² with a margin of 1e-12, so that every pair the scalar test keeps
// has its bit; the caller repeats the exact test on the set bits, which keeps the scalar test's
// pairs and their order. m ≤ kSupportRun. Compiled for each instruction set, as
// evaluatePairBatch. Instantiated for Dim = 1, 2, 3.
constexpr int kSupportRun = 64;
// The candidates are tested in whole blocks of this many (the AVX-512 lanes): the arrays at x_run
// and h_run must hold m rounded up to a multiple of it (the values past m are read, not used).
constexpr int kSupportPad = 8;
template <int Dim>
void supportCandidates(const double* x, const double* h, int n, const double* x_run,
                       const double* h_run, int m, double support, std::uint64_t* masks);

// The bench's vector floor: `n` rounds of s[j] = s[j]·a + b over 32 independent chains, compiled
// like evaluatePairBatch (the same instruction set, no fused multiply–add): 64 flops a round.
void multiplyAddChains(double* s32, long n);

// Which code path evaluatePairBatch takes on this CPU: "AVX-512", "AVX2+FMA" or "SSE2 baseline"
// (for the bench's report).
const char* pairBatchInstructionSet();

}  // namespace undex::batch
