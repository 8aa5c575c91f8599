// The geometry policy: what the model plane stands for. Everything the solver does differently in
// plane strain and in axisymmetric (r–z) geometry is here; the pair loop, the ghosts and the
// integrator are the same for both.
//
// Plane strain (the paper's): a particle is a prism of unit depth, m = ρ A per metre, and the
// out-of-plane strain rate is zero.
//
// Axisymmetric, x = r ≥ 0, y = z: a particle is a ring, m = 2π r ρ A (its true mass, kg). The
// formulation is the area-weighted r–z SPH of Petschek & Libersky (1993, J. Comput. Phys. 109,
// 76) as written for solids by Johnson, Stryk & Beissel (1996, Comput. Methods Appl. Mech. Eng.
// 139, 347) and in Spheral's SolidSPHHydroBaseRZ: the pair loop is the plane one, run with the
// area mass m/(2π r) = ρ A, so it yields the r–z divergences and gradients of the model plane;
// the hoop terms of the cylindrical equations are added per particle:
//   dρ/dt   += −ρ v_r / r               (continuity)
//   dv_r/dt += (S_rr − S_θθ) / (ρ r)    (radial momentum; the pressure parts cancel)
//   dv_z/dt += S_rz / (ρ r)             (axial momentum)
//   de/dt   += (S_θθ − p) v_r / (ρ r)   (σ_θθ ε̇_θθ / ρ)
// and the out-of-plane strain rate ε̇_θθ = v_r / r enters the Jaumann rate and the strain rate
// (S_θθ = −(S_rr + S_zz) stays exact: tr S = 0 is kept by the rate). The axis is a mirror plane
// (MirrorGhosts at x = 0). Near it 1/r is taken as 1/max(r, r_min) with r_min = h/4: lattice
// particles start at r ≥ dx/2 ≈ 0.38 h and never see the floor unless they crowd onto the axis
// (Spheral uses the same h/4 floor).
//
// Why this formulation: it keeps the plane pair loop, its high-density-ratio terms (Hu & Adams
// pair stress, Eq. 6 continuity) and its stability as they are, and the axis is an ordinary mirror.
// The axial force and the energy term are used in a compatible form that keeps the rings' energy
// exact and their axial momentum exact but for the rings with shear strength within 2h of the axis
// (ringRates); numerics.rz_axial_force = "area" gives every ring the near-axis (area-mass) axial
// force instead, the more accurate pulse on the axis at coarse dx at the price of exact axial
// momentum and of heat that depends on the frame (ringRates). The
// volume-weighted alternative (García-Senz et al. 2009, 2012, AxisSPH) conserves them exactly but
// needs kernel corrections at the axis.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

#include "case/scene.hpp"  // GeometryKind
#include "core/types.hpp"

namespace undex {

struct GeometryPolicy {
  GeometryKind kind = GeometryKind::PlaneStrain;
  AxialForce axial_force = AxialForce::Compatible;  // r–z rings beyond 2h of the axis

  bool axisymmetric() const { return kind == GeometryKind::Axisymmetric; }

  // Mass of a particle of density ρ [kg/m³] and area A [m²] in the model plane at radius r [m]:
  // kg per metre of depth in plane strain, the ring's kg in r–z.
  double massFromArea(double rho, double area_m2, double r_m) const {
    return axisymmetric() ? 2.0 * std::numbers::pi * std::abs(r_m) * rho * area_m2 : rho * area_m2;
  }
  // The mass the pair loop sees (per metre of depth of the model plane, ρ A): m itself in plane
  // strain, m/(2π |r|) in r–z (ghosts across the axis have r < 0).
  double pairMass(double m, double r_m) const {
    return axisymmetric() ? m / (2.0 * std::numbers::pi * std::abs(r_m)) : m;
  }
  // 1/r for the hoop terms, its magnitude floored at r = h/4 (see above). Signed: a particle that
  // strays to x < 0 is the mirror image of one at r = −x, and with 1/x every hoop term below is
  // that image's (v_x/x = v_r/r, S_xz/x = S_rz/r, the radial force flips with x).
  static double inverseRadius(double r_m, double h_m) {
    const double inv = 1.0 / std::max(std::abs(r_m), 0.25 * h_m);
    return r_m < 0.0 ? -inv : inv;
  }
};

// A ring's rates in r–z.
struct RingRates {
  Vec2 dv = Vec2::Zero();      // [m/s²]
  double drho = 0.0;           // [kg/m³/s]
  double de = 0.0;             // [J/kg/s]
  double strain_rate_out = 0;  // ε̇_θθ = v_r/r [1/s] (the out-of-plane strain rate)
};

// Whether a ring at radius r (x, signed) with smoothing length h takes the area-mass axial force
// with the analytic S_rz/(ρr) (ringRates): a ring that carries shear stress (`strong`: a solid not
// failed) within 2h of the axis, or every ring with AxialForce::AreaWeighted.
inline bool areaAxialForce(double r_m, double h_m, AxialForce form, bool strong) {
  return form == AxialForce::AreaWeighted || (strong && std::abs(r_m) < 2.0 * h_m);
}

// The rates of a ring (in-plane deviator S, S_θθ = −tr S, zero without strength; density ρ,
// velocity v at radius r (x, signed), smoothing length h, ring mass m) from its pair sums:
// `pair_force` = (Σ F_r, the axial sum), `pair_drho` = Σ dρ/dt, `pair_energy` the energy sum
// (equations::ringPair, per radian). The pair loop's radial force acts on the area mass
// m/(2π|r|) and gets the analytic hoop force; the axial force and the energy are the compatible
// ring sums,
//   m dv_z/dt = 2π Σ G                (→ the axial divergence plus S_rz/(ρ r) as h → 0)
//   m de/dt   = 2π Σ E − m v·dv_hoop  (→ the plane work plus (S_θθ − p) v_r/(ρ r))
// so that Σ m v_z and Σ m(½v² + e) over the rings change only by round-off, and a uniform axial
// translation changes neither. Within 2h of the axis (areaAxialForce: where the kernel support
// reaches the ghosts across it) the compatible axial force does not tend to its limit:
// Σ_j (r_i − |x_j|) V_j ∇W is not −e_r there (0.45 of S_rz/(ρ r) in the first ring on a
// lattice), and the first three rings of a Taylor bar kept straining plastically after it had
// stopped (mean εp 0.33 against 0.004 beside them). There a ring with shear strength takes the
// area-mass Σ F_z and the analytic S_rz/(ρ r); the energy term stays compatible with the force the
// particle gets, so the energy stays exact and the axial momentum is exact but for what those
// particles exchange (1.2e-4 of Σ m|v_z| in the blast test). The price is heat that depends on the
// frame: the energy of the axial momentum the area-mass force does not conserve, v_z (r_i − r_j)
// F_z per pair, becomes the ring's internal energy. A fluid ring has no S_rz to get wrong and
// keeps the compatible force on the axis too: with the area form there, the products on the axis
// of a 51.2 kg sphere (r–z, dx 2.5 mm) cooled below e = 0 and the water at the bubble's tip heated
// to 3.4 MJ/kg by 0.45 ms, and at dx 1.25 mm the run's time step collapsed (README, "Spherical
// free field"; test Axisymmetric.FluidRingsHeatTheSameInAMovingFrame).
inline RingRates ringRates(const Mat2& S, double rho, const Vec2& v, double r_m, double h_m,
                           double m_ring, const Vec2& pair_force, double pair_drho,
                           double pair_energy, AxialForce form, bool strong) {
  RingRates out;
  const bool area_axial = areaAxialForce(r_m, h_m, form, strong);
  const double inv_r = GeometryPolicy::inverseRadius(r_m, h_m);
  const double inv_rho = 1.0 / rho;
  const double two_pi_over_m = 2.0 * std::numbers::pi / m_ring;
  const double per_area_mass = two_pi_over_m * std::abs(r_m);  // 1 / (m/(2π|r|))
  const double vr_r = v[0] * inv_r;
  const double S_tt = -S.trace();
  out.strain_rate_out = vr_r;
  out.drho = pair_drho - rho * vr_r;
  // (S_rr − S_θθ)/(ρ r): the pressure parts cancel
  const double hoop_r = (S(0, 0) - S_tt) * inv_r * inv_rho;
  const double hoop_z = area_axial ? S(0, 1) * inv_r * inv_rho : 0.0;
  out.dv[0] = pair_force[0] * per_area_mass + hoop_r;
  out.dv[1] = area_axial ? pair_force[1] * per_area_mass + hoop_z : two_pi_over_m * pair_force[1];
  out.de = two_pi_over_m * pair_energy - (v[0] * hoop_r + v[1] * hoop_z);
  return out;
}

}  // namespace undex
