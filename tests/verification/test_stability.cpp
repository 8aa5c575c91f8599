// The stability findings the defaults rely on (the `undex study stability` map, issue 5), each
// measured by the solver's own failure checks (NaN, negative density, collapsed dt), the energy
// drift and particle pairing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>

#include "verification/problems.hpp"

using namespace undex;
using namespace undex::verification;

// Water against gas at density ratios 100 and 1000 (dx = 1/400, h/dx = 1.3): the paper's Eq. 6
// with the Hu & Adams pair stress holds, with p* within 10 % (measured 8.9 % and 1.1 %); the
// standard Σ m_j continuity with the same pair stress blows up at both (measured).
TEST(Stability, PaperFormulationHoldsWhereStandardFailsAtHighDensityRatio) {
  for (double ratio : {100.0, 1000.0}) {
    Method paper, standard;
    paper.h_over_dx = standard.h_over_dx = 1.3;
    standard.density = DensityForm::StandardSumMj;
    const ProblemResult p = waterGasTube(400, paper, 1000.0 / ratio);
    const ProblemResult s = waterGasTube(400, standard, 1000.0 / ratio);
    std::printf("density ratio %.0f: paper p* error %.4f (%s), standard %s\n", ratio, p.error,
                p.blew_up ? "blew up" : "ran", s.blew_up ? "blew up" : "ran");
    ASSERT_FALSE(p.blew_up) << ratio;
    EXPECT_LT(std::abs(p.error), 0.10) << ratio;
    EXPECT_LT(std::abs(p.energy_drift), 1e-3) << ratio;
    EXPECT_TRUE(s.blew_up) << ratio;
  }
}

// Steel in uniform tension (10 % dilated, mirror box, 16 × 16 particles, 50 µs): without the
// artificial stress the particles pair up — the smallest distance falls to 0.017 dx (measured);
// with it (Monaghan 2000, ε = 0.3, n = 4) it stays 0.89 dx. Bounds: 0.2 and 0.7 dx, halfway in
// log between the two measured states and the lattice.
TEST(Stability, ArtificialStressRemovesTensileClumping) {
  const ProblemResult with = steelTensionBox(16, true);
  const ProblemResult without = steelTensionBox(16, false);
  std::printf("tension box: smallest distance %.4f dx with artificial stress, %.4f dx without\n",
              with.error, without.error);
  ASSERT_FALSE(with.blew_up || without.blew_up);
  EXPECT_GT(with.error, 0.7);
  EXPECT_LT(without.error, 0.2);
}

// CFL factor beyond the stable limit: Sod at dx = 1/400 runs at 0.5 and blows up at 0.8 and
// above (measured); the solver's checks stop it (SolverError, `undex run` exit code 3) instead
// of letting it write NaN.
TEST(Stability, CflAboveTheStableLimitIsCaught) {
  Method ok, too_big;
  ok.cfl = 0.5;
  too_big.cfl = 1.0;
  const ProblemResult a = sodTube(400, ok), b = sodTube(400, too_big);
  std::printf("Sod CFL 0.5: %s (L1 %.4g); CFL 1.0: %s\n", a.blew_up ? "blew up" : "ran", a.error,
              b.blew_up ? "blew up" : "ran");
  ASSERT_FALSE(a.blew_up);
  EXPECT_LT(a.error, 0.0045);  // as accurate as at the default 0.3 (Sod test bound)
  EXPECT_TRUE(b.blew_up);
}

// A thin steel plate vibrating in its first mode between two mirror planes (problems.hpp): SPH
// plates bend too softly when thinly resolved, and converge to the Timoshenko beam. Measured
// (default scheme, no artificial stress) half-period errors: 50.7 % at 2 particles across,
// 32.4 % at 4, 14.7 % at 8, 6.3 % at 16 (first order in dx from 8 on). Bounds: monotone
// decrease over 2 → 4 → 8, and 16 across within 8 % (first-order convergence from 8 across
// would give 7.3 %; the beam formula itself is within 0.4 % of the exact plate, problems.hpp).
// The paper scenes' hull plates are 5.6 particles thick: their bending is ~25 % too soft.
TEST(Stability, ThinPlateBendingConvergesToBeamTheory) {
  double previous = INFINITY;
  for (int across : {2, 4, 8}) {
    const ProblemResult r = steelPlateBending(across, false);
    std::printf("plate %d across: period error %.4f, drift %.3g, nearest %.3f dx\n", across,
                r.error, r.energy_drift, r.min_distance_dx);
    ASSERT_FALSE(r.blew_up);
    EXPECT_GT(r.error, 0.0) << across;  // too soft, never too stiff
    EXPECT_LT(r.error, previous) << across;
    EXPECT_LT(std::abs(r.energy_drift), 1e-3) << across;
    EXPECT_GT(r.min_distance_dx, 0.9) << across;
    previous = r.error;
  }
  const ProblemResult fine = steelPlateBending(16, false);
  std::printf("plate 16 across: period error %.4f\n", fine.error);
  EXPECT_LT(std::abs(fine.error), 0.08);
}

// The consistent solid gradient (numerics.solid_gradient = "quadratic", sph/solid_stress.hpp) on
// the same plate: the energy-conjugate force of a second-order least-squares gradient. Its strong
// pairs (the fit's weight, their artificial viscosity and stress) take numerics.solid_kernel.
// Measured half-period errors, cubic spline / Wendland C2 for the solid pairs: 5.03 / 4.68 % at 4
// particles across, 1.91 / 1.76 % at 6 (the kernel form: 32.4 and 20.5 %); both converge to the
// beam formula (0.85 / 0.78 % at 8, −0.08 / −0.10 % at 16). Wendland C2 is more peaked than the
// cubic spline over the same 2h support, so the fit weighs its nearest neighbours more. At 4
// across the thickness's mid-point quadrature alone (Σ y² dA = 5 dx⁴ against t³/12 = 5.33 dx⁴)
// makes the period 3.3 % long, and a gradient exact on the mode with that quadrature is at least
// that soft (the mode's Rayleigh quotient bounds the discrete frequency from above). Bounds: the
// issue's 5 % at 4 and 3 % at 6 with Wendland C2 solid pairs (4.68 % is 0.32 points inside; the
// period does not move with the time step or the viscosity: 4.68 % at CFL 0.15 and 0.3, 4.69 % at
// av_alpha 0.5); the cubic spline's 5.03 % is held at 6.5 %, which catches any regression
// toward the kernel form's 32 %, and 3 % at 6. The scene's kernel stays the cubic spline: on a
// plate of steel alone every pair is a solid pair, so `kernel = "wendland_c2"` reads the same
// 4.68 / 1.76 % (measured). Energy: the conjugate pair conserves it exactly in the semi-discrete
// equations; measured drift 3e-5 over the half period, bound 1e-3 as above. No pairing (nearest
// 1.000 dx measured).
TEST(Stability, QuadraticSolidGradientBendsThinPlatesLikeBeams) {
  auto plate = [](int across, KernelKind solid_kernel) {
    return steelPlateBending(across, false, false, 5.0, SolidGradient::Quadratic,
                             KernelKind::CubicSpline, solid_kernel);
  };
  const ProblemResult four = plate(4, KernelKind::WendlandC2),
                      six = plate(6, KernelKind::WendlandC2);
  const ProblemResult four_cubic = plate(4, KernelKind::CubicSpline);
  const ProblemResult six_cubic = plate(6, KernelKind::CubicSpline);
  std::printf(
      "quadratic solid gradient, period error at 4 / 6 across: Wendland C2 solid pairs %.4f / "
      "%.4f, cubic spline %.4f / %.4f (drift %.3g, %.3g)\n",
      four.error, six.error, four_cubic.error, six_cubic.error, four.energy_drift,
      six.energy_drift);
  for (const ProblemResult* r : {&four, &six, &four_cubic, &six_cubic}) {
    ASSERT_FALSE(r->blew_up);
    EXPECT_LT(std::abs(r->energy_drift), 1e-3);
    EXPECT_GT(r->min_distance_dx, 0.9);
  }
  EXPECT_LT(std::abs(four.error), 0.05);
  EXPECT_LT(std::abs(six.error), 0.03);
  EXPECT_LT(std::abs(four_cubic.error), 0.065);
  EXPECT_LT(std::abs(six_cubic.error), 0.03);
}

// numerics.solid_dt_bound = "two_hop" on the plate of the test above (steel preset: artificial
// stress on, Wendland C2 solid pairs, CFL 0.3). Measured without any bound (a temporary switch),
// the plate stays stable (energy drift ≤ 1e-3) up to CFL·h√τ_max = 1.18 / 1.33 / 1.23 / 1.23 at
// 3 / 4 / 6 / 12 across, where CFL·h s_max spreads over 1.31 … 1.78 (README, "The time step");
// the two-hop bound puts CFL·h√τ at 0.87. Checked: (1) at 3 across its minimum is below the
// row sum's, so the step is the row sum's and the run is the same to the bit (same steps, same
// drift); (2) at 4 and 6 across it takes 1.13× and 1.24× fewer steps (measured 1068 → 947 and
// 1555 → 1256; asserted ≥ 1.08× and ≥ 1.18×, so a bound that stops lengthening the step fails)
// with the same period to 1e-3 (measured equal to 4 digits: the period does not move with the
// time step, 4.68 % at CFL 0.15 and 0.3) and a drift within the 1e-3 of the test above
// (measured 4.4e-5 and 2.1e-5).
TEST(Stability, TwoHopTimeStepBoundLengthensThePlatesStepWhereItIsSafe) {
  auto plate = [](int across, SolidDtBound bound) {
    return steelPlateBending(across, true, false, 5.0, SolidGradient::Quadratic,
                             KernelKind::CubicSpline, KernelKind::WendlandC2, bound);
  };
  const ProblemResult three_row = plate(3, SolidDtBound::RowSum),
                      three_hop = plate(3, SolidDtBound::TwoHop);
  EXPECT_EQ(three_hop.steps, three_row.steps);
  EXPECT_EQ(three_hop.energy_drift, three_row.energy_drift);
  for (const auto& [across, least_gain] : {std::pair{4, 1.08}, std::pair{6, 1.18}}) {
    const ProblemResult row = plate(across, SolidDtBound::RowSum),
                        hop = plate(across, SolidDtBound::TwoHop);
    std::printf(
        "plate %d across: row sum %ld steps (period error %.4f, drift %.3g), two-hop %ld "
        "steps (%.4f, %.3g)\n",
        across, row.steps, row.error, row.energy_drift, hop.steps, hop.error, hop.energy_drift);
    ASSERT_FALSE(hop.blew_up);
    EXPECT_GE(double(row.steps) / double(hop.steps), least_gain) << across;
    EXPECT_NEAR(hop.error, row.error, 1e-3) << across;
    EXPECT_LT(std::abs(hop.energy_drift), 1e-3) << across;
    EXPECT_GT(hop.min_distance_dx, 0.9) << across;
  }
}

// A driver, not a check: the plate's period error at the particle counts of UNDEX_PLATE_ACROSS
// (space-separated, default "4 6"), for the solid gradient UNDEX_PLATE_GRADIENT (kernel, linear,
// quadratic; default quadratic), the kernel UNDEX_PLATE_KERNEL (cubic_spline, wendland_c2; default
// cubic_spline) and its solid pairs' UNDEX_PLATE_SOLID_KERNEL (default: the same), with artificial
// stress where UNDEX_PLATE_AS=1, at v0 = UNDEX_PLATE_V0 m/s (default 5), CFL UNDEX_PLATE_CFL
// (default 0.3) and numerics.solid_dt_bound UNDEX_PLATE_DT_BOUND (row_sum, two_hop). Run with
// --gtest_also_run_disabled_tests.
TEST(Stability, DISABLED_MeasurePlate) {
  auto env = [](const char* k, const char* fallback) {
    const char* v = std::getenv(k);
    return std::string(v ? v : fallback);
  };
  const std::string g = env("UNDEX_PLATE_GRADIENT", "quadratic");
  const SolidGradient solid = g == "kernel"   ? SolidGradient::Kernel
                              : g == "linear" ? SolidGradient::Linear
                                              : SolidGradient::Quadratic;
  const bool art = env("UNDEX_PLATE_AS", "0") == "1";
  const KernelKind kernel = env("UNDEX_PLATE_KERNEL", "cubic_spline") == "wendland_c2"
                                ? KernelKind::WendlandC2
                                : KernelKind::CubicSpline;
  const std::string sk = env("UNDEX_PLATE_SOLID_KERNEL", "");
  std::optional<KernelKind> solid_kernel;
  if (!sk.empty())
    solid_kernel = sk == "wendland_c2" ? KernelKind::WendlandC2 : KernelKind::CubicSpline;
  const double v0 = std::stod(env("UNDEX_PLATE_V0", "5"));
  const double cfl = std::stod(env("UNDEX_PLATE_CFL", "0.3"));
  const SolidDtBound bound = env("UNDEX_PLATE_DT_BOUND", "row_sum") == "two_hop"
                                 ? SolidDtBound::TwoHop
                                 : SolidDtBound::RowSum;
  std::istringstream across(env("UNDEX_PLATE_ACROSS", "4 6"));
  for (int n; across >> n;) {
    const ProblemResult r =
        steelPlateBending(n, art, false, v0, solid, kernel, solid_kernel, bound, cfl);
    std::printf(
        "plate %s, %d across: period error %.4f, drift %.3g, nearest %.3f dx, %ld steps%s\n",
        g.c_str(), n, r.error, r.energy_drift, r.min_distance_dx, r.steps,
        r.blew_up ? " (blew up)" : "");
  }
}
