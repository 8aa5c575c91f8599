// Verification 3 and 4: 1D TNT slab detonation (Liu et al. 2003 style) and a TNT slab against
// water, against the CJ state and the impedance-matching value computed by
// src/verification/exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "case/presets.hpp"
#include "verification/exact/lagrange1d.hpp"
#include "verification/exact/shock.hpp"
#include "verification/tube1d.hpp"

using namespace undex;
using namespace undex::verification;

namespace {

// Position of the detonation front read from the pressure field alone: the largest x where a TNT
// particle carries more than p_threshold (half the CJ pressure, so that only the CJ spike, not
// the Taylor wave behind it or the precursor ahead of it, qualifies). The burn fraction and the
// lighting times are not looked at.
double frontPosition(const Simulation<1>& sim, double p_threshold) {
  const auto& P = sim.particles();
  double x = -1.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (P.mat[i] == 0 && P.p[i] > p_threshold) x = std::max(x, P.x[i][0]);
  return x;
}

}  // namespace

TEST(Verification, TntSlabDetonationSpeedAndCjPressure) {
  const Material tnt = materialPreset("tnt");
  const auto& jwl = std::get<eos::Jwl>(tnt.eos);
  Numerics num;
  num.dx_m = 0.25e-3;
  num.symmetry = {{0, 0.0}};  // rigid wall at the detonation point
  auto init = layTube({{0.0, 0.1, 0, tnt.density0_kg_m3, tnt.e0_J_kg, 0.0}}, num.dx_m);
  DetonationSetup<1> det;
  det.mode = Detonation::Mode::Programmed;
  det.point[0] = 0.0;
  Simulation<1> sim({tnt}, num, init, det);
  // The CJ state of the JWL products from the Rayleigh-line tangency (src/verification/exact): it
  // uses the EOS and E0 only, not the stored D or P_CJ that set the lighting times.
  const auto cj = exact::chapmanJouguet(jwl);
  const double p_half = 0.5 * cj.p;
  // Front positions at 3, 4, …, 12 µs (the front travels 21–83 mm, 84–330 particles; the 3 µs
  // start leaves the first few particles, where the spike builds up off the wall, behind).
  std::vector<double> ts, xs;
  double p_peak = 0.0;
  for (int k = 3; k <= 12; ++k) {
    sim.advanceTo(k * 1e-6);
    ts.push_back(sim.time());
    xs.push_back(frontPosition(sim, p_half));
    for (std::size_t i = 0; i < sim.particles().n_real; ++i)
      p_peak = std::max(p_peak, sim.particles().p[i]);
  }
  // Least-squares line x = x0 + s t through the ten samples.
  const double n = static_cast<double>(ts.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t k = 0; k < ts.size(); ++k)
    st += ts[k], sx += xs[k], stt += ts[k] * ts[k], stx += ts[k] * xs[k];
  const double speed = (n * stx - st * sx) / (n * stt - st * st);
  const double x0 = (sx - speed * st) / n;
  double worst = 0.0;  // largest distance of a sample from the fitted line [m]
  for (std::size_t k = 0; k < ts.size(); ++k) {
    std::printf("  t = %5.2f us: front at %7.3f mm (fit %+.3f mm)\n", ts[k] * 1e6, xs[k] * 1e3,
                (xs[k] - x0 - speed * ts[k]) * 1e3);
    worst = std::max(worst, std::abs(xs[k] - x0 - speed * ts[k]));
  }
  std::printf(
      "TNT slab: fitted front speed %.1f m/s (CJ tangency %.1f, published 6930), peak p %.2f GPa "
      "(CJ %.2f GPa)\n",
      speed, cj.D, p_peak * 1e-9, cj.p * 1e-9);
  RecordProperty("front_speed_m_s", std::to_string(speed));
  RecordProperty("peak_pressure_Pa", std::to_string(p_peak));
  ASSERT_GT(xs.front(), 0.0);  // a front was found at every time
  // The CJ speed of the EOS (6929.4 m/s) is the published D = 6930 m/s (Dobratz & Crawford 1985)
  // to 0.01 %. Tolerance 2 % (issue 2): each sample is quantised to a particle (±dx/2 =
  // ±0.125 mm), which over the 62 mm fitted gives a slope error of about 0.1 %. Measured
  // 7029 m/s (+1.4 %): the pressure front runs ahead of the lighting front (0.37 mm behind it at
  // 3 µs, 0.49 mm ahead at 12 µs), lit by the volumetric term F_vol of the compression ahead of
  // it; with the lighting times 10 % late it still runs at 6998 m/s (the front is then the
  // volumetric burn's own), with them 10 % early at 7700 m/s (overdriven, outside).
  EXPECT_NEAR(speed, cj.D, 0.02 * cj.D);
  // A steady front: every sample within two particle spacings of the line.
  EXPECT_LT(worst, 2.0 * num.dx_m);
  // Peak near P_CJ: a programmed burn smeared over 1.5 h has no von Neumann spike and rounds the
  // CJ point; 15 % bounds that rounding at 8 particles per burn width.
  EXPECT_NEAR(p_peak, cj.p, 0.15 * cj.p);
}

// The well-posed form of the initial water shock (issue 2): products in the exact CJ state
// (ρ_CJ, e_CJ, moving at u_CJ) against water at rest, a Riemann problem whose contact pressure
// is the impedance match of the CJ state with the water Hugoniot (15.21 GPa) and stays constant
// (no Taylor wave behind it). Instantaneous burn: the products are fully reacted at t = 0.
TEST(Verification, CjProductsIntoWaterContactPressure) {
  const Material tnt = materialPreset("tnt");
  const Material water = materialPreset("water");
  const auto& jwl = std::get<eos::Jwl>(tnt.eos);
  const auto exact = exact::detonationIntoMaterial(jwl, std::get<eos::MieGruneisen>(water.eos));
  Numerics num;
  num.dx_m = 0.25e-3;
  num.h_over_dx = 2.0;  // lattice gradient sum M = 1 (see test_shock_tubes.cpp)
  auto init = layTube({{-0.05, 0.0, 0, exact.cj.rho, exact.cj.e, exact.cj.u},
                       {0.0, 0.05, 1, water.density0_kg_m3, water.e0_J_kg, 0.0}},
                      num.dx_m);
  DetonationSetup<1> det;
  det.mode = Detonation::Mode::Instantaneous;
  Simulation<1> sim({tnt, water}, num, init, det);
  sim.advanceTo(4e-6);  // water shock ≈ 25 mm out, products' rarefaction ≈ 20 mm back
  const Profile pr = profileOf(sim);
  const double x_c = exact.contact.u * sim.time();
  double sw = 0, sp = 0;
  int nw = 0, np = 0;
  for (std::size_t k = 0; k < pr.x.size(); ++k) {
    if (pr.mat[k] == 1 && pr.x[k] > x_c + 0.002 && pr.x[k] < x_c + 0.008) sw += pr.p[k], ++nw;
    if (pr.mat[k] == 0 && pr.x[k] > x_c - 0.004 && pr.x[k] < x_c - 0.001) sp += pr.p[k], ++np;
  }
  ASSERT_GT(nw, 10);
  ASSERT_GT(np, 5);
  const double p_water = sw / nw, p_products = sp / np;
  std::printf(
      "CJ|water: water plateau %.3f GPa, products side %.3f GPa, impedance match %.3f GPa\n",
      p_water * 1e-9, p_products * 1e-9, exact.contact.p * 1e-9);
  RecordProperty("water_plateau_relative_error",
                 std::to_string((p_water - exact.contact.p) / exact.contact.p));
  // Measured −0.2 % (water) and +0.1 % (products); at h/dx = 1.3, +0.6 % and −1.4 % (the
  // M = 1.022 stiffening). 2 %: plateaus behind planar shocks are flat to ~1 % here, as in the
  // water/steel contact tests.
  EXPECT_NEAR(p_water, exact.contact.p, 0.02 * exact.contact.p);
  EXPECT_NEAR(p_products, exact.contact.p, 0.02 * exact.contact.p);
}

namespace {

// Water particles' peak pressure over time, by their initial depth below the TNT–water interface
// at x = L (a planar TNT slab on a rigid wall at x = 0, detonated there by the programmed burn),
// until the front has run `after_s` into the water.
struct SlabRun {
  std::vector<double> depth_m, peak_pa;  // water particles in order of depth
  double at(double d) const {            // the particle nearest depth d
    std::size_t best = 0;
    for (std::size_t k = 1; k < depth_m.size(); ++k)
      if (std::abs(depth_m[k] - d) < std::abs(depth_m[best] - d)) best = k;
    return peak_pa[best];
  }
};

SlabRun tntSlabIntoWater(double L, double dx, double h_over_dx, double av_alpha,
                         double burn_width_h, double after_s) {
  const Material tnt = materialPreset("tnt");
  const Material water = materialPreset("water");
  Numerics num;
  num.dx_m = dx;
  num.h_over_dx = h_over_dx;
  num.av_alpha = av_alpha;
  num.symmetry = {{0, 0.0}};  // rigid wall at the detonation point
  auto init = layTube({{0.0, L, 0, tnt.density0_kg_m3, tnt.e0_J_kg, 0.0},
                       {L, L + 0.1, 1, water.density0_kg_m3, water.e0_J_kg, 0.0}},
                      dx);
  DetonationSetup<1> det;
  det.mode = Detonation::Mode::Programmed;
  det.burn_width_h = burn_width_h;
  Simulation<1> sim({tnt, water}, num, init, det);
  const auto& P = sim.particles();
  std::vector<double> peak(P.n_real, 0.0);  // by particle id
  SlabRun run;
  while (sim.time() < L / tnt.detonation_speed_m_s + after_s) {
    sim.step();
    for (std::size_t i = 0; i < P.n_real; ++i) peak[P.id[i]] = std::max(peak[P.id[i]], P.p[i]);
  }
  std::vector<std::pair<double, double>> w;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (P.mat[i] == 1) w.push_back({P.x0[i][0] - L, peak[P.id[i]]});
  std::sort(w.begin(), w.end());
  for (const auto& [d, p] : w) run.depth_m.push_back(d), run.peak_pa.push_back(p);
  return run;
}

// The same slab in the 1D Lagrangian code (src/verification/exact/lagrange1d: planar, its own
// programmed burn, Wilkins viscosity), cells of dr: the peak pressure at fixed points L + d
// (ahead of the shock the water is at rest, so this is the peak a water particle starting at
// depth d sees).
exact::LagrangeResult lagrangeSlabIntoWater(double L, double dr, const std::vector<double>& depths,
                                            double after_s) {
  const Material tnt = materialPreset("tnt");
  const Material water = materialPreset("water");
  exact::LagrangeConfig cfg;
  cfg.geometry = exact::Geometry::kPlanar;
  cfg.burn = exact::BurnModel::kProgrammed;
  exact::Region charge;
  charge.eos = tnt.eos;
  charge.r_outer = L;
  charge.cells = static_cast<int>(std::lround(L / dr));
  charge.rho = tnt.density0_kg_m3;
  charge.e = tnt.e0_J_kg;
  charge.explosive = true;
  exact::Region w;
  w.eos = water.eos;
  w.r_outer = L + 0.03;  // the water shock runs ~16 mm in 2.5 µs
  w.cells = static_cast<int>(std::lround(0.03 / dr));
  w.rho = water.density0_kg_m3;
  cfg.regions = {charge, w};
  cfg.rigid_outer = true;
  cfg.t_end = L / tnt.detonation_speed_m_s + after_s;
  for (double d : depths) cfg.probe_radii.push_back(L + d);
  return exact::runLagrange1D(cfg);
}

}  // namespace

// The detonation-driven water shock (issue 15, item 2): a planar TNT slab (50 mm, dx 0.25 mm,
// h/dx 1.3 as the cases) detonated from a rigid wall by the programmed burn into water, against
// the 1D Lagrangian code at matched (250 µm) and converged (25 µm) resolution: the peak over
// time of the water particles starting 1.9–9.9 mm below the interface.
//
// Measured (GPa; d the particle's initial depth; SPH with burn_width 1.5, β = 2):
//   d [mm]                      1.875  2.875  3.875  5.875  7.875  9.875
//   Lagrange 250 µm (matched)   13.91  13.66  13.38  12.82  12.26  11.78
//   Lagrange  25 µm (the ref)   14.78  14.40  14.10  13.44  12.79  12.25
//   Lagrange 6.25 µm            14.84  14.53  14.11  13.51  12.87  12.28
//   SPH α = 1 (default)         17.30  16.52  16.14  14.91  14.24  13.57   +17 … +11 %
//   SPH α = 2                   14.56  14.14  13.81  13.00  12.40  11.85   −1.5 … −3.3 %
// (percentages against the reference). At the matched resolution α = 2 is +4.7 … +0.6 % off the
// Lagrangian code, α = 1 +24 … +15 %. Finer SPH, against the reference: α = 2 +3.9 … +0.1 %
// (dx 0.125 mm), +5.1 … +1.9 % (0.0625 mm); α = 1 +19 … +13 %, +18 … +15 %. The reference is
// converged to 0.9 % at 25 µm and starts at the impedance match (15.11 GPa at 0.25 mm against
// 15.21 GPa, the CJ-state tube above).
//
// Where the SPH excess of the default numerics is born. Not in the burn:
//  - burn_width 0.5 … 6 h moves the 3 mm peak by −1 … +3 % (16.31 … 17.00 GPa; ×½ and ×2
//    checked below);
//  - the SPH slab started from the converged Lagrangian state at the front's arrival (all TNT
//    burnt, no SPH burn history) gives the same water front (16.23 / 13.52 GPa at 3 / 10 mm,
//    16.48 / 13.53 with the SPH burn);
//  - the products' peak near the interface, 21.84 GPa in SPH, is the programmed burn's own: the
//    converged Lagrangian burn peaks at 21.9–22.0 GPa 0.25–2 mm before the interface too (+4.5 %
//    over P_CJ = 21.0 GPa).
// But in how the shock runs into the water: the SPH water shock's leading particle overshoots
// the post-shock state by +19 % at α = 1 for any dx, h/dx or burn, a 1.7 % density overshoot
// through the stiff water Hugoniot (WaterImpactShockFrontParticleOvershoot, below); hence the
// α = 1 excess grows as dx shrinks, towards that +19 %. Its steady value is set by the linear
// viscosity coefficient α (+6 % at α = 2), hardly by β, and not by the time step, the density
// form or the kernel. The Lagrangian reference's linear term (Wilkins, J. Comput. Phys. 36 (1980)
// 281: c_l = 0.3) damps the same post-shock oscillation there.
//
// So the comparison is run at α = 2 (numerics.av_alpha), the linear viscosity that brings the
// leading particle to within 6 % of the post-shock state. The default stays 1: α = 2 lowers the
// 1 kg sphere's free-field peak at 0.5 m from −23 % to −37 % of its 1D reference at dx 5 mm and
// rounds the CJ spike here to 20.3 GPa (README, "Programmed burn and the water shock").
// Tolerance 6 % of the reference at each depth: the residual overshoot at α = 2 (+6 %, reached
// as dx → 0) above, the front's smearing at 4 particles per mm (the Lagrangian code at the SPH's
// spacing: −6 % at 1.9 mm) below. The default α = 1 fails it at every depth (+11 … +17 %).
TEST(Verification, TntSlabIntoWaterInitialShockPressure) {
  const double L = 0.05, dx = 0.25e-3, after = 2.5e-6;
  const std::vector<double> depths{1.875e-3, 2.875e-3, 3.875e-3, 5.875e-3, 7.875e-3, 9.875e-3};
  std::vector<double> probes = depths;
  probes.push_back(0.25e-3);  // last: where the reference's front starts
  const auto ref = lagrangeSlabIntoWater(L, 25e-6, probes, after);
  const auto matched = lagrangeSlabIntoWater(L, dx, depths, after);
  const SlabRun sph = tntSlabIntoWater(L, dx, 1.3, 2.0, 1.5, after);
  const SlabRun sph_default = tntSlabIntoWater(L, dx, 1.3, 1.0, 1.5, after);
  std::printf("  d [mm]  Lagr 25um  Lagr %.0fum   SPH a=2 (err)     SPH a=1 (err)\n", dx * 1e6);
  double worst = 0.0, best_default = INFINITY;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    const double p_ref = ref.probes[k].p_peak;
    const double e2 = (sph.at(depths[k]) - p_ref) / p_ref;
    const double e1 = (sph_default.at(depths[k]) - p_ref) / p_ref;
    std::printf("  %6.3f  %9.2f  %9.2f  %7.2f (%+5.1f%%)  %7.2f (%+5.1f%%)\n", depths[k] * 1e3,
                p_ref * 1e-9, matched.probes[k].p_peak * 1e-9, sph.at(depths[k]) * 1e-9, 100 * e2,
                sph_default.at(depths[k]) * 1e-9, 100 * e1);
    worst = std::max(worst, std::abs(e2));
    best_default = std::min(best_default, e1);
  }
  RecordProperty("worst_front_error_alpha2", std::to_string(worst));
  RecordProperty("least_front_error_alpha1", std::to_string(best_default));
  for (std::size_t k = 0; k < depths.size(); ++k) {
    SCOPED_TRACE(depths[k]);
    EXPECT_NEAR(sph.at(depths[k]), ref.probes[k].p_peak, 0.06 * ref.probes[k].p_peak);
  }
  // The default viscosity's overshoot (the known defect, WaterImpact… below): outside the
  // tolerance at every depth. If this fails, the overshoot has been cured: update the comment.
  EXPECT_GT(best_default, 0.06);
  // The reference's front starts at the impedance match of the CJ state with water.
  const auto contact =
      exact::detonationIntoMaterial(std::get<eos::Jwl>(materialPreset("tnt").eos),
                                    std::get<eos::MieGruneisen>(materialPreset("water").eos));
  EXPECT_NEAR(ref.probes.back().p_peak, contact.contact.p, 0.01 * contact.contact.p);
  // Not the burn: the burn width (×½, ×2) moves the default run's front by a few % only.
  for (double w : {0.75, 3.0}) {
    const SlabRun other = tntSlabIntoWater(L, dx, 1.3, 1.0, w, after);
    for (double d : {2.875e-3, 5.875e-3, 9.875e-3}) {
      SCOPED_TRACE(w);
      EXPECT_NEAR(other.at(d), sph_default.at(d), 0.03 * sph_default.at(d));
    }
  }
}

// The cause of the excess above, without any explosive: water at 4874 m/s onto water at rest
// (each side shocked to u_p = 2437 m/s, the CJ-tube contact's 15.2 GPa), dx 0.25 mm, h/dx 1.3,
// 2.5 µs. The post-shock plateau is right; the peak over time of each water particle is not: the
// leading particle of the SPH shock overshoots the plateau and rings behind it. Measured (GPa,
// peak of the particles 3–10 mm from the impact plane; plateau 15.29, exact 15.42):
//   α = 1, β = 2: 18.2 (+19 %), the same at dx 0.125 and 0.0625 mm, at h/dx 2 (18.3), at CFL
//                 0.1 and 0.05 and with the standard continuity form; 18.7 with the Wendland
//                 kernel, 19.4 with β = 0, 17.1 with β = 8, 20.4 with α = 0.5
//   α = 2, β = 2: 16.2 (+6 %);  α = 3, β = 4: 15.5 (+1.3 %)
// The CJ-state tube above (no burn either) gives the same 18.2 GPa at α = 1. Its leading water
// particle reaches ρ = 1652 kg/m³ against the plateau's 1625 (+1.7 %), which the water Hugoniot
// (∂p/∂ρ ≈ 0.11 GPa per kg/m³ there) turns into +19 % in p. Bounds: the plateau within 1.5 %
// (measured −0.8 %), the α = 1 overshoot in 15–23 % (the known defect, recorded: if it fails,
// the overshoot has changed), α = 2 below 9 %.
TEST(Verification, WaterImpactShockFrontParticleOvershoot) {
  const Material water = materialPreset("water");
  const double u_impact = 4874.0;
  const auto exact =
      exact::impedanceMatch(water.eos, exact::makeState(water.eos, 1000.0, 0.0, u_impact),
                            water.eos, exact::makeState(water.eos, 1000.0, 0.0, 0.0));
  for (double alpha : {1.0, 2.0}) {
    Numerics num;
    num.dx_m = 0.25e-3;
    num.av_alpha = alpha;
    auto init = layTube({{-0.05, 0.0, 0, water.density0_kg_m3, 0.0, u_impact},
                         {0.0, 0.05, 0, water.density0_kg_m3, 0.0, 0.0}},
                        num.dx_m);
    Simulation<1> sim({water}, num, init, DetonationSetup<1>{});
    const auto& P = sim.particles();
    std::vector<double> peak(P.n_real, 0.0);
    while (sim.time() < 2.5e-6) {
      sim.step();
      for (std::size_t i = 0; i < P.n_real; ++i) peak[P.id[i]] = std::max(peak[P.id[i]], P.p[i]);
    }
    double p_front = 0.0, sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      const double d = P.x0[i][0];
      if (d > 3e-3 && d < 10e-3) p_front = std::max(p_front, peak[P.id[i]]);
      if (d > 3e-3 && d < 8e-3) sum += P.p[i], ++n;  // shocked 0.5–1.3 µs ago: the plateau
    }
    ASSERT_GT(n, 10);
    const double plateau = sum / n, over = p_front / plateau - 1.0;
    std::printf(
        "water impact, alpha %.0f: plateau %.2f GPa (exact %.2f), front particle peak "
        "%.2f GPa (%+.1f %%)\n",
        alpha, plateau * 1e-9, exact.p * 1e-9, p_front * 1e-9, 100 * over);
    SCOPED_TRACE(alpha);
    EXPECT_NEAR(plateau, exact.p, 0.015 * exact.p);
    if (alpha == 1.0) {
      EXPECT_GT(over, 0.15);
      EXPECT_LT(over, 0.23);
    } else {
      EXPECT_LT(over, 0.09);
    }
  }
}
