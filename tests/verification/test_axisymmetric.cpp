// Axisymmetric (r–z) solver, sph/geometry.hpp: the hoop terms against exact rates of linear
// velocity fields (near the axis too), and conservation in a blast that is not symmetric in z.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "case/presets.hpp"
#include "sph/simulation.hpp"

using namespace undex;

namespace {

constexpr double kPi = std::numbers::pi;

Numerics axisymmetricNumerics(double dx) {
  Numerics num;
  num.geometry = GeometryKind::Axisymmetric;
  num.dx_m = dx;
  num.symmetry = {SymmetryPlane{0, 0.0, true}};  // the axis, as the case parser adds it
  num.skip_quiescent = false;
  return num;
}

// The density rates of one (very short) step of water at ρ0 (p = 0) moving with velocity field
// v(x), on the lattice ((i + ½) dx, (j + ½) dx) over |x|, |z| < 4 cm; `axisymmetric` keeps r > 0
// with the axis as a mirror, plane strain keeps the full square. Only particles at least 3 dx
// inside the outer surfaces (the kernel support, 2.6 dx, stays inside the water) are returned.
struct Rate {
  Vec2 x;
  double drho_over_rho;  // [1/s]
  double de_rho_over_p;  // de/dt · ρ/p [1/s] (−∇·v for a uniform pressure)
};
template <class Field>
std::vector<Rate> densityRates(bool axisymmetric, Field velocity, double compression = 0.0) {
  const double dx = 2e-3, extent = 0.04, margin = 3.0 * dx;
  InitialParticles<2> init;
  for (double x = (axisymmetric ? 0.5 * dx : -extent + 0.5 * dx); x < extent; x += dx)
    for (double z = -extent + 0.5 * dx; z < extent; z += dx) {
      init.x.push_back(Vec2(x, z));
      init.v.push_back(velocity(Vec2(x, z)));
      init.volume.push_back(dx * dx);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  // A uniform pressure (water compressed by `compression`) for the energy rate.
  if (compression > 0.0) init.rho.assign(init.x.size(), 1000.0 * (1.0 + compression));
  Numerics num;
  if (axisymmetric) num = axisymmetricNumerics(dx);
  num.dx_m = dx;
  num.skip_quiescent = false;
  num.max_steps = 1;
  num.cfl = 1e-3;  // a step so short that the rates are those of the initial state
  Simulation<2> sim({materialPreset("water")}, num, init);
  sim.advanceTo(1.0);
  const auto& P = sim.particles();
  std::vector<Rate> out;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (std::abs(P.x[i].x()) <= extent - margin && std::abs(P.x[i].y()) <= extent - margin)
      out.push_back(
          {P.x[i], P.drho[i] / P.rho[i], P.p[i] > 0.0 ? P.de[i] * P.rho[i] / P.p[i] : 0.0});
  return out;
}

// The lattice's gradient factor κ: the plane pair loop gives κ ∂v_x/∂x for a linear field
// (κ = 1 + 1.05e-2 at h = 1.3 dx: the lattice sum Σ V_j x_ij ∂W/∂x, Verification
// ElasticWaveSpeedAtHOverDx13IsLatticeGradientSumTimesCL). Measured here in plane strain, so
// the r–z tests below check the hoop terms themselves, free of it.
double latticeGradientFactor() {
  const double a = 10.0;
  const auto rates = densityRates(false, [&](const Vec2& x) { return Vec2(a * x.x(), 0.0); });
  return -rates.front().drho_over_rho / a;
}

// Largest |rate − expected| / |expected| over the particles.
double maxRelativeError(const std::vector<Rate>& rates, double expected, Vec2& worst) {
  double e_max = 0.0;
  for (const Rate& r : rates) {
    const double e = std::abs(r.drho_over_rho - expected) / std::abs(expected);
    if (e > e_max) e_max = e, worst = r.x;
  }
  return e_max;
}

}  // namespace

// Uniform radial expansion v_r = a r: dρ/dt = −ρ (∂v_r/∂r + v_r/r) = −ρ a (κ + 1) on the lattice,
// the hoop term v_r/r = a exact at every radius, the first ring at r = dx/2 included (its mirror
// ghosts across the axis carry v_r → −v_r, so the field stays linear through the axis and the
// pair loop's part is the plane one, κ a). A missing, doubled or mis-signed hoop term is off by
// 50 % or more, a ghost with the wrong velocity sign by several % at the first rings; 1e-6 is
// far above the round-off of these sums (~1e-13) and below any such error.
TEST(Axisymmetric, RadialExpansionDensityRateIncludesHoopTerm) {
  const double a = 10.0, kappa = latticeGradientFactor();
  const auto rates = densityRates(true, [&](const Vec2& x) { return Vec2(a * x.x(), 0.0); });
  Vec2 worst = Vec2::Zero();
  const double err = maxRelativeError(rates, -a * (kappa + 1.0), worst);
  std::printf("radial expansion: kappa = %.6f, %zu particles, max rel. error %.2e at r = %.4f m\n",
              kappa, rates.size(), err, worst.x());
  EXPECT_GT(rates.size(), 100u);
  EXPECT_NEAR(kappa, 1.0, 0.02);  // the lattice factor itself is the known one
  EXPECT_LT(err, 1e-6);
}

// Axial stretching v_z = b z: dρ/dt = −ρ κ b, no hoop term; near the axis the ghosts carry v_z
// unchanged. Same tolerance as above.
TEST(Axisymmetric, AxialStretchDensityRateHasNoHoopTerm) {
  const double b = 10.0, kappa = latticeGradientFactor();
  const auto rates = densityRates(true, [&](const Vec2& x) { return Vec2(0.0, b * x.y()); });
  Vec2 worst = Vec2::Zero();
  const double err = maxRelativeError(rates, -b * kappa, worst);
  std::printf("axial stretch: %zu particles, max rel. error %.2e at r = %.4f m\n", rates.size(),
              err, worst.x());
  EXPECT_GT(rates.size(), 100u);
  EXPECT_LT(err, 1e-6);
}

// A TNT sphere in water with a steel disk above it, detonated 3 mm above its centre: nothing is
// symmetric in z, so the rings' axial momentum has something to go wrong with, and the steel
// exercises the deviatoric hoop terms. Mass: each particle keeps its ring mass 2π r ρ0 A (laid out
// here independently of the solver). Energy Σ m(½v² + e): exact in continuous time (the
// compatible energy term, sph/geometry.hpp), so what remains is the predictor–corrector's time
// error; the plane-strain free field drifts 3e-5 … 7e-4 (Numerics::energy_drift_limit), and the
// issue's bound is 1e-3. Axial momentum Σ m v_z: exact but for the steel rings within 2h of the
// axis, which take the analytic axial force S_rz/(ρ r) (sph/geometry.hpp says why; fluid rings
// keep the compatible one there); their force's sum is off by the kernel's relative error
// (~2 %): measured 1.2e-4 of Σ m |v_z| (5.9e-5 while the fluid rings within 2h took the area form
// too, whose part partly cancelled the steel's; the fully compatible form gives 1.5e-15). Bound
// 2e-4; a missing or mis-signed axial hoop force is off by > 1e-2.
namespace {
struct BlastBalance {
  double mass, axial_momentum, energy_drift, kinetic_fraction, steel_stress_pa;
};
BlastBalance rzBlast(AxialForce form) {
  const Material tnt = materialPreset("tnt"), water = materialPreset("water"),
                 steel = materialPreset("steel");
  const double dx = 2.5e-3, R_charge = 0.02, R_water = 0.12;
  Numerics num = axisymmetricNumerics(dx);
  num.rz_axial_force = form;
  InitialParticles<2> init;
  for (double r = 0.5 * dx; r < R_water; r += dx)
    for (double z = -R_water + 0.5 * dx; z < R_water; z += dx) {
      const double d = std::hypot(r, z);
      if (d >= R_water) continue;
      const bool plate = z > 0.05 && z < 0.06 && r < 0.08;
      init.x.push_back(Vec2(r, z));
      init.v.push_back(Vec2::Zero());
      init.volume.push_back(dx * dx);
      const int mat = d < R_charge ? 0 : plate ? 2 : 1;
      init.mat.push_back(mat);
      init.body.push_back(mat);
    }
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(0.0, 0.003);
  const std::vector<Material> mats = {tnt, water, steel};
  Simulation<2> sim(mats, num, init, det);
  double m0 = 0.0;
  for (std::size_t k = 0; k < init.x.size(); ++k)
    m0 += 2.0 * kPi * init.x[k].x() * mats[init.mat[k]].density0_kg_m3 * init.volume[k];
  const double E0 = sim.energy().total();
  sim.advanceTo(30e-6);  // the shock has passed the plate (~4 cm) and is still in the water
  const auto& P = sim.particles();
  double pz_scale = 0.0, steel_S = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    pz_scale += P.m[i] * std::abs(P.v[i].y());
    if (P.mat[i] == 2) steel_S = std::max(steel_S, P.S[i].norm());
  }
  const double pz = sim.momentum().y() / pz_scale;
  const double drift = (sim.energy().total() - E0) / E0;
  const double dm = (sim.totalMass() - m0) / m0;
  std::printf(
      "r-z blast (%s axial force): %zu particles, %ld steps; mass %.2e, P_z/sum(m|v_z|) %.2e, "
      "energy drift %.2e, KE/E0 %.3f, max |S| in steel %.3g Pa\n",
      form == AxialForce::Compatible ? "compatible" : "area", P.n_real, sim.stepCount(), dm, pz,
      drift, sim.energy().kinetic_J / E0, steel_S);
  return {dm, pz, drift, sim.energy().kinetic_J / E0, steel_S};
}
}  // namespace

TEST(Axisymmetric, BlastConservesMassAxialMomentumEnergy) {
  const BlastBalance b = rzBlast(AxialForce::Compatible);
  EXPECT_LT(std::abs(b.mass), 1e-14);
  EXPECT_GT(b.kinetic_fraction, 0.05);  // the blast did move the water
  EXPECT_GT(b.steel_stress_pa, 1e7);    // and loaded the steel
  EXPECT_LT(std::abs(b.axial_momentum), 2e-4);
  EXPECT_LT(std::abs(b.energy_drift), 1e-3);
}

// The same blast with numerics.rz_axial_force = "area": every ring takes the area-mass axial
// force, so the axial momentum is no longer exact (each pair's (r_i − r_j) F_z stays unbalanced),
// but the energy term is still the one compatible with the force each ring gets, so the energy is
// as exact as above. Mass as above. Axial momentum: measured 3.1e-3 of Σ m|v_z| (the compatible
// form's 5.9e-5); bound 1e-2, about three times the measured value: a guard against the imbalance
// growing, not a check of the hoop force (the energy bound and the compatible test are those).
TEST(Axisymmetric, AreaAxialForceBlastConservesMassAndEnergy) {
  const BlastBalance b = rzBlast(AxialForce::AreaWeighted);
  EXPECT_LT(std::abs(b.mass), 1e-14);
  EXPECT_GT(b.kinetic_fraction, 0.05);
  EXPECT_GT(b.steel_stress_pa, 1e7);
  EXPECT_LT(std::abs(b.axial_momentum), 1e-2);
  EXPECT_LT(std::abs(b.energy_drift), 1e-3);
}

// Uniform radial expansion of water under a uniform pressure p (compressed by 1e-3, p ≈ 2.2 MPa):
// de/dt = −(p/ρ) ∇·v = −(p/ρ)(∂v_r/∂r + v_r/r). The pair work gives the first term as κ a; the
// hoop energy term is the compatible one (the particle's share of its pairs' ring energy defect,
// sph/geometry.hpp), which rests on the lattice sum Σ_j (r_i − r_j) V_j ∂W/∂r = −κ as well: so
// 2κ a in the interior. Within 2h of the axis that sum is not κ (the ghosts across the axis):
// this test measures by how much.
TEST(Axisymmetric, RadialExpansionEnergyRateIncludesHoopWork) {
  const double a = 10.0, kappa = latticeGradientFactor();
  const auto rates = densityRates(
      true, [&](const Vec2& x) { return Vec2(a * x.x(), 0.0); }, 1e-3);
  const double h = 1.3 * 2e-3;
  double worst_far = 0.0, worst_near = 0.0;
  for (const Rate& r : rates) {
    const double e = std::abs(-r.de_rho_over_p / a / (2.0 * kappa) - 1.0);
    (r.x.x() < 2.0 * h ? worst_near : worst_far) =
        std::max(r.x.x() < 2.0 * h ? worst_near : worst_far, e);
  }
  std::printf(
      "energy rate, uniform p, v_r = a r: max rel. error %.2e beyond 2h of the axis, %.2e within\n",
      worst_far, worst_near);
  // Beyond 2h: 2.1e-4 measured (the tiny step's motion and the outer rings' lattice sums); 1e-3
  // fails for a missing (50 %), doubled or analytic-instead-of-compatible (κ − 1 = 0.5 %) term.
  EXPECT_LT(worst_far, 1e-3);
  // Within 2h of the axis the hoop work of a ring is off by up to 8.2 % (measured; the total
  // energy stays exact, the error moves heat between the first rings and their neighbours). A
  // known local error of the compatible form, bounded here so that it cannot grow unseen; making
  // it analytic there lost 18 % of a Taylor bar's energy (geometry.hpp).
  EXPECT_LT(worst_near, 0.10);
}

// Shear stress S_rz = c r in steel at rest: dv_z/dt = (∂S_rz/∂r + S_rz/r)/ρ = 2c/ρ exactly. The
// pair loop gives κ c/ρ for the first term; the hoop term is the compatible share beyond 2h of the
// axis (→ κ c/ρ, the same lattice sum) and the analytic S_rz/(ρ r) = c/ρ within 2h (geometry.hpp):
// so (κ + κ) c/ρ and (κ + 1) c/ρ. Artificial stress off (a pure shear has a tensile principal
// stress), the stress small enough to stay elastic.
TEST(Axisymmetric, ShearStressGivesAxialHoopForce) {
  const double dx = 2e-3, extent = 0.04, margin = 3.0 * dx, c = 1e9;  // S_rz ≤ 40 MPa
  Material steel = materialPreset("steel");
  steel.artificial_stress = false;
  InitialParticles<2> init;
  for (double x = 0.5 * dx; x < extent; x += dx)
    for (double z = -extent + 0.5 * dx; z < extent; z += dx) {
      init.x.push_back(Vec2(x, z));
      init.volume.push_back(dx * dx);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  Numerics num = axisymmetricNumerics(dx);
  num.max_steps = 1;
  num.cfl = 1e-3;
  Simulation<2> sim({steel}, num, init);
  auto& M = sim.mutableParticles();
  for (std::size_t i = 0; i < M.n_real; ++i) {
    M.S[i].setZero();
    M.S[i](0, 1) = M.S[i](1, 0) = c * M.x[i].x();
  }
  sim.advanceTo(1.0);
  const double kappa = latticeGradientFactor(), h = 1.3 * dx;
  const auto& P = sim.particles();
  double worst_far = 0.0, worst_near = 0.0;
  std::size_t n_near = 0, n_far = 0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (P.x[i].x() > extent - margin || std::abs(P.x[i].y()) > extent - margin) continue;
    const bool near = P.x[i].x() < 2.0 * h;
    const double expected = (kappa + (near ? 1.0 : kappa)) * c / P.rho[i];
    const double e = std::abs(P.dv[i].y() / expected - 1.0);
    (near ? worst_near : worst_far) = std::max(near ? worst_near : worst_far, e);
    ++(near ? n_near : n_far);
  }
  std::printf(
      "axial hoop force, S_rz = c r: max rel. error %.2e beyond 2h (%zu), %.2e within (%zu)\n",
      worst_far, n_far, worst_near, n_near);
  EXPECT_GT(n_near, 10u);
  EXPECT_GT(n_far, 100u);
  // Both linear-field sums on a full lattice (the ghosts carry S_rz → −S_rz, keeping c r linear
  // through the axis): exact to the tiny step's motion. 1e-3 fails for a missing or doubled hoop
  // force (50 %) and for the compatible share near the axis (measured with it there: 27 %).
  EXPECT_LT(worst_far, 1e-3);
  EXPECT_LT(worst_near, 1e-3);
}

// Internal energy does not depend on the frame: water moving as a whole along the axis at V heats
// exactly as water at rest. The configuration breaks the lattice's symmetries (positions jittered
// by up to ±0.2 dx, a pressure that varies along z, 0.5–4.9 MPa), so that each pair's part of the
// rings' axial momentum that the area-mass force does not conserve, (r_i − r_j) F_z, is far from
// zero near the axis. A ring that takes that non-conserving force and still keeps the energy exact
// turns the missing momentum's energy, V (r_i − r_j) F_z, into heat; the fluid rings within 2h of
// the axis did so until they took the compatible axial force (only a ring with shear strength,
// whose S_rz needs the analytic hoop force, keeps the area form: sph/geometry.hpp). In the 51.2 kg
// sphere at dx 2.5 mm that heat had cooled products on the axis below e = 0 and heated the water
// at the bubble's tip on the axis to 3.4 MJ/kg by 0.45 ms. Compared: each ring's de/dt at
// V = 200 m/s against at rest, relative to (p/ρ)(V/h), the heating rate of a velocity jump V
// across one smoothing length. Measured: 9.9e-17 within 2h of the axis (93 rings) and 5.2e-17
// beyond; with the area form within 2h (the old rule) 2.3e-1 there. Bound 1e-9: far above the
// round-off of sums over ~20 neighbours, far below the old error.
TEST(Axisymmetric, FluidRingsHeatTheSameInAMovingFrame) {
  const double dx = 2e-3, extent = 0.04, margin = 3.0 * dx, h = 1.3 * dx;
  auto rates = [&](double V) {
    InitialParticles<2> init;
    std::mt19937 rng(12345);  // the same jitter in both runs
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    for (double x = 0.5 * dx; x < extent; x += dx)
      for (double z = -extent + 0.5 * dx; z < extent; z += dx) {
        const double jx = jitter(rng), jz = jitter(rng);
        init.x.push_back(Vec2(std::max(x + jx, 0.1 * dx), z + jz));
        init.v.push_back(Vec2(0.0, V));
        init.volume.push_back(dx * dx);
        init.rho.push_back(1000.0 * (1.0 + 1e-3 * (1.0 + 0.8 * std::sin(60.0 * z))));
        init.mat.push_back(0);
        init.body.push_back(0);
      }
    Numerics num = axisymmetricNumerics(dx);
    num.max_steps = 1;
    num.cfl = 1e-3;
    Simulation<2> sim({materialPreset("water")}, num, init);
    sim.advanceTo(1.0);
    return sim.particles();
  };
  const auto rest = rates(0.0);
  const double V = 200.0;
  const auto moving = rates(V);
  ASSERT_EQ(rest.n_real, moving.n_real);
  std::vector<std::size_t> moving_index(moving.n_real);  // the same particle in both runs (ids)
  for (std::size_t j = 0; j < moving.n_real; ++j) moving_index[moving.id[j]] = j;
  double worst_near = 0.0, worst_far = 0.0;
  std::size_t near = 0;
  for (std::size_t i = 0; i < rest.n_real; ++i) {
    const std::size_t j = moving_index[rest.id[i]];
    // away from the water's outer surfaces
    if (rest.x[i].x() > extent - margin || std::abs(rest.x[i].y()) > extent - margin) continue;
    const double scale = std::abs(rest.p[i]) / rest.rho[i] * V / h;
    const double err = std::abs(moving.de[j] - rest.de[i]) / scale;
    if (rest.x[i].x() < 2.0 * h) {
      worst_near = std::max(worst_near, err);
      ++near;
    } else {
      worst_far = std::max(worst_far, err);
    }
  }
  std::printf("frame dependence of de/dt: %.2e within 2h of the axis (%zu rings), %.2e beyond\n",
              worst_near, near, worst_far);
  EXPECT_GT(near, 50u);
  EXPECT_LT(worst_near, 1e-9);
  EXPECT_LT(worst_far, 1e-9);
}
