// Spherical TNT charge in free-field water, axisymmetric (r–z) SPH against the converged 1D
// spherical Lagrangian solution (src/verification/spherical_charge.hpp) — the issue's
// verification 2. verification::freeFieldSphericalCharge runs cases/free_field_sphere_1kg.toml
// (1 kg TNT, R0 = 0.0527 m, z ≤ 0 with the equator a mirror plane) trimmed to its 0.5 m probes:
// water to 0.65 m (the shock reaches it at ~0.31 ms, its echo the probes at ~0.41 ms, after the
// end time 0.34 ms; arrival at 0.5 m 0.223 ms, p_peak/e 0.285 ms), one probe on the axis
// (0, −0.5) and one at the side (0.5, 0).
//
// Measured (this function, h/dx 1.3, 1 µs sampling; 1D: 133.0 MPa, t_a 0.2228 ms, θ 0.0621 ms):
//   dx [mm] R0/dx particles  probe  p_peak [MPa] (vs 1D)  t_a [ms] (vs 1D)  θ [ms] (vs 1D)
//   10       5.3    3316     axis    85.7 (−35.6 %)       0.2204 (−1.1 %)   0.0721 (+16 %)
//                            side    91.7 (−31.0 %)       0.2183 (−2.0 %)   0.0698 (+12 %)
//    5      10.5   13274     axis   102.6 (−22.8 %)       0.2220 (−0.4 %)   0.0629 (+1.3 %)
//                            side   105.4 (−20.8 %)       0.2204 (−1.1 %)   0.0656 (+5.6 %)
//   (2.5 mm and the 51.2 kg scene: README, "Spherical free field". Without the equator mirror,
//   twice the particles, the 5 mm peaks were the same to every printed digit.)
// The peak converges from below, the error shrinking by ~0.63 per halving of dx: the SPH shock is
// smeared over ~3 h (at 5 mm ~10 µs of rise against a 62 µs decay) and the smeared front clips
// the peak, as the 1D Lagrangian reference's own N = 25 run (dr = 2.1 mm) is 9 % low. The issue's
// 5 % of the 1D peak takes R0/dx ≈ 78 (the 51.2 kg test below: dx = 2.5 mm; for 1 kg dx = 0.675
// mm, measured in `undex study axisymmetric --only sphere_1kg_fine`: 728 299 rings, 6 363 steps,
// 623 s on 2 cores, beyond a test's cost: peaks 128.6 / 128.3 MPa (−3.3 / −3.6 %), arrival −0.8 /
// −0.9 %, θ −3.5 / −2.9 %, axis / side); this test checks what 5 mm reaches, with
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

// What every r–z run of this file must show before its probes are compared: it ran to the end,
// its charge has the mass W [kg] to ±`mass_tol_kg`, energy is kept to 1e-3 (as the blasts'),
// and it has one probe per entry of `r_m`, each that far from the charge and past its peak.
void expectFinishedRun(const SphericalFreeFieldResult& r, double mass_kg, double mass_tol_kg,
                       const std::vector<double>& r_m) {
  ASSERT_FALSE(r.run.blew_up);
  EXPECT_NEAR(r.charge_mass_kg, mass_kg, mass_tol_kg);
  EXPECT_LT(std::abs(r.run.energy_drift), 1e-3);
  ASSERT_EQ(r.probes.size(), r_m.size());
  for (std::size_t k = 0; k < r_m.size(); ++k) {
    const SphericalFreeFieldProbe& q = r.probes[k];
    SCOPED_TRACE(q.name);
    ASSERT_TRUE(q.peak_passed);
    EXPECT_NEAR(q.r_m, r_m[k], 1e-6);
  }
}

}  // namespace

TEST(SphericalFreeField, OneKilogramAt05mAxisymmetricMatches1DSpherical) {
  const SphericalFreeFieldResult r =
      freeFieldSphericalCharge(std::string(UNDEX_SOURCE_DIR) + "/cases/free_field_sphere_1kg.toml",
                               5e-3, caseMethod(), 3.4e-4, 0.55, 0.65);
  print(r);
  ASSERT_NO_FATAL_FAILURE(expectFinishedRun(r, 1.0, 0.01, {0.5, 0.5}));  // axis, side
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
// at dx = 2.5 mm, R0/dx = 78, the resolution the 5 % needs: the probes at 1.5 m (on the
// axis and at the side) and 2.0 m (axis, side, 45°) against the converged 1D spherical
// reference (174.1 / 121.2 MPa, t_a 0.6302 / 0.9078 ms, θ 0.2148 / 0.2362 ms). The scene is
// symmetric about the charge's equator, so only z ≤ 0 is modelled (the case's mirror plane
// y = 0: at 20 mm the probes read the same to every printed digit as the whole half-disk's, with
// half the particles); the water is trimmed to 2.3 m and the run ends at 1.2 ms, once θ at 2.0 m
// (p_peak/e at 1.14 ms) has been read and before the free surface's echo arrives. 664 767
// particles, 5 957 steps, 12–16 min on 2 cores (710 s in the study). Measured:
//   probe      p_peak [MPa] (vs 1D)   t_a (vs 1D)   θ (vs 1D)   θ_fit (vs 1D)
//   axis 1.5 m 170.32 (−2.2 %)        −0.6 %        −5.8 %      −2.9 %
//   side 1.5 m 169.84 (−2.4 %)        −0.8 %        −3.7 %      −2.0 %
//   axis 2.0 m 116.81 (−3.6 %)        −0.9 %        −4.4 %      −3.7 %
//   side 2.0 m 116.49 (−3.9 %)        −1.0 %        −3.0 %      −2.7 %
//   45°  2.0 m 116.16 (−4.2 %)        −1.3 %        −1.3 %      −0.9 %
// (θ −6.0 / −3.3 / −3.3 / −3.1 / −1.4 % before the fluid rings within 2h of the axis took the
// compatible axial force, sph/geometry.hpp; peaks and arrivals moved by ≤ 0.02 MPa / 0.1 %.)
// (θ_fit from the study's 1 µs histories; the 1D θ_fit at N = 400, spherical_charge.hpp.)
// The 1.5 m probes read the same to every printed digit with the water trimmed to 1.75 m and the
// end at 0.9 ms (384 843 particles). At 5 mm (R0/dx 39): 1.5 m peak −6.2 / −5.9 %, θ −4.1 /
// −4.3 %; at 20 mm −22 / −20 %: the peak converges from below, the smeared front clipping it,
// and the error grows with distance (−2.2 … −2.4 % at 1.5 m, −3.6 … −4.2 % at 2.0 m).
// Why the axis θ at 1.5 m is off (measured on the histories): the pressure behind the front
// carries a ripple of a few % with a period of ~25–40 µs, larger on the axis: axis − side spans
// −3.3 … +1.1 % between 0.80 and 0.90 ms, where the
// decay crosses p_peak/e (0.84 ms). A ripple of ±δ moves the first crossing by about ±δθ; here
// it falls on a trough, −2.1 points against the side (−2.7 before; the spans above were measured
// then). Not the axis's ghosts (on the 1 kg sphere
// probes 0 … 16h off the axis read the same trough, README) nor the compatible axial force
// (numerics.rz_axial_force = "area": −5.9 %). The exponential fitted to the decay
// (analysis::PulseMetrics theta_fit_s, as one fits a hydrophone record) weighs every sample from
// the peak to the crossing and is within 3.7 % at every probe, the axis at 1.5 m −2.9 %.
// Bounds: the peak within the 5 % (the 45° probe has 0.8 points of margin: the peaks of
// the three 2.0 m probes spread by 0.5 points, and are sampled every 1 µs). Arrival within 2 %
// (the 1 kg test's bound). θ_fit within the 5 % at every probe. The first-crossing θ
// within 5 % at every probe but the axis at 1.5 m, held to 8 % (its ripple, above).
TEST(SphericalFreeField, FiftyOneKilogramAt15And20mWithin5PercentOf1DAtR0Over78) {
  const SphericalFreeFieldResult r =
      freeFieldSphericalCharge(std::string(UNDEX_SOURCE_DIR) + "/cases/free_field_sphere_51kg.toml",
                               2.5e-3, caseMethod(), 1.2e-3, 2.05, 2.3);
  print(r);
  ASSERT_NO_FATAL_FAILURE(expectFinishedRun(r, 51.2, 0.1, {1.5, 1.5, 2.0, 2.0, 2.0}));
  for (const SphericalFreeFieldProbe& q : r.probes) {
    SCOPED_TRACE(q.name);
    EXPECT_LT(std::abs(q.peakError()), 0.05);
    EXPECT_LT(std::abs(q.arrivalError()), 0.02);
    EXPECT_LT(std::abs(q.thetaFitError()), 0.05);
    EXPECT_LT(std::abs(q.thetaError()), q.name == "axis_1.5m" ? 0.08 : 0.05);
  }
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
//   r–z 85.7 MPa on its axis, 91.7 MPa at its side, arrivals 0.2204 / 0.2183 ms;
//   1D reference 133.0 MPa, 0.2228 ms.
// The r–z axis probe is the low one (6.5 % below the side at this dx, 2.6 % at 5 mm; the
// compatible axial force of the rings, sph/geometry.hpp: with rz_axial_force = "area" it is 1.5 %
// below at this dx and 1.0 % above at 5 mm, README): the 3D probes are compared with the r–z side
// probe, which sits in the lattice as they do, within 5 % (measured +1.8 / +1.8 / +4.6 %; against
// the r–z axis they are 9-12 % higher). Arrival against the 1D reference within 2 % (the r–z test's
// bound; measured +0.8 / +1.5 %, the r–z side −2.0 %). Both geometries sit ~30 % below the 1D peak
// at R0/dx = 5 (the smeared front), 3D the closer (−28 … −30 % against −31 / −36 %).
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
