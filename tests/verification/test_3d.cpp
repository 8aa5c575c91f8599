// The 3D solver (Simulation<3>) on what plane strain and r–z are tested for: conservation in a
// blast that loads a steel plate (strength, Jaumann rate and radial return with 3 × 3 tensors,
// artificial stress through the principal stresses), and a slab between two mirror planes that
// must stay uniform through its thickness as a plane-strain body does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "case/presets.hpp"
#include "sph/simulation.hpp"

using namespace undex;

// A TNT sphere detonated off-centre in a water sphere with a steel plate above it, no mirror
// planes (so every pair's equal and opposite force is the whole story): mass, the three momentum
// components and the energy, 12 µs (the detonation has run through the charge, the shock has
// crossed the plate).
TEST(Verification3d, BlastConservesMassMomentumEnergy) {
  const Material tnt = materialPreset("tnt"), water = materialPreset("water"),
                 steel = materialPreset("steel");
  const double dx = 2.5e-3, R_charge = 0.0125, R_water = 0.05;
  Numerics num;
  num.dx_m = dx;
  num.skip_quiescent = false;
  InitialParticles<3> init;
  for (double x = -R_water + 0.5 * dx; x < R_water; x += dx)
    for (double y = -R_water + 0.5 * dx; y < R_water; y += dx)
      for (double z = -R_water + 0.5 * dx; z < R_water; z += dx) {
        const Vec<3> p(x, y, z);
        const double d = p.norm();
        if (d >= R_water) continue;
        const bool plate = z > 0.02 && z < 0.0275 && std::abs(x) < 0.035 && std::abs(y) < 0.035;
        init.x.push_back(p);
        init.v.push_back(Vec<3>::Zero());
        init.volume.push_back(dx * dx * dx);
        const int mat = d < R_charge ? 0 : plate ? 2 : 1;
        init.mat.push_back(mat);
        init.body.push_back(mat);
      }
  DetonationSetup<3> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec<3>(0.003, 0.002, -0.001);
  const std::vector<Material> mats = {tnt, water, steel};
  Simulation<3> sim(mats, num, init, det);
  // Masses summed in sorted order, so that the re-sorts of the particle arrays do not change the
  // rounding of the sum: equal to the last bit if no particle's mass changed.
  const auto sortedMass = [&] {
    std::vector<double> m(sim.particles().m.begin(),
                          sim.particles().m.begin() + sim.particles().n_real);
    std::sort(m.begin(), m.end());
    double sum = 0.0;
    for (double mi : m) sum += mi;
    return sum;
  };
  const double m0 = sortedMass();
  const double E0 = sim.energy().total();
  sim.advanceTo(12e-6);
  const auto& P = sim.particles();
  Vec<3> p_scale = Vec<3>::Zero();
  double steel_S = 0.0, steel_eps = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    p_scale += P.m[i] * P.v[i].cwiseAbs();
    if (P.mat[i] == 2) {
      steel_S = std::max(steel_S, P.S[i].norm());
      steel_eps = std::max(steel_eps, P.eps_p[i]);
    }
  }
  const Vec<3> p_rel = sim.momentum().cwiseQuotient(p_scale);
  const double drift = (sim.energy().total() - E0) / E0;
  const double dm = (sortedMass() - m0) / m0;
  std::printf(
      "3D blast: %zu particles, %ld steps; mass %.2e, P/sum(m|v|) (%.2e %.2e %.2e), energy drift "
      "%.2e, KE/E0 %.3f, steel max |S| %.3g Pa, max eps_p %.3g\n",
      P.n_real, sim.stepCount(), dm, p_rel.x(), p_rel.y(), p_rel.z(), drift,
      sim.energy().kinetic_J / E0, steel_S, steel_eps);
  EXPECT_EQ(dm, 0.0);                            // particle masses never change
  EXPECT_GT(sim.energy().kinetic_J / E0, 0.05);  // the blast did move the water
  EXPECT_GT(steel_S, 1e7);                       // and loaded the steel
  // Every pair's forces are equal and opposite and no mirror takes momentum: round-off only
  // (measured ≤ 4e-16 of Σ m|v| per component); 1e-12 leaves room for longer sums, and a missing
  // or one-sided pair term is off by orders more.
  EXPECT_LT(p_rel.cwiseAbs().maxCoeff(), 1e-12);
  // Energy: the pair work matches the force exactly in continuous time; the time error of 122
  // steps through the detonation: measured 3.0e-4 (plane strain and r–z 2.5e-4 … 7e-4 on their
  // blasts), bound 1e-3 as theirs.
  EXPECT_LT(std::abs(drift), 1e-3);
}

namespace {

// A steel flyer (x < 0, 100 m/s) striking a steel target (x > 0) in a tube of width W between the
// mirror planes y = 0 and y = W: plane strain (2D), or the same extruded over 0 < z < d between
// two more mirror planes (3D). Johnson–Cook steel, so the Jaumann rate, the radial return and (in
// 2D) the out-of-plane closure S_zz = −(S_xx + S_yy) all take part. Returns the particles in their
// initial order (by id).
template <int Dim>
struct TubeState {
  std::vector<Vec<Dim>> x, v;
  std::vector<double> p, e;
  std::vector<Mat<Dim>> S;
};
constexpr double kTubeDx = 1e-3;
constexpr int kTubeHalfLength = 20, kTubeWidth = 4, kSlabDepth = 4;  // in particles

template <int Dim>
TubeState<Dim> runImpactTube(double end_time_s) {
  Material steel = materialPreset("steel");
  steel.failure.model = failure::Model::None;
  steel.artificial_stress = false;  // compression only: it would act on nothing
  const double dx = kTubeDx, W = kTubeWidth * dx, d = kSlabDepth * dx;
  Numerics num;
  num.dx_m = dx;
  num.skip_quiescent = false;
  num.sort_interval = 0;
  num.symmetry = {SymmetryPlane{1, 0.0, true}, SymmetryPlane{1, W, false}};
  if constexpr (Dim == 3)
    num.symmetry.insert(num.symmetry.end(),
                        {SymmetryPlane{2, 0.0, true}, SymmetryPlane{2, d, false}});
  InitialParticles<Dim> init;
  for (int i = -kTubeHalfLength; i < kTubeHalfLength; ++i)
    for (int j = 0; j < kTubeWidth; ++j)
      for (int k = 0; k < (Dim == 3 ? kSlabDepth : 1); ++k) {
        Vec<Dim> x = Vec<Dim>::Zero(), v = Vec<Dim>::Zero();
        x[0] = (i + 0.5) * dx, x[1] = (j + 0.5) * dx;
        if constexpr (Dim == 3) x[2] = (k + 0.5) * dx;
        v[0] = i < 0 ? 100.0 : 0.0;
        init.x.push_back(x);
        init.v.push_back(v);
        init.volume.push_back(Dim == 3 ? dx * dx * dx : dx * dx);
        init.mat.push_back(0);
        init.body.push_back(i < 0 ? 0 : 1);
      }
  Simulation<Dim> sim({steel}, num, init);
  sim.advanceTo(end_time_s);
  const auto& P = sim.particles();
  TubeState<Dim> out;
  const std::size_t n = P.n_real;
  out.x.resize(n), out.v.resize(n), out.p.resize(n), out.e.resize(n), out.S.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto id = static_cast<std::size_t>(P.id[i]);
    out.x[id] = P.x[i], out.v[id] = P.v[i], out.p[id] = P.p[i], out.e[id] = P.e[i];
    out.S[id] = P.S[i];
  }
  return out;
}

}  // namespace

// The slab must be a plane-strain body: every layer through its thickness the same to round-off,
// no motion across it. Against the 2D plane-strain run of the same tube the two differ by what
// the 3D kernel summed over the slab's layers does differently from the 2D kernel, not by
// round-off: that comparison has a discretisation tolerance.
TEST(Verification3d, SlabBetweenMirrorsIsAPlaneStrainBody) {
  const double t_end = 2e-6;  // the waves have run 11 mm (of 20) into flyer and target
  const TubeState<3> s3 = runImpactTube<3>(t_end);
  const TubeState<2> s2 = runImpactTube<2>(t_end);
  double p_max = 0.0, v_max = 0.0, S_max = 0.0;
  for (std::size_t i = 0; i < s2.p.size(); ++i) {
    p_max = std::max(p_max, std::abs(s2.p[i]));
    v_max = std::max(v_max, std::abs(s2.v[i].x()));
    S_max = std::max(S_max, s2.S[i].norm());
  }
  double layer_spread = 0.0, vz_max = 0.0;
  // 3D − 2D in L1 over the tube, relative to the 2D field's L1: p, v_x, S_xx and the out-of-plane
  // S_zz (3D: its own component; 2D: the plane-strain closure −(S_xx + S_yy)).
  double dp = 0, p1 = 0, dv = 0, v1 = 0, dsxx = 0, sxx1 = 0, dszz = 0, szz1 = 0;
  for (std::size_t c = 0; c < s2.p.size(); ++c) {
    const std::size_t k0 = c * kSlabDepth;
    for (int k = 0; k < kSlabDepth; ++k) {
      const std::size_t q = k0 + k;
      layer_spread = std::max({layer_spread, std::abs(s3.p[q] - s3.p[k0]) / p_max,
                               std::abs(s3.v[q].x() - s3.v[k0].x()) / v_max,
                               (s3.S[q] - s3.S[k0]).norm() / S_max});
      vz_max = std::max(vz_max, std::abs(s3.v[q].z()) / v_max);
    }
    const double szz_2d = -(s2.S[c](0, 0) + s2.S[c](1, 1));
    dp += std::abs(s3.p[k0] - s2.p[c]), p1 += std::abs(s2.p[c]);
    dv += std::abs(s3.v[k0].x() - s2.v[c].x()), v1 += std::abs(s2.v[c].x());
    dsxx += std::abs(s3.S[k0](0, 0) - s2.S[c](0, 0)), sxx1 += std::abs(s2.S[c](0, 0));
    dszz += std::abs(s3.S[k0](2, 2) - szz_2d), szz1 += std::abs(szz_2d);
  }
  std::printf(
      "slab vs plane strain: p_max %.3g Pa, |S|max %.3g Pa; through the slab: spread %.2e, |v_z| "
      "%.2e; 3D - 2D in L1: p %.3g, v_x %.3g, S_xx %.3g, S_zz %.3g\n",
      p_max, S_max, layer_spread, vz_max, dp / p1, dv / v1, dsxx / sxx1, dszz / szz1);
  EXPECT_GT(S_max, 1e8);  // the steel carries a deviator of yield size (Y = 355 MPa)
  // Through the slab: round-off (measured 1.1e-14 spread, 7.9e-16 |v_z|/|v_x|max). A mirror
  // image with a wrong sign, a missing corner image or a z term in the stencil gives the layers
  // different rates at once, orders above 1e-10.
  EXPECT_LT(layer_spread, 1e-10);
  EXPECT_LT(vz_max, 1e-10);
  // 3D against 2D: the same wave system in two discretisations (the 3D kernel summed over the
  // slab's layers is not the 2D kernel). Measured L1 differences at dx = 1 mm: p 2.8 %, v_x 1.8 %,
  // S_xx and S_zz 4.2 %; at dx = 0.5 mm (same tube in metres) 2.1 / 1.2 / 3.5 %: they shrink with
  // dx, as a discretisation difference does. Bounds 1.5× the measured (4 % for p and v_x, 6 % for
  // the deviator); a wrong 3D out-of-plane stress (3D evolves S_zz, 2D reconstructs it from
  // tr S = 0) or kernel normalisation is off by far more.
  EXPECT_LT(dp / p1, 0.04);
  EXPECT_LT(dv / v1, 0.04);
  EXPECT_LT(dsxx / sxx1, 0.06);
  EXPECT_LT(dszz / szz1, 0.06);
}
