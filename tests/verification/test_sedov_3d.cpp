// Sedov–Taylor point blast in 3D (issue 13, verification 1): the r–z test's ideal gas (γ = 1.4,
// ρ0 = 1 kg/m³, cold, E = 1 J at the origin) on a cubic lattice, against the exact self-similar
// solution (src/verification/exact/sedov.hpp, Kamm & Timmes 2007). An octant model: the planes
// x = 0, y = 0 and z = 0 are mirrors and the kept octant holds E/8. The same solver as plane
// strain and r–z (Simulation<3>): 3D kernel normalisation, 3D cell grid and stencil, mirror
// ghosts on all three axes.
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

struct Sedov3dRun {
  double t_s = 0.0, R_exact = 0.0;
  double R_peak = 0.0, rho_peak = 0.0;  // densest shell (width dx) and its mean density
  double R_axis = 0.0;                  // densest shell within 30° of the z axis
  double R_diagonal = 0.0;              // and within 15° of the lattice diagonal (1,1,1)
  double energy_drift = 0.0;            // (E − E0)/E0
  double mass_error = 0.0;              // (M − M0)/M0
  std::size_t particles = 0;
  long steps = 0;
};

Sedov3dRun runSedov3d(int cells_per_metre, double R_target) {
  const double dx = 1.0 / cells_per_metre, extent = 1.0, gamma = 1.4, rho0 = 1.0, E = 1.0;
  const exact::SedovSolution exact(3, gamma, E, rho0);
  Material gas = verification::gas("ideal_gas", gamma);
  gas.density0_kg_m3 = rho0;
  gas.e0_J_kg = 1e-5;  // cold: the shock at Mach ~300, the standard case (as in r–z)
  Numerics num;
  num.dx_m = dx;
  num.symmetry = {SymmetryPlane{0, 0.0, true}, SymmetryPlane{1, 0.0, true},
                  SymmetryPlane{2, 0.0, true}};
  num.density_weighted_stress = false;  // one material: each particle's own pressure (r–z test)
  InitialParticles<3> init;
  for (double x = 0.5 * dx; x < extent; x += dx)
    for (double y = 0.5 * dx; y < extent; y += dx)
      for (double z = 0.5 * dx; z < extent; z += dx) {
        if (std::sqrt(x * x + y * y + z * z) >= extent) continue;
        init.x.push_back(Vec<3>(x, y, z));
        init.volume.push_back(dx * dx * dx);
        init.mat.push_back(0);
        init.body.push_back(0);
      }
  // E/8 as internal energy of the particles within r_dep = 0.067 m of the origin (the r–z test's
  // fixed physical radius, ≈ R/10), uniform e.
  const double r_dep = 0.067;
  double m_dep = 0.0;
  for (const Vec<3>& x : init.x)
    if (x.norm() < r_dep) m_dep += rho0 * dx * dx * dx;
  init.e.assign(init.x.size(), gas.e0_J_kg);
  init.rho.assign(init.x.size(), rho0);
  for (std::size_t k = 0; k < init.x.size(); ++k)
    if (init.x[k].norm() < r_dep) init.e[k] += E / 8.0 / m_dep;
  Simulation<3> sim({gas}, num, init);
  const double E0 = sim.energy().total();
  double M0 = 0.0;
  for (std::size_t i = 0; i < sim.particles().n_real; ++i) M0 += sim.particles().m[i];
  Sedov3dRun out;
  out.t_s = std::sqrt(std::pow(R_target, 5) * exact.alpha() * rho0 / E);
  sim.advanceTo(out.t_s);
  out.t_s = sim.time();
  out.R_exact = exact.shockRadius(out.t_s);
  out.energy_drift = (sim.energy().total() - E0) / E0;
  out.particles = sim.particles().n_real;
  out.steps = sim.stepCount();
  const auto& P = sim.particles();
  double M = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) M += P.m[i];
  out.mass_error = (M - M0) / M0;
  test_support::DensityShells all(cells_per_metre, dx), axis(cells_per_metre, dx),
      diag(cells_per_metre, dx);
  const Vec<3> diagonal = Vec<3>::Ones().normalized();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double d = P.x[i].norm();
    all.add(d, P.rho[i]);
    const double cos_axis = P.x[i].z() / d, cos_diag = P.x[i].dot(diagonal) / d;
    if (cos_axis > std::cos(std::numbers::pi / 6)) axis.add(d, P.rho[i]);
    if (cos_diag > std::cos(std::numbers::pi / 12)) diag.add(d, P.rho[i]);
  }
  out.R_peak = all.densest(&out.rho_peak);
  out.R_axis = axis.densest();
  out.R_diagonal = diag.densest();
  return out;
}

}  // namespace

// Where it fails (measured): at 30 cells/m (r_dep 0.067, 0.08, 0.12, 0.134 m) and at 40 (0.1 m)
// the run blows up at step 55-66. Cause: the default continuity, the paper's Eq. 6 (own mass,
// dρ_i/dt = m_i Σ v_ij·∇W), gives a particle the relative rate V_i Σ v_ij·∇W, and a hot-core
// particle expanded ~80× (V_i ≫ its neighbours' V_j, h held at the 2 h0 cap) overshoots below
// zero density in one step. The density floor then holds ρ while the pdV work goes on, e turns
// negative and the ideal gas's sound speed is NaN. Tried: a floor of 1e-9 ρ0 (the same),
// an h cap of 3 h0 (blows up at step 38 / 93); a time-step bound dt ≤ 3 ρ/|dρ/dt| runs through (R
// +2.3 %, energy 6e-4) but takes 6× the steps, as the core's few particles bind it all run; the
// volume form Eq. 3 runs through but puts the front 12-17 % behind. The r-z run, with the same Eq.
// 6, runs through at 20 and 30 cells/m. So this test runs at 45 cells/m, where the core (3 dx
// across r_dep) is resolved enough for Eq. 6; a robust remedy for strongly expanding particles is
// open.
TEST(Verification3d, SedovBlastMatchesSelfSimilarSolution) {
  const char* env = std::getenv("UNDEX_SEDOV3D_CELLS");
  const int cells = env ? std::atoi(env) : 45;
  const Sedov3dRun s = runSedov3d(cells, 0.7);
  std::printf(
      "Sedov 3D: %zu particles, %ld steps, t = %.4f s; R exact %.4f m, densest shell at %.4f m "
      "(z-axis cone %.4f, diagonal cone %.4f), peak density %.3f (exact jump 6), energy drift "
      "%.2e, mass %.1e\n",
      s.particles, s.steps, s.t_s, s.R_exact, s.R_peak, s.R_axis, s.R_diagonal, s.rho_peak,
      s.energy_drift, s.mass_error);
  RecordProperty("shock_radius_error", std::to_string(s.R_peak / s.R_exact - 1.0));
  const double h = 1.3 / cells;
  // The densest shell behind the exact front by less than the kernel support (the r-z test's
  // bound, 2h/R = 8.3 % here); measured 0.7000 against 0.7003 m (within one shell of 1/45 m).
  // A wrong 3D kernel normalisation or a missing mirror image changes the blast's energy and so
  // R ∝ E^(1/5): a 1/8 error in E moves R by 2.6 %, an error of the normalisation by far more.
  EXPECT_LT(std::abs(s.R_peak / s.R_exact - 1.0), 2.0 * h / s.R_exact);
  // Spherical symmetry on a cubic lattice: the front along the z axis (mirror images across
  // three planes) and along the lattice diagonal agree to two shells (measured: the same shell).
  EXPECT_LE(std::abs(s.R_axis - s.R_diagonal), 2.0 / cells + 1e-12);
  // Peak density 3.59 of the exact 6 at 30 particles per radius (r-z: 3.0 at 21, 3.67 at 42):
  // above 2.5, and never above the jump (+5 % for the SPH overshoot).
  EXPECT_GT(s.rho_peak, 2.5);
  EXPECT_LT(s.rho_peak, 6.0 * 1.05);
  // Energy: measured +2.13e-3 (r-z at a similar 30 cells/m: -2.8e-3, at 60: -1.0e-3, the time
  // error of the steps through the hot core); bound 3e-3.
  EXPECT_LT(std::abs(s.energy_drift), 3e-3);
  // Mass: particle masses never change.
  EXPECT_EQ(s.mass_error, 0.0);
}
