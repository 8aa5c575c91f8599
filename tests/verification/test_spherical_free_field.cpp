// Spherical TNT charge in free-field water, axisymmetric (r–z) SPH against the converged 1D
// spherical Lagrangian solution (src/verification/spherical_charge.hpp) — the issue's
// verification 2. verification::freeFieldSphericalCharge runs cases/free_field_sphere_1kg.toml
// (1 kg TNT, R0 = 0.0527 m) trimmed to its 0.5 m probes: water to 0.65 m (the shock reaches it at
// ~0.31 ms, its echo the probes at ~0.41 ms, after the end time 0.34 ms; arrival at 0.5 m 0.223
// ms, p_peak/e 0.285 ms), one probe on the axis (0, −0.5) and one at the side (0.5, 0).
//
// Measured (this function, h/dx 1.3, 1 µs sampling; 1D: 133.0 MPa, t_a 0.2228 ms, θ 0.0621 ms):
//   dx [mm] R0/dx particles  probe  p_peak [MPa] (vs 1D)  t_a [ms] (vs 1D)  θ [ms] (vs 1D)
//   10       5.3    6632     axis    85.3 (−35.9 %)       0.2210 (−0.8 %)   0.0740 (+19 %)
//                            side    91.6 (−31.1 %)       0.2183 (−2.0 %)   0.0707 (+14 %)
//    5      10.5   26548     axis   102.6 (−22.8 %)       0.2221 (−0.3 %)   0.0621 (+0.1 %)
//                            side   105.4 (−20.8 %)       0.2204 (−1.1 %)   0.0656 (+5.7 %)
//   (2.5 mm and the 51.2 kg scene: README, "Spherical free field".)
// The peak converges from below, the error shrinking by ~0.63 per halving of dx: the SPH shock is
// smeared over ~3 h (at 5 mm ~10 µs of rise against a 62 µs decay) and the smeared front clips
// the peak, as the 1D Lagrangian reference's own N = 25 run (dr = 2.1 mm) is 9 % low. The issue's
// 5 % of the 1D peak takes R0/dx ≈ 78 (the 51.2 kg test below: dx = 2.5 mm; for 1 kg that is
// dx ≈ 0.7 mm, ~0.7 M rings, beyond a test's cost); this test checks what 5 mm reaches, with
// margins of a few % for the machine's round-off order and the sampling: peak 15–27 % below the
// reference (never above: an overshoot would be a new error), arrival within 2 % (the half-peak
// point of the smeared front; measured ≤ 1.1 %, one sample is 0.45 %), θ within 10 % (measured
// ≤ 5.7 %). Axis against side at the same r: peaks within 5 % (measured 2.6 %: the axis ring sees
// its mirror ghosts, the side the lattice), arrivals within 1.5 % (measured 0.8 %). A plane-strain
// run of the same disk (a line charge, decaying as r^(−1/2)) or an r–z formulation without the hoop
// terms fails these.
//
// DISABLED_Measure: the measurement driver behind the numbers (environment: UNDEX_FF_CASE case
// file, UNDEX_FF_DX [m], UNDEX_FF_END [s, 0: the case's], UNDEX_FF_RMAX [m], UNDEX_FF_WATER [m];
// run with --gtest_also_run_disabled_tests --gtest_filter='*Measure*').
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "analysis/free_field.hpp"
#include "case/case_file.hpp"
#include "sph/simulation.hpp"
#include "verification/problems.hpp"

using namespace undex;
using namespace undex::verification;

namespace {

double envOr(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::atof(v) : fallback;
}

void print(const SphericalFreeFieldResult& r) {
  std::printf("W = %.3f kg, R0 = %.4f m: %zu particles, %ld steps, %.1f s, energy drift %.2e%s\n",
              r.charge_mass_kg, r.charge_radius_m, r.run.particles, r.run.steps, r.run.wall_s,
              r.run.energy_drift, r.run.blew_up ? " BLEW UP" : "");
  std::printf(
      "probe r[m] | p_peak[MPa] 1D err | t_a[ms] 1D err | theta[ms] 1D err | Cole p err th | "
      "Zam p err\n");
  for (const SphericalFreeFieldProbe& q : r.probes)
    std::printf(
        "%s %.3f | %.2f %.1f %+.2f%% | %.4f %.4f %+.2f%% | %.4f %.4f %+.1f%% | %.1f %+.1f%% %.4f | "
        "%.1f %+.1f%%%s\n",
        q.name.c_str(), q.r_m, q.p_peak_pa * 1e-6, q.ref_p_peak_pa * 1e-6, 100 * q.peakError(),
        q.t_arrival_s * 1e3, q.ref_t_arrival_s * 1e3, 100 * q.arrivalError(), q.theta_s * 1e3,
        q.ref_theta_s * 1e3, 100 * q.thetaError(), q.cole_p_pa * 1e-6,
        100 * (q.p_peak_pa - q.cole_p_pa) / q.cole_p_pa, q.cole_theta_s * 1e3, q.zam_p_pa * 1e-6,
        100 * (q.p_peak_pa - q.zam_p_pa) / q.zam_p_pa, q.peak_passed ? "" : " (peak not passed)");
}

// The case's numerics (h/dx 1.3, as `undex run`), not the 1D problems' h/dx 2 of Method{}.
Method caseMethod() {
  Method m;
  m.name = "case";
  m.h_over_dx = 1.3;
  return m;
}

// What every r–z run of this file must show before its probes are compared: it ran to the end,
// its charge has the mass W [kg] to ±`mass_tol_kg`, energy is kept to 1e-3 (as the blasts'),
// and it has `probes` probes, each r_m from the charge and past its peak.
void expectFinishedRun(const SphericalFreeFieldResult& r, double mass_kg, double mass_tol_kg,
                       std::size_t probes, double r_m) {
  ASSERT_FALSE(r.run.blew_up);
  EXPECT_NEAR(r.charge_mass_kg, mass_kg, mass_tol_kg);
  EXPECT_LT(std::abs(r.run.energy_drift), 1e-3);
  ASSERT_EQ(r.probes.size(), probes);
  for (const SphericalFreeFieldProbe& q : r.probes) {
    SCOPED_TRACE(q.name);
    ASSERT_TRUE(q.peak_passed);
    EXPECT_NEAR(q.r_m, r_m, 1e-9);
  }
}

}  // namespace

TEST(SphericalFreeField, OneKilogramAt05mAxisymmetricMatches1DSpherical) {
  const SphericalFreeFieldResult r =
      freeFieldSphericalCharge(std::string(UNDEX_SOURCE_DIR) + "/cases/free_field_sphere_1kg.toml",
                               5e-3, caseMethod(), 3.4e-4, 0.55, 0.65);
  print(r);
  ASSERT_NO_FATAL_FAILURE(expectFinishedRun(r, 1.0, 0.01, 2, 0.5));  // axis_0.5m, side_0.5m
  for (const SphericalFreeFieldProbe& q : r.probes) {
    SCOPED_TRACE(q.name);
    EXPECT_LT(q.peakError(), -0.15);
    EXPECT_GT(q.peakError(), -0.27);
    EXPECT_LT(std::abs(q.arrivalError()), 0.02);
    EXPECT_LT(std::abs(q.thetaError()), 0.10);
  }
  const SphericalFreeFieldProbe &axis = r.probes[0], &side = r.probes[1];
  EXPECT_LT(std::abs(axis.p_peak_pa - side.p_peak_pa) / side.p_peak_pa, 0.05);
  EXPECT_LT(std::abs(axis.t_arrival_s - side.t_arrival_s) / side.t_arrival_s, 0.015);
}

// The paper's charge mass as a sphere (51.2 kg, R0 = 0.1957 m; cases/free_field_sphere_51kg.toml)
// at dx = 2.5 mm, R0/dx = 78, the resolution the 5 % needs: the probes at 1.5 m (one on
// the axis, one at the side) against the converged 1D spherical reference (174.1 MPa, t_a 0.6302
// ms, θ 0.2148 ms). The scene is symmetric about the charge's equator, so only z ≤ 0 is modelled
// (the case's mirror plane y = 0: at 20 mm the probes read the same to every printed digit as
// the whole half-disk's, with half the particles), the water is trimmed to 1.75 m and the run ends
// at 0.9 ms, once θ (p_peak/e at 0.83 ms) has been read: at 5 mm these trims gave the same
// peaks to 4 digits as water to 1.95 m and an end at 1.1 ms, θ within 0.6 points. 384 843
// particles, 4 717 steps, about 8 min on 2 cores. Measured (axis / side): peak 170.3 / 169.8 MPa
// (−2.2 / −2.5 %), arrival −0.6 / −0.8 %, θ −6.0 / −3.3 %. At 5 mm (R0/dx 39, same trims): peak
// −6.2 / −5.9 %, θ −4.1 / −4.3 %; at 20 mm −22 / −20 %: the peak converges from below, the smeared
// front clipping it. The 2.0 m probes at 2.5 mm (water to 2.3 m, end 1.2 ms; 664 767 particles, 18
// min, not run here for its cost; DISABLED_Measure with UNDEX_FF_DX=0.0025 UNDEX_FF_RMAX=2.05
// UNDEX_FF_WATER=2.3 UNDEX_FF_END=1.2e-3 and the case): peak −3.6 / −3.9 / −4.2 % (axis / side /
// 45°), arrival −0.9 / −1.0 / −1.3 %, θ −3.3 / −3.1 / −1.4 % of 121.2 MPa, 0.9078 ms, 0.2362 ms.
// Bounds: the peak within the 5 % (2.5 points of margin: the peaks differ by 0.3 points
// between the axis and the side, and are sampled every 1 µs). Arrival within 2 %
// (the 1 kg test's bound). θ within 8 % at both probes and 5 % at the side: the axis probe's θ
// is 6.0 % short (its ring sees the mirror ghosts across the axis), so the 5 % for θ holds
// at the side only (at 5 mm at both).
TEST(SphericalFreeField, FiftyOneKilogramAt15mWithin5PercentOf1DAtR0Over78) {
  const SphericalFreeFieldResult r =
      freeFieldSphericalCharge(std::string(UNDEX_SOURCE_DIR) + "/cases/free_field_sphere_51kg.toml",
                               2.5e-3, caseMethod(), 0.9e-3, 1.55, 1.75);
  print(r);
  ASSERT_NO_FATAL_FAILURE(expectFinishedRun(r, 51.2, 0.1, 2, 1.5));  // axis_1.5m, side_1.5m
  for (const SphericalFreeFieldProbe& q : r.probes) {
    SCOPED_TRACE(q.name);
    EXPECT_LT(std::abs(q.peakError()), 0.05);
    EXPECT_LT(std::abs(q.arrivalError()), 0.02);
    EXPECT_LT(std::abs(q.thetaError()), 0.08);
  }
  EXPECT_LT(std::abs(r.probes[1].thetaError()), 0.05);  // the side probe
}

TEST(SphericalFreeField, DISABLED_Measure) {
  const std::string path = std::getenv("UNDEX_FF_CASE") ? std::getenv("UNDEX_FF_CASE")
                                                        : std::string(UNDEX_SOURCE_DIR) +
                                                              "/cases/free_field_sphere_1kg.toml";
  const SphericalFreeFieldResult r = freeFieldSphericalCharge(
      path, envOr("UNDEX_FF_DX", 5e-3), caseMethod(), envOr("UNDEX_FF_END", 0),
      envOr("UNDEX_FF_RMAX", INFINITY), envOr("UNDEX_FF_WATER", 0));
  print(r);
}

// The same 1 kg charge as a 3D octant (issue 13, verification 2): mirror planes x = 0, y = 0,
// z = 0, the case's materials and numerics (caseMethod), TNT within R0 and water to 0.65 m on a
// cubic lattice at dx, programmed burn from the centre; probes at 0.5 m on the z axis, on the x
// axis and on the lattice diagonal, sampled every 1 µs, against the r–z run of the case at the
// same dx. Measured at dx = 10 mm (143 849 particles, 338 steps, 2 min on 2 cores):
//   3D peaks 93.4 / 93.4 / 95.9 MPa (z axis, x axis, diagonal: the cubic lattice's anisotropy,
//   2.7 %), arrival 0.2246 / 0.2246 / 0.2262 ms, θ 0.085 ms;
//   r–z 85.7 MPa on its axis, 91.7 MPa at its side, arrivals 0.2210 / 0.2183 ms;
//   1D reference 133.0 MPa, 0.2228 ms.
// The r–z axis probe is the low one (its ring sees the mirror ghosts across the axis; 6.5 % below
// the side at this dx, 2.6 % at 5 mm): the 3D probes are compared with the r–z side probe, which
// sits in the lattice as they do, within 5 % (measured +1.8 / +1.8 / +4.6 %; against the r–z axis
// they are 9-12 % higher). Arrival against the 1D reference within 2 % (the r–z test's bound;
// measured +0.8 / +1.5 %, the r–z side −2.0 %). Both geometries sit ~30 % below the 1D peak at
// R0/dx = 5 (the smeared front), 3D the closer (−28 … −30 % against −31 / −36 %).
TEST(SphericalFreeField, OneKilogramOctantIn3dMatchesRzAtTheSameDx) {
  const double dx = 10e-3, R_water = 0.65, r_probe = 0.5, t_end = 3.4e-4;
  const std::string path = std::string(UNDEX_SOURCE_DIR) + "/cases/free_field_sphere_1kg.toml";
  const SphericalFreeFieldResult rz =
      freeFieldSphericalCharge(path, dx, caseMethod(), t_end, 0.55, R_water);
  Scene scene = loadCase(path);
  scene.numerics.dx_m = dx;
  caseMethod().applyTo(scene.numerics);
  for (Material& m : scene.materials)
    if (m.explosive) m.adaptive_h = caseMethod().adaptive_h;
  Numerics num = scene.numerics;
  num.geometry = GeometryKind::PlaneStrain;  // the policy's "no hoop terms"
  num.symmetry = {SymmetryPlane{0, 0.0, true}, SymmetryPlane{1, 0.0, true},
                  SymmetryPlane{2, 0.0, true}};
  int tnt = -1, water = -1;
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    (scene.materials[k].explosive ? tnt : water) = static_cast<int>(k);
  ASSERT_GE(tnt, 0);
  ASSERT_GE(water, 0);
  const double R0 = rz.charge_radius_m;
  InitialParticles<3> init;
  for (double x = 0.5 * dx; x < R_water; x += dx)
    for (double y = 0.5 * dx; y < R_water; y += dx)
      for (double z = 0.5 * dx; z < R_water; z += dx) {
        const double d = std::sqrt(x * x + y * y + z * z);
        if (d >= R_water) continue;
        init.x.push_back(Vec<3>(x, y, z));
        init.v.push_back(Vec<3>::Zero());
        init.volume.push_back(dx * dx * dx);
        init.mat.push_back(d < R0 ? tnt : water);
        init.body.push_back(d < R0 ? 0 : 1);
      }
  DetonationSetup<3> det;
  det.mode = Detonation::Mode::Programmed;
  Simulation<3> sim(scene.materials, num, init, det);
  const double E0 = sim.energy().total();
  const std::vector<std::pair<std::string, Vec<3>>> probes = {
      {"z axis", Vec<3>(0, 0, r_probe)},
      {"x axis", Vec<3>(r_probe, 0, 0)},
      {"diagonal", Vec<3>::Ones().normalized() * r_probe}};
  std::vector<double> t;
  std::vector<std::vector<double>> p(probes.size());
  while (sim.time() < t_end * (1.0 - 1e-12)) {
    sim.advanceTo(std::min(sim.time() + 1e-6, t_end));
    t.push_back(sim.time());
    for (std::size_t k = 0; k < probes.size(); ++k)
      p[k].push_back(sim.samplePressure(probes[k].second));
  }
  const double drift = (sim.energy().total() - E0) / E0;
  std::printf("octant 3D at dx %.0f mm: %zu particles, %ld steps, energy drift %.2e; r-z peaks (",
              dx * 1e3, sim.particles().n_real, sim.stepCount(), drift);
  for (const SphericalFreeFieldProbe& q : rz.probes)
    std::printf(" %s %.1f", q.name.c_str(), q.p_peak_pa * 1e-6);
  std::printf(" )\n");
  ASSERT_EQ(rz.probes.size(), 2u);
  const SphericalFreeFieldProbe& rz_side = rz.probes[1];
  ASSERT_EQ(rz_side.name, "side_0.5m");
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const analysis::PulseMetrics m = analysis::measurePulse(t, p[k]);
    std::printf(
        "  3D %-8s peak %.1f MPa (%+.1f %% of the r-z side), arrival %.4f ms (%+.1f %% of "
        "1D), theta %.4f ms\n",
        probes[k].first.c_str(), m.p_peak_pa * 1e-6, 100 * (m.p_peak_pa / rz_side.p_peak_pa - 1),
        m.t_arrival_s * 1e3, 100 * (m.t_arrival_s / rz_side.ref_t_arrival_s - 1), m.theta_s * 1e3);
    EXPECT_TRUE(m.peak_passed) << probes[k].first;
    EXPECT_LT(std::abs(m.p_peak_pa / rz_side.p_peak_pa - 1.0), 0.05) << probes[k].first;
    EXPECT_LT(std::abs(m.t_arrival_s / rz_side.ref_t_arrival_s - 1.0), 0.02) << probes[k].first;
  }
  // Energy: measured 7.0e-4 (the r–z run of this charge 2.5e-4 … 7e-4), bound 1e-3 as theirs.
  EXPECT_LT(std::abs(drift), 1e-3);
}
