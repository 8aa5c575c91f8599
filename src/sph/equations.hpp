// The SPH pair equations, one named function each, in the pair loop's scalar type R (double, or
// float for numerics.pair_precision = float32) and any dimension. The pair loop
// (Simulation::pairLoop) only gathers the two particles' records, calls these in order and
// accumulates what they return, so a vector or 3D loop reuses the same physics. All inline: they
// sit in the innermost loop. Notation: particle i (slot A) and j (slot B), x_ij = x_i − x_j,
// v_ij = v_i − v_j, ∇W = ∇_i W(x_ij, h_ij), V = m/ρ.
#pragma once
#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "core/types.hpp"

#include "case/scene.hpp"

namespace undex::equations {

template <class R>
struct ContinuityPair {
  R drho_i, drho_j;  // contributions to dρ_i/dt and dρ_j/dt [kg/m³/s]
  // Own-stress weights of the momentum and energy pair consistent with this continuity form.
  R w_i, w_j;
};

// Continuity and the weights that make momentum and energy consistent with it:
//  - paper Eq. 6, dρ_i/dt = m_i Σ_j v_ij·∇W (own mass): w = V_i², V_j² (ρ_i = m_i Σ W, volume
//    element 1/Σ W: the variational pair of Saitoh & Makino 2013 / Hopkins 2013);
//  - paper Eq. 3, dρ_i/dt = ρ_i Σ_j V_j v_ij·∇W: w = V_i V_j (the symmetric volume form of Eq. 7);
//  - standard, dρ_i/dt = Σ_j m_j v_ij·∇W: w = m_i m_j/ρ_i², m_i m_j/ρ_j² (Monaghan 1992).
// `vdot` = v_ij·∇W.
template <class R>
inline ContinuityPair<R> continuity(DensityForm form, R m_i, R m_j, R rho_i, R rho_j, R V_i, R V_j,
                                    R vdot) {
  if (form == DensityForm::PaperOwnMass) return {m_i * vdot, m_j * vdot, V_i * V_i, V_j * V_j};
  if (form == DensityForm::PaperVolume)
    return {rho_i * V_j * vdot, rho_j * V_i * vdot, V_i * V_j, V_i * V_j};
  return {m_j * vdot, m_i * vdot, m_i * m_j / (rho_i * rho_i), m_i * m_j / (rho_j * rho_j)};
}

template <class R>
struct ViscousPressure {
  R q = R(0);   // viscous pressure [Pa]; 0 for separating pairs
  R mu = R(0);  // |μ_ij| [m/s] of an approaching pair (for the time-step bound), else 0
};

// Monaghan's artificial viscosity written as a viscous pressure, q_ij = ρ̄(−α c̄ μ + β μ²) with
// μ = h x_ij·v_ij / (r² + 0.01 h²) for approaching pairs (Monaghan 1992, Π_ij = q_ij/ρ̄²): it then
// enters the volume form of the paper's Eq. 7 exactly like p (V_i V_j q ≈ m_i m_j Π_ij), so it is
// dimensionally a pressure.
// Vec: an Eigen vector (scalar loop) or a PlainVec (batched loop, sph/pair_math.hpp).
template <class R, class Vec>
inline ViscousPressure<R> viscousPressure(const Vec& x_ij, const Vec& v_ij, R r2, R h_ij, R c_i,
                                          R c_j, R rho_i, R rho_j, R alpha, R beta) {
  ViscousPressure<R> out;
  const R xv = v_ij.dot(x_ij);
  if (xv < R(0)) {
    const R mu = h_ij * xv / (r2 + R(0.01) * h_ij * h_ij);
    const R cbar = R(0.5) * (c_i + c_j);
    const R rhobar = R(0.5) * (rho_i + rho_j);
    out.q = rhobar * (-alpha * cbar * mu + beta * mu * mu);
    out.mu = -mu;
  }
  return out;
}

// Artificial stress tensor of a particle (Monaghan 2000; Gray, Monaghan & Swift 2001): in the
// principal frame R'_a = −ε σ'_a where σ'_a > 0 (tension), else 0; rotated back. Zero in
// compression. 2D: the closed form of the principal stresses; 3D: Eigen's symmetric eigensolver.
template <int Dim>
inline Mat<Dim> artificialStress(const Mat<Dim>& sigma, double eps) {
  if constexpr (Dim == 1) {
    Mat<1> R;
    R(0, 0) = sigma(0, 0) > 0.0 ? -eps * sigma(0, 0) : 0.0;
    return R;
  } else if constexpr (Dim == 2) {
    const double sxx = sigma(0, 0), syy = sigma(1, 1), sxy = sigma(0, 1);
    const double mean = 0.5 * (sxx + syy);
    const double rad = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    const double s1 = mean + rad, s2 = mean - rad;
    if (s1 <= 0.0) return Mat<2>::Zero();
    const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    const double cs = std::cos(theta), sn = std::sin(theta);
    const double r1 = s1 > 0.0 ? -eps * s1 : 0.0, r2 = s2 > 0.0 ? -eps * s2 : 0.0;
    Mat<2> R;
    R(0, 0) = r1 * cs * cs + r2 * sn * sn;
    R(1, 1) = r1 * sn * sn + r2 * cs * cs;
    R(0, 1) = R(1, 0) = (r1 - r2) * cs * sn;
    return R;
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat<Dim>> es(sigma);
    const auto& s = es.eigenvalues();
    if (s.maxCoeff() <= 0.0) return Mat<Dim>::Zero();
    Vec<Dim> r;
    for (int a = 0; a < Dim; ++a) r[a] = s[a] > 0.0 ? -eps * s[a] : 0.0;
    return es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
  }
}

// Weight fⁿ of the artificial stress in a pair (Monaghan 2000): f = W(r, h)/W(Δp, h) with Δp =
// h/(h/dx) the initial spacing, so it is 1 at the lattice spacing and falls off with r.
// `w_r` = W(r, h), `w_dp` = W(Δp, h). A whole n (Monaghan's 4, any of 1 … 16) is taken by
// repeated squaring, which the batched loop vectorises and both loops then share bit for bit;
// any other n by pow.
inline int wholeExponent(double n) {  // n if it is a whole number in [1, 16], else 0
  return n >= 1.0 && n <= 16.0 && n == static_cast<double>(static_cast<int>(n))
             ? static_cast<int>(n)
             : 0;
}
template <class R>
inline R wholePower(R x, int n) {  // xⁿ, n ≥ 1, by squaring: n = 4 is (x²)²
  R result = R(1), base = x;
  bool first = true;
  for (int e = n; e > 0; e >>= 1) {
    if (e & 1) result = first ? base : result * base, first = false;
    if (e > 1) base = base * base;
  }
  return result;
}
template <class R>
inline R artificialStressFactor(R w_r, R w_dp, R n, int whole_n) {
  return whole_n > 0 ? wholePower(w_r / w_dp, whole_n) : R(std::pow(w_r / w_dp, n));
}

// Hu & Adams (2006) inter-particle stress σ̃_ij = (ρ_j σ_i + ρ_i σ_j)/(ρ_i + ρ_j): across a density
// jump the pair sees the contact stress, not the sum (what keeps a water–gas interface at density
// ratio 1000 stable). Used with the weight ½(V_i² + V_j²) on both sides.
template <class Mat, class R>
inline Mat densityWeightedStress(const Mat& sigma_i, const Mat& sigma_j, R rho_i, R rho_j) {
  const R inv = R(1) / (rho_i + rho_j);
  return (rho_j * inv) * sigma_i + (rho_i * inv) * sigma_j;
}
template <class R>
inline R densityWeightedWeight(R V_i, R V_j) {
  return R(0.5) * (V_i * V_i + V_j * V_j);
}

// Pair force of the paper's Eq. 7 multiplied by m_i, in the conservative volume form:
// F_ij = (w_i σ_i + w_j σ_j)∇W − V_i V_j q ∇W, added to m_i dv_i/dt and subtracted from
// m_j dv_j/dt (momentum exact to round-off). `sig_i_gradW` = σ_i ∇W, `vv` = V_i V_j.
template <class Vec, class R>
inline Vec pairForce(R w_i, R w_j, const Vec& sig_i_gradW, const Vec& sig_j_gradW, R vv, R q,
                     const Vec& gradW) {
  return w_i * sig_i_gradW + w_j * sig_j_gradW - (vv * q) * gradW;
}

// Work of the pair on particle i's internal energy, m_i de_i/dt += −w_i v_ij·σ_i∇W + ½ V_i V_j q
// v_ij·∇W (paper Eq. 8: the stress work of the stress the pair used on i's side, the viscous work
// shared evenly), so that Σ(½mv² + m e) is conserved exactly in continuous time. For particle j
// pass w_j and σ_j∇W (v_ij is the same: the signs cancel).
template <class Vec, class R>
inline R pairWork(R w, const Vec& v_ij, const Vec& sig_gradW, R viscous_work_half) {
  return -w * v_ij.dot(sig_gradW) + viscous_work_half;
}
template <class R>
inline R viscousWorkHalf(R vv, R q, R vdot) {
  return R(0.5) * vv * q * vdot;
}

// Velocity-gradient term of the pair for particle i: L_i −= (w_i/V_i) v_ij ⊗ ∇W, the gradient
// that matches the continuity equation (ė_i = σ_i:L_i/ρ_i). `vg` = v_ij ⊗ ∇W.
template <class Mat, class R>
inline void addVelocityGradient(Mat& L, R w_over_V, const Mat& vg) {
  L -= w_over_V * vg;
}

// Axisymmetric (r–z) pairs: the part of a pair's exchange that the rings do not conserve. The pair
// loop's force F acts between area masses (m_i dv_i/dt += F per unit ρA, paper Eq. 7), which the
// rings weigh with 2π r_i and 2π r_j; per radian the pair then changes the rings' axial momentum
// by (r_i − r_j) F_z and their energy by r_i (F·v_i + W_i) + r_j (W_j − F·v_j) (W the pair's
// work on each side, pairWork), both zero when r_i = r_j. ringPair (below) gives each particle
// back its share, which makes the rings' axial momentum and energy exact. The shares go
// by whose stress caused them: F = F_i + F_j + F_v (the parts from σ_i, σ_j and the viscous
// pressure), and with the works of each part (own stress: W_i = −F_i·v_ij on i alone; Hu & Adams:
// −½ F_i·v_ij on both) the σ_i part's defect is (r_i − r_j) F_i·v_j, or ½ (r_i − r_j) F_i·(v_i +
// v_j) — particle i's — and the viscous part's is shared evenly. (An even split of the whole
// defect hands a cold particle half of a hot neighbour's: a cold gas next to a Sedov blast went
// to e < 0 in one step.) As h → 0 each share tends to −V_i (σ_i e_r)·v_i, the analytic hoop
// terms. `dr` = r_i − r_j; for a ghost across the axis r_j = |x_j|: its real twin's pair with
// i's ghost gives the twin its share.
template <class R>
struct RingDefect {
  // per radian, each particle's share: axial momentum [N·m], energy [W·m]
  R axial_momentum_i, energy_i, axial_momentum_j, energy_j;
};
template <class R, class Vec>
inline RingDefect<R> ringPairDefect(R dr, const Vec& F_i, const Vec& F_j, const Vec& F_v,
                                    const Vec& v_i, const Vec& v_j, bool density_weighted) {
  const Vec v_sum = v_i + v_j;
  // Each side's part with half the viscous one: F_i + ½F_v.
  const Vec half_v = R(0.5) * F_v;
  const Vec Fh_i = F_i + half_v, Fh_j = F_j + half_v;
  R e_i, e_j;
  if (density_weighted) {  // ½ dr F_i·(v_i + v_j) + ¼ dr F_v·(v_i + v_j)
    e_i = (R(0.5) * dr) * Fh_i.dot(v_sum);
    e_j = (R(0.5) * dr) * Fh_j.dot(v_sum);
  } else {  // dr F_i·v_j + ¼ dr F_v·(v_i + v_j)
    const R viscous_quarter = R(0.25) * F_v.dot(v_sum);
    e_i = dr * (F_i.dot(v_j) + viscous_quarter);
    e_j = dr * (F_j.dot(v_i) + viscous_quarter);
  }
  return {dr * Fh_i[1], e_i, dr * Fh_j[1], e_j};
}

// r–z pairs: the pair force from its parts, which the rings' sums need apart (ringPairDefect):
// F_i = c_i σ_i∇W, F_j = c_j σ_j∇W with c = w (own stress) or, Hu & Adams, 2w ρ_other/(ρ_i + ρ_j)
// (then F_i + F_j = 2w σ̃_ij∇W, pairForce's stress part), F_v = −V_i V_j q ∇W and F their sum;
// and each side's pairWork from them: −v_ij·F_i (own stress) or −½ v_ij·(F_i + F_j) (Hu & Adams),
// plus the viscous half. The same pair as pairForce and pairWork, rounded in another order.
// `sig_i_gradW` = σ_i∇W (the particle's own stress with its artificial stress).
template <class Vec, class R>
struct PairForceParts {
  Vec F_i, F_j, F_v, F;
  R work_i, work_j;
};
template <class Vec, class R>
inline PairForceParts<Vec, R> pairForceParts(const Vec& sig_i_gradW, const Vec& sig_j_gradW, R w_i,
                                             R w_j, R rho_i, R rho_j, R vv, R q, const Vec& gradW,
                                             const Vec& v_ij, R viscous_work_half,
                                             bool density_weighted) {
  PairForceParts<Vec, R> out;
  if (density_weighted) {  // w_i = w_j
    const R two_w = R(2) * w_i / (rho_i + rho_j);
    out.F_i = (two_w * rho_j) * sig_i_gradW;
    out.F_j = (two_w * rho_i) * sig_j_gradW;
  } else {
    out.F_i = w_i * sig_i_gradW;
    out.F_j = w_j * sig_j_gradW;
  }
  const Vec F_stress = out.F_i + out.F_j;
  out.F_v = (-(vv * q)) * gradW;
  out.F = F_stress + out.F_v;
  if (density_weighted) {
    out.work_i = R(-0.5) * v_ij.dot(F_stress) + viscous_work_half;
    out.work_j = out.work_i;
  } else {
    out.work_i = -v_ij.dot(out.F_i) + viscous_work_half;
    out.work_j = -v_ij.dot(out.F_j) + viscous_work_half;
  }
  return out;
}

// What an r–z pair adds to the two rings' sums, per radian (sph/geometry.hpp, ringRates, turns the
// sums into rates). `r_i`, `r_j` = |x_i|, |x_j|, `dr` = r_i − r_j, F = F_i + F_j + F_v the pair
// force (its parts as for ringPairDefect), `work_i`, `work_j` the pairWork of each side. A ring
// with `compatible_*` = 1 (r ≥ 2h, unless numerics.rz_axial_force = "area") takes the compatible
// axial force
//   G = r_i F_z − i's defect (= r_j F_z + j's = r_j F_i,z + r_i F_j,z + ½(r_i + r_j) F_v,z),
// one value for both rings, so that their axial momentum is exact to round-off; any other ring
// takes the area-mass F_z and gets the analytic S_rz/(ρr) instead (ringRates). The energy sums
// are r W minus the ring's energy defect, and for a compatible ring plus v_z times its axial
// defect: the work of the compatible axial force beyond the area-mass one, which keeps the rings'
// energy exact (the hoop force's work v·dv_hoop is subtracted in ringRates). The axial sum of i
// is added to i's, that of j subtracted from j's (as F). `compatible_*` is 1 or 0 and selects by
// arithmetic (1·a + 0·b = a exactly for finite b), which keeps the batched loop in the vector units
// (a branch there would not be if-converted).
template <class R>
struct RingPair {
  R axial_i, axial_j;    // [N per radian] (r F) or, area-mass rings, [N/m] (F_z)
  R energy_i, energy_j;  // [W per radian]
};
template <class R, class Vec>
inline RingPair<R> ringPair(R r_i, R r_j, R dr, const Vec& F, const Vec& F_i, const Vec& F_j,
                            const Vec& F_v, const Vec& v_i, const Vec& v_j, R work_i, R work_j,
                            R compatible_i, R compatible_j, bool density_weighted) {
  const RingDefect<R> d = ringPairDefect(dr, F_i, F_j, F_v, v_i, v_j, density_weighted);
  const R G = r_i * F[1] - d.axial_momentum_i;  // one value for both rings: antisymmetric
  const R area_i = R(1) - compatible_i, area_j = R(1) - compatible_j;
  return {compatible_i * G + area_i * F[1], compatible_j * G + area_j * F[1],
          r_i * work_i - d.energy_i + compatible_i * (v_i[1] * d.axial_momentum_i),
          r_j * work_j - d.energy_j + compatible_j * (v_j[1] * d.axial_momentum_j)};
}

}  // namespace undex::equations
