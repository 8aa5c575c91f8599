// The 1D spherical reference for a spherical TNT charge in water (src/verification/
// spherical_charge.hpp): convergence, Hopkinson scaling, the similitude fits of Cole and of
// Zamyshlyayev & Yakovlev, and spherical spreading. Two scenes: (a) the paper's W = 51.2 kg as a
// sphere (R0 = 0.1957 m), probes at 1.5 m and 2.0 m; (b) W = 1 kg (R0 = 0.0527 m), probes at
// 0.5, 1.0, 1.5 and 2.0 m (R/R0 = 9.5 to 38, inside Cole's published range of peak pressure).
//
// The resolutions here are the coarse end of the study in spherical_charge.hpp (25, 50, 100
// cells per R0 for (a), 25 and 50 for (b): the cost of a run grows as N² and, for the 1 kg scene
// reaching 38 R0, is ~10 s at N = 50). Each run is made once per process and shared by the tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "analysis/free_field.hpp"
#include "case/presets.hpp"
#include "verification/spherical_charge.hpp"

using namespace undex;
using namespace undex::verification;

namespace {

struct SceneSpec {
  double w_kg;
  std::vector<double> probes_m;
  double t_end_s;  // the last probe's pulse has decayed past p_peak/e (θ measured)
};
const SceneSpec kPaper{51.2, {1.5, 2.0}, 1.25e-3};
const SceneSpec kOneKg{1.0, {0.5, 1.0, 1.5, 2.0}, 1.3e-3};

const SphericalChargeReference& run(const SceneSpec& s, int cells_per_r0) {
  static std::map<std::pair<double, int>, SphericalChargeReference> cache;
  const auto key = std::make_pair(s.w_kg, cells_per_r0);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, sphericalChargeReference(s.w_kg, s.probes_m, s.t_end_s, cells_per_r0))
             .first;
  return it->second;
}

// Every run: energy conserved to round-off (the compatible scheme), no echo of the free surface
// at the probes before t_end, a full pulse at every probe.
void expectSound(const SphericalChargeReference& r) {
  EXPECT_NEAR(r.energy_error, 0.0, 1e-12);
  EXPECT_GT(r.t_echo_s, r.t_end_s);
  for (const SphericalProbe& p : r.probes) {
    EXPECT_GT(p.p_peak_pa, 0.0) << p.r_m;
    EXPECT_GT(p.theta_s, 0.0) << p.r_m;  // NaN (decay not reached) fails too
    EXPECT_LT(p.t_arrival_s, p.t_peak_s) << p.r_m;
  }
}

}  // namespace

TEST(SphericalReference, ChargeRadiusFromPresetDensity) {
  const double rho = materialPreset("tnt").density0_kg_m3;  // 1630 kg/m³
  EXPECT_NEAR(sphereRadius(51.2, rho), 0.1957, 5e-5);
  // The similitude fits write R0 = 0.053 W^(1/3) m (analysis::zamyshlyayev), the radius of a
  // TNT sphere at 1600 kg/m³: ours is (1600/1630)^(1/3) = 0.994 of it.
  EXPECT_NEAR(sphereRadius(1.0, rho) / 0.053, std::cbrt(1600.0 / rho), 2e-3);
  const SphericalChargeReference& r = run(kPaper, 25);
  EXPECT_DOUBLE_EQ(r.charge_radius_m, sphereRadius(51.2, rho));
  EXPECT_DOUBLE_EQ(r.dr_m, r.charge_radius_m / 25);
  EXPECT_THROW(sphericalChargeReference(1.0, {0.05}, 1e-4, 10), std::invalid_argument);
}

TEST(SphericalReference, HopkinsonScaling) {
  // The run has no length scale of its own (EOS, artificial viscosity, burn), so with the same
  // cells per R0 the 1 kg charge at r / λ, λ = 51.2^(1/3), until t_end / λ reproduces the paper
  // charge's pressures, and its times divided by λ. Equal to round-off (the time steps and
  // probe interpolation are the same up to rounding): a length that does not scale (a charge
  // radius not from the mass, a domain cut short) breaks it.
  const double lambda = std::cbrt(51.2);
  const SphericalChargeReference& big = run(kPaper, 25);
  const SphericalChargeReference small =
      sphericalChargeReference(1.0, {1.5 / lambda, 2.0 / lambda}, kPaper.t_end_s / lambda, 25);
  for (std::size_t k = 0; k < 2; ++k) {
    const SphericalProbe &a = big.probes[k], &b = small.probes[k];
    EXPECT_NEAR(b.p_peak_pa / a.p_peak_pa, 1.0, 1e-6) << a.r_m;
    EXPECT_NEAR(b.t_arrival_s * lambda / a.t_arrival_s, 1.0, 1e-6) << a.r_m;
    EXPECT_NEAR(b.theta_s * lambda / a.theta_s, 1.0, 1e-6) << a.r_m;
  }
}

namespace {

// Peak pressure bracket of the converged solution from two levels N and 2N: the peak converges
// monotonically from below (checked), and the successive differences shrink by ρ ≤ 0.75 at every
// further doubling (study, 1 kg: 0.63–0.74 from N = 25 to 100, 0.61–0.70 from 50 to 200,
// 0.59–0.66 from 100 to 400, falling with N), so the converged peak lies in [p_2N, p_2N + 3 (p_2N −
// p_N)] (3 = ρ/(1 − ρ)).
struct Bracket {
  double lo, hi;
};
Bracket converged(double p_coarse, double p_fine) {
  return {p_fine, p_fine + 3.0 * (p_fine - p_coarse)};
}

// The similitude fits' peak pressure where each is published: Cole (Geers & Hunter 2002
// constants) for 3.4–138 MPa (analysis::cole's in_range), Zamyshlyayev & Yakovlev (1973) for
// 6 ≤ R/R0 ≤ 240 (the two pressure branches; analysis::zamyshlyayev's in_range also holds θ's
// limit R/R0 ≤ 30). Band: [(1 − tol) · lowest fit, (1 + tol) · highest fit].
//
// tol = 15 %: the similitude fits are commonly quoted as good to about ±10–15 % in peak pressure
// (not checked against a primary statement here), and they are fits to cast TNT at about
// 1520 kg/m³ (Soloway & Dahl, JASA 136 (2014) EL218, on Cole's equation) where the JWL here is
// 1630 kg/m³. Where both fits are published they differ by up to 9 % (1 kg at 0.5 m, R/R0 = 9.5:
// Cole 114.7, Zamyshlyayev 124.7 MPa; 18 % at 51.2 kg, 1.5 m, R/R0 = 7.7, just past Cole's range),
// a measure of the data's own scatter there; the band spans both.
struct FitBand {
  double lo, hi;
  int fits;
};
FitBand similitudeBand(double w_kg, double r_m, double tol = 0.15) {
  const analysis::EmpiricalPulse c = analysis::cole(w_kg, r_m),
                                 z = analysis::zamyshlyayev(w_kg, r_m);
  FitBand b{INFINITY, -INFINITY, 0};
  auto add = [&](double p) {
    b.lo = std::min(b.lo, (1.0 - tol) * p);
    b.hi = std::max(b.hi, (1.0 + tol) * p);
    ++b.fits;
  };
  if (c.in_range) add(c.p_m_pa);
  if (z.r_over_r0 >= 6.0 && z.r_over_r0 <= 240.0) add(z.p_m_pa);
  return b;
}

void printRow(double w, const SphericalPulse& ref, double p_test) {
  const analysis::EmpiricalPulse c = analysis::cole(w, ref.r_m),
                                 z = analysis::zamyshlyayev(w, ref.r_m);
  std::printf(
      "  W %5.1f kg r %.1f m (R/R0 %5.1f): 1D p %7.2f MPa (this run's estimate %7.2f) t_a %.4f ms "
      "θ %.4f ms | Cole %7.2f MPa (%+5.1f %%) θ %.4f ms (%+5.1f %%)%s | Zam. %7.2f MPa (%+5.1f %%) "
      "θ %.4f ms (%+5.1f %%)\n",
      w, ref.r_m, c.r_over_r0, ref.p_peak_pa * 1e-6, p_test * 1e-6, ref.t_arrival_s * 1e3,
      ref.theta_s * 1e3, c.p_m_pa * 1e-6, 100 * (ref.p_peak_pa / c.p_m_pa - 1), c.theta_s * 1e3,
      100 * (ref.theta_s / c.theta_s - 1), c.in_range ? "" : " [out of range]", z.p_m_pa * 1e-6,
      100 * (ref.p_peak_pa / z.p_m_pa - 1), z.theta_s * 1e3, 100 * (ref.theta_s / z.theta_s - 1));
}

}  // namespace

TEST(SphericalReference, PaperChargeConvergesAndMeetsSimilitudeFits) {
  // Convergence. N = 25, 50, 100 cells per R0. The peak converges from below (the smeared shock
  // clips it); the successive differences shrink by 0.60 / 0.61 (1.5 / 2.0 m; study: 0.56–0.63
  // from N = 25 to 800): < 0.7 is convergence of order > 0.5; the last step changes the peak by
  // 2.0 / 2.4 % (< 3 %). The Richardson estimate from these three levels, p100 + d2 ρ/(1 − ρ)
  // with the measured ratio ρ = d2/d1 (175.1 / 122.0 MPa), lands 0.6 / 0.7 % above the converged
  // value of the study (N = 200, 400, 800): 1 % is the test's bound. Arrival and θ change by
  // < 0.05 % and < 0.2 % from N = 50 to 100 (bounds 0.2 % and 0.6 %).
  //
  // Similitude fits, on the Richardson estimate. At 2.0 m (R/R0 = 10.2, 105 MPa) both fits are
  // published; the converged 1D peak is +15 % of Cole and +8.6 % of Zamyshlyayev. At 1.5 m
  // (R/R0 = 7.7) Cole's fit is past its range (146 MPa > 138 MPa; the 1D peak is +19 % of it,
  // not tested), Zamyshlyayev's R/R0 ≤ 12 branch is published there (+1.4 %).
  std::vector<const SphericalChargeReference*> levels;
  for (int n : {25, 50, 100}) levels.push_back(&run(kPaper, n));
  for (const SphericalChargeReference* r : levels) expectSound(*r);
  for (std::size_t k = 0; k < kPaper.probes_m.size(); ++k) {
    const double r = kPaper.probes_m[k];
    const double p0 = levels[0]->probes[k].p_peak_pa, p1 = levels[1]->probes[k].p_peak_pa,
                 p2 = levels[2]->probes[k].p_peak_pa;
    const double d1 = p1 - p0, d2 = p2 - p1, ratio = d2 / d1;
    EXPECT_GT(d1, 0.0) << r;
    EXPECT_GT(d2, 0.0) << r;
    EXPECT_LT(ratio, 0.7) << r;
    EXPECT_LT(d2 / p2, 0.03) << r;
    const double richardson = p2 + d2 * ratio / (1.0 - ratio);
    const SphericalPulse ref = paperSphericalChargeReference(r);
    EXPECT_NEAR(richardson / ref.p_peak_pa, 1.0, 0.01) << r;
    const SphericalProbe &c = levels[1]->probes[k], &f = levels[2]->probes[k];
    EXPECT_NEAR(f.t_arrival_s / c.t_arrival_s, 1.0, 2e-3) << r;
    EXPECT_NEAR(f.theta_s / c.theta_s, 1.0, 6e-3) << r;
    EXPECT_NEAR(f.t_arrival_s / ref.t_arrival_s, 1.0, 2e-3) << r;
    EXPECT_NEAR(f.theta_s / ref.theta_s, 1.0, 6e-3) << r;

    const FitBand band = similitudeBand(kPaper.w_kg, r);
    ASSERT_GE(band.fits, 1) << r;
    EXPECT_GE(richardson, band.lo) << r;
    EXPECT_LE(richardson, band.hi) << r;
    printRow(kPaper.w_kg, ref, richardson);
  }
  EXPECT_FALSE(analysis::cole(kPaper.w_kg, 1.5).in_range);  // the reason 1.5 m has Zam. only
}

TEST(SphericalReference, OneKilogramMeetsSimilitudeFitsAndSpreadsSpherically) {
  // 1 kg, probes at 9.5–38 R0, all inside Cole's published pressure range. The converged peak
  // (bracketed from N = 25 and 50) must lie inside the fits' band at every probe. The converged
  // values (study) against Cole: +16.0 % at 0.5 m, +7.4 % at 1.0 m, +4.1 % at 1.5 m, +2.3 % at
  // 2.0 m (the 1D wave decays as r^(−1.24…−1.19) here, Cole's fit as r^(−1.13)); at 0.5 m that
  // is just outside ±15 % of Cole alone, and +6.6 % of Zamyshlyayev's fit. Closest to the band's
  // edge: the bracket's top at 1.0 m, 59.6 MPa against 60.3 MPa.
  const SphericalChargeReference &a = run(kOneKg, 25), &b = run(kOneKg, 50);
  expectSound(a);
  expectSound(b);
  for (std::size_t k = 0; k < kOneKg.probes_m.size(); ++k) {
    const double r = kOneKg.probes_m[k];
    const Bracket p = converged(a.probes[k].p_peak_pa, b.probes[k].p_peak_pa);
    EXPECT_GT(p.hi, p.lo) << r;
    const FitBand band = similitudeBand(kOneKg.w_kg, r);
    ASSERT_GE(band.fits, 1) << r;
    EXPECT_GE(p.lo, band.lo) << r;
    EXPECT_LE(p.hi, band.hi) << r;
    // The tabulated converged value lies in this run's bracket.
    const SphericalPulse ref = oneKilogramSphericalChargeReference(r);
    EXPECT_GE(ref.p_peak_pa, p.lo) << r;
    EXPECT_LE(ref.p_peak_pa, p.hi) << r;
    printRow(kOneKg.w_kg, ref, 0.5 * (p.lo + p.hi));
  }

  // Far from the charge a spherical shock tends to acoustic spreading, p ∝ 1/r, slowly: weak-shock
  // theory gives p ∝ 1/(r √ln(r/a)) (Landau & Lifshitz, Fluid Mechanics, §102), a local decay
  // exponent n = −d ln p / d ln r = 1 + 1/(2 ln(r/a)) falling towards 1 (1.15 at r/a = 30);
  // Cole's fit has n = 1.13. From 1.5 m to 2.0 m (1 kg, R/R0 = 28 → 38) p·r then drops by 4 %
  // (theory with a = R0, and Cole); the converged 1D run by 5 % (n = 1.19), at N = 50 by 7 %
  // (n = 1.25: the smeared weak shock loses a little more peak). Tested: p·r between the outer
  // probes constant to 10 % and not growing (1.0 ≤ n ≤ 1.37), and n falling outward from probe
  // pair to probe pair (N = 50: 1.28, 1.27, 1.25; converged 1.24, 1.21, 1.19). A cylindrical wave
  // (n ≈ 0.5) or a shock smeared by too coarse a mesh fails.
  std::vector<double> n;
  for (std::size_t k = 0; k + 1 < b.probes.size(); ++k) {
    const SphericalProbe &i = b.probes[k], &o = b.probes[k + 1];
    n.push_back(std::log(i.p_peak_pa / o.p_peak_pa) / std::log(o.r_m / i.r_m));
  }
  const SphericalProbe &p15 = b.probes[2], &p20 = b.probes[3];
  const double pr_ratio = (p20.p_peak_pa * p20.r_m) / (p15.p_peak_pa * p15.r_m);
  EXPECT_LE(pr_ratio, 1.0);
  EXPECT_GE(pr_ratio, 0.90);
  for (std::size_t k = 0; k + 1 < n.size(); ++k) EXPECT_LT(n[k + 1], n[k]) << k;
  EXPECT_GE(n.back(), 1.0);
}

// The measurement behind the decay-fit column of the tabulated reference (SphericalPulse
// theta_fit_s): θ at first crossing and θ_fit (analysis::measurePulse on every step's sample) at
// N = 100, 200, 400 cells per R0. Run with --gtest_also_run_disabled_tests
// --gtest_filter='*DISABLED_DecayFitConvergence*' (about 10 min on one core, most of it 1 kg at
// 400).
TEST(SphericalReference, DISABLED_DecayFitConvergence) {
  SphericalChargeOptions opt;
  opt.keep_histories = true;
  for (const SceneSpec& s : {kPaper, kOneKg})
    for (int n : s.w_kg > 10 ? std::vector<int>{100, 200, 400} : std::vector<int>{100, 200}) {
      const SphericalChargeReference r =
          sphericalChargeReference(s.w_kg, s.probes_m, s.t_end_s, n, opt);
      for (const SphericalProbe& p : r.probes) {
        const analysis::PulseMetrics m = analysis::measurePulse(p.t_s, p.p_pa);
        std::printf(
            "W %.1f kg N %d r %.1f m: p_peak %.2f MPa theta %.5f ms theta_fit %.5f ms (%.0f s)\n",
            s.w_kg, n, p.r_m, m.p_peak_pa * 1e-6, m.theta_s * 1e3, m.theta_fit_s * 1e3, r.wall_s);
        std::fflush(stdout);
      }
    }
}
