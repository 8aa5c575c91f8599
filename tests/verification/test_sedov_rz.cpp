// Sedov–Taylor point blast in r–z geometry (issue: verification 1): an ideal gas (γ = 1.4, ρ0 =
// 1 kg/m³, cold) with the energy E = 1 J released at the origin; the exact self-similar solution
// (src/verification/exact/sedov.hpp, Kamm & Timmes 2007: α = 0.851072, R = (E t²/(α ρ0))^(1/5))
// against the axisymmetric solver. A quarter model: the axis r = 0 and the plane z = 0 are
// mirrors, the kept half (z < 0) holds E/2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <vector>

#include "density_shells.hpp"
#include "sph/simulation.hpp"
#include "verification/exact/sedov.hpp"
#include "verification/problems.hpp"

using namespace undex;

namespace {

struct SedovRun {
  double t_s = 0.0, R_exact = 0.0;
  double R_peak = 0.0;        // radius of the densest shell (bins of dx)
  double rho_peak = 0.0;      // its mean density
  double R_axis = 0.0;        // the same within 30° of the axis
  double R_equator = 0.0;     // and within 30° of the plane z = 0
  double energy_drift = 0.0;  // (E − E0)/E0
  double l1_density = 0.0;    // ∫|ρ − ρ_exact| dV / ∫ρ0 dV over the sphere of radius 1.2 R
  std::size_t particles = 0;
  long steps = 0;
};

SedovRun runSedov(int cells_per_metre, double R_target) {
  const double dx = 1.0 / cells_per_metre, extent = 1.0, gamma = 1.4, rho0 = 1.0, E = 1.0;
  const exact::SedovSolution exact(3, gamma, E, rho0);
  Material gas = verification::gas("ideal_gas", gamma);
  gas.density0_kg_m3 = rho0;
  // Cold: c0 = 2.4e-3 m/s, so the shock (≈ 0.75 m/s at R = 0.7 m) is at Mach 300 and the
  // counter-pressure 4e-6 Pa is 1e-5 of the post-shock pressure: the "standard case".
  gas.e0_J_kg = 1e-5;
  Numerics num;
  num.geometry = GeometryKind::Axisymmetric;
  num.dx_m = dx;
  num.symmetry = {SymmetryPlane{0, 0.0, true}, SymmetryPlane{1, 0.0, false}};
  // One material: each particle's own pressure in its force and work (the Hu & Adams average is
  // for density jumps between materials; with it a cold particle next to the hot core takes half
  // the core's pressure work and its e ≈ 1e-5 J/kg goes negative in the first steps, in plane
  // strain as in r–z).
  num.density_weighted_stress = false;
  InitialParticles<2> init;
  for (double r = 0.5 * dx; r < extent; r += dx)
    for (double z = -0.5 * dx; z > -extent; z -= dx) {
      if (std::hypot(r, z) >= extent) continue;
      init.x.push_back(Vec2(r, z));
      init.volume.push_back(dx * dx);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  // E/2 (the kept half) as internal energy of the particles within r_dep = 0.067 m (≈ R/10) of
  // the origin, in proportion to their ring masses (uniform e). A fixed physical radius: with
  // r_dep = 4 dx the hot core is as few particles at every resolution, and its under-resolved
  // expansion (adaptive h capped at 2 h0) put the shock 3.7 % behind at 60 cells/m and 5.6 %
  // at 90, in plane strain (cylindrical blast) exactly as in r–z.
  const double r_dep = 0.067;
  double m_dep = 0.0;
  for (const Vec2& x : init.x)
    if (x.norm() < r_dep) m_dep += 2.0 * std::numbers::pi * x.x() * rho0 * dx * dx;
  init.e.assign(init.x.size(), gas.e0_J_kg);
  init.rho.assign(init.x.size(), rho0);
  for (std::size_t k = 0; k < init.x.size(); ++k)
    if (init.x[k].norm() < r_dep) init.e[k] += 0.5 * E / m_dep;
  Simulation<2> sim({gas}, num, init);
  const double E0 = sim.energy().total();
  SedovRun out;
  out.t_s = std::sqrt(std::pow(R_target, 5) * exact.alpha() * rho0 / E);
  sim.advanceTo(out.t_s);
  out.t_s = sim.time();
  out.R_exact = exact.shockRadius(out.t_s);
  out.energy_drift = (sim.energy().total() - E0) / E0;
  out.particles = sim.particles().n_real;
  out.steps = sim.stepCount();
  // Shells of width dx: mean density, overall and in two 30° cones.
  const auto& P = sim.particles();
  test_support::DensityShells all(cells_per_metre, dx), axis(cells_per_metre, dx),
      equator(cells_per_metre, dx);
  double l1 = 0.0, mass_ref = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double d = P.x[i].norm();
    const double angle_from_axis = std::atan2(P.x[i].x(), std::abs(P.x[i].y()));  // 0 on the axis
    all.add(d, P.rho[i]);
    if (angle_from_axis < std::numbers::pi / 6) axis.add(d, P.rho[i]);
    if (angle_from_axis > std::numbers::pi / 3) equator.add(d, P.rho[i]);
    if (d < 1.2 * out.R_exact) {
      const double ring_volume = P.m[i] / P.rho[i];  // 2π r A
      l1 += std::abs(P.rho[i] - exact.at(d, out.t_s).rho) * ring_volume;
      mass_ref += rho0 * ring_volume;
    }
  }
  out.l1_density = l1 / mass_ref;
  out.R_peak = all.densest(&out.rho_peak);
  out.R_axis = axis.densest();
  out.R_equator = equator.densest();
  return out;
}

}  // namespace

TEST(Verification, SedovBlastInRzMatchesSelfSimilarSolution) {
  const char* env = std::getenv("UNDEX_SEDOV_CELLS");
  const SedovRun s = runSedov(env ? std::atoi(env) : 60, 0.7);
  std::printf(
      "Sedov r-z: %zu particles, %ld steps, t = %.4f s; R exact %.4f m, densest shell at %.4f m "
      "(axis cone %.4f, equator cone %.4f), peak density %.3f (exact jump 6), L1(rho)/rho0 %.4f, "
      "energy drift %.2e\n",
      s.particles, s.steps, s.t_s, s.R_exact, s.R_peak, s.R_axis, s.R_equator, s.rho_peak,
      s.l1_density, s.energy_drift);
  RecordProperty("shock_radius_error", std::to_string(s.R_peak / s.R_exact - 1.0));
  const double h = 1.3 / 60.0;
  // The densest shell sits behind the exact front: SPH spreads the jump over the kernel support
  // (2h) and the exact density falls steeply behind it (to half the jump at 0.9 R); measured
  // −3.6 % here, in the axis cone (the equator's −1.2 %; shells of width dx: ±1.2 % at 60; −1.2 %
  // and −2.4 % at 90 cells/m before the fluid rings within 2h of the axis took the compatible
  // axial force, sph/geometry.hpp). Bound: 2h/R = 6.2 %. A missing or doubled hoop term changes
  // the blast's law (R ∝ t^(1/2) without it): tens of percent.
  EXPECT_LT(std::abs(s.R_peak / s.R_exact - 1.0), 2.0 * h / s.R_exact);
  // Spherical symmetry in r–z: the front along the axis (where the rings are thinnest and the
  // ghosts across the axis matter) and along the equator agree to two shells (2 dx; measured 1
  // here, the axis behind, since the fluid rings within 2h of the axis take the compatible axial
  // force, the one change between the two; 0 here and 1 at 90 cells/m with the area form there,
  // which heated fluid on the axis in a frame-dependent way, test_axisymmetric.cpp).
  EXPECT_LE(std::abs(s.R_axis - s.R_equator), 2.0 / 60.0 + 1e-12);
  // The peak density: 3.60 here (3.67 with the area form near the axis, 4.25 at 90 cells/m with
  // it), towards the exact 6; a kernel's width of smearing at 42 particles per radius keeps it
  // above half the jump (3).
  EXPECT_GT(s.rho_peak, 3.0);
  EXPECT_LT(s.rho_peak, 6.0 * 1.05);  // never above the jump (+5 % for the SPH overshoot)
  // Energy exact in continuous time (compatible hoop terms); the time error of 585 steps
  // through the hot core: −1.1e-3 measured (−5.3e-4 at 90 cells/m, before), bound 2e-3 (the
  // plane-strain guard's stable range reaches 7e-4 over runs with fewer steps).
  EXPECT_LT(std::abs(s.energy_drift), 2e-3);
}
