// MPI domain decomposition against one process (parallel/decomposition.hpp). Run under mpirun
// with 1–4 ranks (tests/mpi/CMakeLists.txt); every rank also runs the one-process reference, so
// each test compares the distributed run with the serial solver on the same machine.
//
// What is checked, at every step: the particle count summed over the ranks stays the scene's,
// and total mass, momentum and energy agree with the one-process run; at the end every id is
// present exactly once, with its own mass, and every particle's state agrees with the
// one-process run: bit for bit, since the decomposition reproduces the one-process grid and the
// order of every particle's pair sums; only the totals, summed in another order (each rank's
// particles, then the ranks), differ by round-off. Their bound is a few orders above what was
// measured and far below what a lost or wrong halo particle does (a missing neighbour changes a
// density rate by about 1/N_neighbours).
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include "case/presets.hpp"
#include "parallel/communicator.hpp"
#include "sph/simulation.hpp"

using namespace undex;

namespace {

// Per-particle state by id, gathered from every rank to all (the tests are small).
template <int Dim>
struct ById {
  std::vector<int> count;  // how many ranks hold each id (1 when nothing is lost or duplicated)
  std::vector<double> m;
  std::vector<Vec<Dim>> x, v;
  std::vector<double> rho, e, eps_p;
};

template <int Dim>
ById<Dim> gatherById(const Simulation<Dim>& sim, std::size_t n_ids) {
  const auto& P = sim.particles();
  const auto& comm = sim.communicator();
  // One record per particle: id, m, x, v, rho, e, eps_p as doubles.
  constexpr int kRec = 1 + 1 + 2 * Dim + 3;
  std::vector<double> local;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    local.push_back(P.id[i]);
    local.push_back(P.m[i]);
    for (int d = 0; d < Dim; ++d) local.push_back(P.x[i][d]);
    for (int d = 0; d < Dim; ++d) local.push_back(P.v[i][d]);
    local.push_back(P.rho[i]), local.push_back(P.e[i]), local.push_back(P.eps_p[i]);
  }
  std::vector<double> all = local;
  if (comm.distributed()) {
    const auto counts = comm.allGather(static_cast<long>(local.size()));
    std::vector<int> c(counts.begin(), counts.end()), displ(c.size(), 0);
    for (std::size_t r = 1; r < c.size(); ++r) displ[r] = displ[r - 1] + c[r - 1];
    all.resize(std::size_t(displ.back() + c.back()));
    MPI_Allgatherv(local.data(), int(local.size()), MPI_DOUBLE, all.data(), c.data(), displ.data(),
                   MPI_DOUBLE, MPI_COMM_WORLD);
  }
  ById<Dim> b;
  b.count.assign(n_ids, 0);
  b.m.assign(n_ids, 0), b.rho.assign(n_ids, 0), b.e.assign(n_ids, 0), b.eps_p.assign(n_ids, 0);
  b.x.assign(n_ids, Vec<Dim>::Zero()), b.v.assign(n_ids, Vec<Dim>::Zero());
  for (std::size_t k = 0; k + kRec <= all.size(); k += kRec) {
    const auto id = static_cast<std::size_t>(all[k]);
    if (id >= n_ids) continue;
    ++b.count[id];
    b.m[id] = all[k + 1];
    for (int d = 0; d < Dim; ++d) b.x[id][d] = all[k + 2 + d], b.v[id][d] = all[k + 2 + Dim + d];
    b.rho[id] = all[k + 2 + 2 * Dim], b.e[id] = all[k + 3 + 2 * Dim];
    b.eps_p[id] = all[k + 4 + 2 * Dim];
  }
  return b;
}

long globalCount(const parallel::Communicator& comm, std::size_t local) {
  long n = 0;
  for (long c : comm.allGather(static_cast<long>(local))) n += c;
  return n;
}

struct Agreement {
  double energy = 0, momentum = 0, x = 0, v = 0, rho = 0, e = 0, eps_p = 0;
};

// Runs `steps` steps of the scene on one process and distributed, comparing as the file's comment
// says; returns the largest differences (relative to the scales named in each field's use).
template <int Dim>
Agreement compareWithOneProcess(const std::vector<Material>& mats, const Numerics& num,
                                const InitialParticles<Dim>& init, const DetonationSetup<Dim>& det,
                                int steps) {
  Simulation<Dim> ref(mats, num, init, det);
  Simulation<Dim> dist(mats, num, init, det, parallel::Communicator::world());
  const auto& comm = dist.communicator();
  const std::size_t n0 = init.x.size();
  const double E0 = ref.energy().magnitude_J;
  Agreement a;
  for (int s = 0; s < steps; ++s) {
    ref.step();
    dist.step();
    EXPECT_EQ(globalCount(comm, dist.particles().n_real), long(n0)) << "step " << s;
    a.energy = std::max(a.energy, std::abs(dist.energy().total() - ref.energy().total()) / E0);
    double p_scale = 0.0;
    for (std::size_t i = 0; i < ref.particles().n_real; ++i)
      p_scale += ref.particles().m[i] * ref.particles().v[i].norm();
    a.momentum = std::max(a.momentum, (dist.momentum() - ref.momentum()).norm() / p_scale);
  }
  const ById<Dim> d = gatherById(dist, n0), r = gatherById(ref, n0);
  double v_scale = 0.0, e_scale = 0.0;
  for (std::size_t id = 0; id < n0; ++id)
    v_scale = std::max(v_scale, r.v[id].norm()), e_scale = std::max(e_scale, std::abs(r.e[id]));
  long lost = 0, duplicated = 0, wrong_mass = 0;
  for (std::size_t id = 0; id < n0; ++id) {
    lost += d.count[id] == 0;
    duplicated += d.count[id] > 1;
    wrong_mass += d.m[id] != r.m[id];
    a.x = std::max(a.x, (d.x[id] - r.x[id]).norm() / num.dx_m);
    a.v = std::max(a.v, (d.v[id] - r.v[id]).norm() / v_scale);
    a.rho = std::max(a.rho, std::abs(d.rho[id] - r.rho[id]) / r.rho[id]);
    a.e = std::max(a.e, std::abs(d.e[id] - r.e[id]) / e_scale);
    a.eps_p = std::max(a.eps_p, std::abs(d.eps_p[id] - r.eps_p[id]));
  }
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(duplicated, 0);
  EXPECT_EQ(wrong_mass, 0) << "a particle's mass changed on its way between ranks";
  EXPECT_EQ(dist.stepCount(), ref.stepCount());
  if (comm.rank() == 0)
    std::printf(
        "%d ranks, %zu particles, %d steps, %ld rebalances, %zu halo copies on rank 0: largest "
        "differences from one process: energy %.2e, momentum %.2e, x %.2e dx, v %.2e, rho %.2e, "
        "e %.2e, eps_p %.2e\n",
        comm.size(), n0, steps, dist.rebalanceCount(), dist.haloCount(), a.energy, a.momentum, a.x,
        a.v, a.rho, a.e, a.eps_p);
  return a;
}

// A TNT disc in water under a steel plate, half model (mirror plane x = 0, x ≤ 0 kept).
InitialParticles<2> halfModelScene(double dx, bool axisymmetric) {
  InitialParticles<2> init;
  const double R_charge = 0.015, R_water = 0.08, plate_y0 = 0.025, plate_t = 4 * dx;
  for (double x = 0.5 * dx; x < R_water; x += dx)
    for (double y = -R_water + 0.5 * dx; y < R_water; y += dx) {
      const double r = std::hypot(x, y);
      const bool plate = y > plate_y0 && y < plate_y0 + plate_t;
      if (r >= R_water && !plate) continue;
      const int mat = r < R_charge ? 0 : plate ? 2 : 1;
      init.x.push_back(Vec2(axisymmetric ? x : -x, y));
      init.v.push_back(Vec2::Zero());
      init.volume.push_back(dx * dx);
      init.mat.push_back(mat);
      init.body.push_back(mat);
    }
  return init;
}

std::vector<Material> tntWaterSteel() {
  return {materialPreset("tnt"), materialPreset("water"), materialPreset("steel")};
}

Numerics halfModelNumerics(bool axisymmetric) {
  Numerics num;
  num.dx_m = 2.5e-3;
  // r–z: the axis r = 0 (kept side r ≥ 0); plane strain: the half model's plane x = 0 (x ≤ 0).
  num.symmetry = {SymmetryPlane{0, 0.0, axisymmetric}};
  if (axisymmetric) num.geometry = GeometryKind::Axisymmetric;
  // Off unless a test says so, so that each test checks the rest of the pair loop on its own.
  num.skip_quiescent = false;
  return num;
}

DetonationSetup<2> chargeCentre() {
  DetonationSetup<2> det;
  det.mode = Detonation::Mode::Programmed;
  det.point = Vec2(0.0, -0.005);
  return det;
}

// Every particle's state bit for bit: the ranks bin into the one-process grid, receive whole
// cells, order each cell by id and count stripes on the same lattice, so each particle sums the
// same pairs in the same order. Only the totals (energy, momentum) are summed in another order
// (each rank's particles, then the ranks): measured ≤ 3.6e-15 after 120 steps on 2–4 ranks.
void expectRoundOff(const Agreement& a) {
  EXPECT_LT(a.energy, 1e-12);
  EXPECT_LT(a.momentum, 1e-12);
  EXPECT_EQ(a.x, 0.0);
  EXPECT_EQ(a.v, 0.0);
  EXPECT_EQ(a.rho, 0.0);
  EXPECT_EQ(a.e, 0.0);
  EXPECT_EQ(a.eps_p, 0.0);
}

}  // namespace

// Plane strain, half model: charge, water and a steel plate whose strength, failure and
// artificial stress all cross rank boundaries, and mirror ghosts of halo particles.
TEST(Distributed, PlaneStrainHalfModelMatchesOneProcessToRoundOff) {
  const Numerics num = halfModelNumerics(false);
  expectRoundOff(compareWithOneProcess<2>(tntWaterSteel(), num, halfModelScene(num.dx_m, false),
                                          chargeCentre(), 120));
}

// The default quiescent skip (numerics.skip_quiescent) drops the pairs of cells in which every
// particle is at rest; which those are depends on the cells, so the ranks bin into the grid one
// process would build and receive whole cells as halos (Decomposition::CellLattice). Before that
// the runs differed by 1e-10 (x in dx) after 120 steps: the size of the dropped terms; now by
// round-off like the rest.
TEST(Distributed, QuiescentSkipMatchesOneProcessToRoundOff) {
  Numerics num = halfModelNumerics(false);
  num.skip_quiescent = true;
  expectRoundOff(compareWithOneProcess<2>(tntWaterSteel(), num, halfModelScene(num.dx_m, false),
                                          chargeCentre(), 120));
}

// r–z: the axis ghosts of halo particles, ring masses and hoop terms across ranks.
TEST(Distributed, AxisymmetricMatchesOneProcessToRoundOff) {
  const Numerics num = halfModelNumerics(true);
  expectRoundOff(compareWithOneProcess<2>(tntWaterSteel(), num, halfModelScene(num.dx_m, true),
                                          chargeCentre(), 120));
}

// The batched (vector) pair loop and the quadratic solid gradient, whose fits need halos out to
// 4 h (a halo particle's own fit).
TEST(Distributed, VectorLoopMatchesOneProcessToRoundOff) {
  Numerics num = halfModelNumerics(false);
  num.pair_kernel = PairKernel::Vector;
  expectRoundOff(compareWithOneProcess<2>(tntWaterSteel(), num, halfModelScene(num.dx_m, false),
                                          chargeCentre(), 60));
}

TEST(Distributed, QuadraticSolidGradientMatchesOneProcessToRoundOff) {
  Numerics num = halfModelNumerics(false);
  num.solid_gradient = SolidGradient::Quadratic;
  expectRoundOff(compareWithOneProcess<2>(tntWaterSteel(), num, halfModelScene(num.dx_m, false),
                                          chargeCentre(), 60));
}

// 3D: an octant (three mirror planes) of a TNT sphere in water.
TEST(Distributed, ThreeDimensionalOctantMatchesOneProcessToRoundOff) {
  Numerics num;
  num.dx_m = 5e-3;
  num.geometry = GeometryKind::ThreeD;
  num.skip_quiescent = false;
  for (int a = 0; a < 3; ++a) num.symmetry.push_back(SymmetryPlane{a, 0.0, true});
  InitialParticles<3> init;
  const double dx = num.dx_m, R_charge = 0.015, R_water = 0.05;
  for (double x = 0.5 * dx; x < R_water; x += dx)
    for (double y = 0.5 * dx; y < R_water; y += dx)
      for (double z = 0.5 * dx; z < R_water; z += dx) {
        const double r = std::sqrt(x * x + y * y + z * z);
        if (r >= R_water) continue;
        init.x.push_back(Vec3(x, y, z));
        init.v.push_back(Vec3::Zero());
        init.volume.push_back(dx * dx * dx);
        init.mat.push_back(r < R_charge ? 0 : 1);
        init.body.push_back(r < R_charge ? 0 : 1);
      }
  DetonationSetup<3> det;
  det.mode = Detonation::Mode::Instantaneous;
  expectRoundOff(compareWithOneProcess<3>({materialPreset("tnt"), materialPreset("water")}, num,
                                          init, det, 40));
}

// Migration: a water block moving at 2 km/s through the cuts with rebalancing off (the cuts stay
// where the first partition put them), so particles must move between ranks every few steps; a
// compressed half (1 % above ρ0) sends a pressure wave through it, so that the pairs across the
// cuts carry real forces.
TEST(Distributed, ParticlesMigrateAcrossFixedCuts) {
  Numerics num = halfModelNumerics(false);
  num.symmetry.clear();
  num.rebalance_imbalance = 1e9;
  InitialParticles<2> init;
  const double dx = num.dx_m, rho0 = materialPreset("water").density0_kg_m3;
  for (double x = 0.5 * dx; x < 0.05; x += dx)
    for (double y = 0.5 * dx; y < 0.05; y += dx) {
      init.x.push_back(Vec2(x, y));
      init.v.push_back(Vec2(2000.0, 500.0));
      init.volume.push_back(dx * dx);
      init.rho.push_back(x < 0.025 ? 1.01 * rho0 : rho0);
      init.e.push_back(materialPreset("water").e0_J_kg);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  Simulation<2> probe({materialPreset("water")}, num, init, {}, parallel::Communicator::world());
  const Agreement a =
      compareWithOneProcess<2>({materialPreset("water")}, num, init, DetonationSetup<2>{}, 150);
  expectRoundOff(a);
  // The particles did cross: count them in a run of its own.
  for (int s = 0; s < 150; ++s) probe.step();
  long moved = 0;
  for (long m : probe.communicator().allGather(probe.migratedCount())) moved += m;
  // Ranks whose region the block has left end up empty: that path runs too.
  if (probe.communicator().distributed()) {
    EXPECT_GT(moved, 100);
    EXPECT_EQ(probe.rebalanceCount(), 1);  // the first partition only
  }
}

// The halo is complete: after the exchange, every particle within the kernel support of one of
// this rank's particles is among its real or halo particles (brute force over the whole scene).
TEST(Distributed, HalosHoldEveryNeighbourWithinReach) {
  const auto comm = parallel::Communicator::world();
  Numerics num = halfModelNumerics(false);
  num.symmetry.clear();
  const InitialParticles<2> init = halfModelScene(num.dx_m, false);
  Simulation<2> sim(tntWaterSteel(), num, init, chargeCentre(), comm);
  if (!comm.distributed()) GTEST_SKIP() << "one rank: no halos";
  Particles<2> P = sim.particles();  // a copy: the test appends halos itself
  const double reach = 2.0 * 1.3 * num.dx_m * 1.5;
  parallel::Decomposition<2> dec(comm);
  std::vector<double> w(P.n_real, 1.0);
  dec.rebalance(P, w);
  const std::size_t nr = P.n_real;
  const std::size_t nh = dec.appendHalos(P, reach, 0.0);
  // Halo copies carry only what the pair loop reads (not the id): find them by position, which
  // at t = 0 is the scene's bit for bit.
  std::map<std::pair<double, double>, std::size_t> index_of;
  for (std::size_t j = 0; j < init.x.size(); ++j) index_of[{init.x[j][0], init.x[j][1]}] = j;
  std::vector<char> have(init.x.size(), 0);
  for (std::size_t i = 0; i < nr + nh; ++i) have[index_of.at({P.x[i][0], P.x[i][1]})] = 1;
  long missing = 0;
  for (std::size_t i = 0; i < nr; ++i)
    for (std::size_t j = 0; j < init.x.size(); ++j)
      if ((init.x[j] - P.x[i]).norm() < reach && !have[j]) ++missing;
  EXPECT_EQ(missing, 0);
  EXPECT_GT(nh, 0u);
}

// Repeated distributed runs are bit-identical (collectives combine in rank order, the
// decomposition orders its arrivals by rank).
TEST(Distributed, RepeatedRunsAreBitIdentical) {
  const auto comm = parallel::Communicator::world();
  const Numerics num = halfModelNumerics(false);
  const auto init = halfModelScene(num.dx_m, false);
  Simulation<2> a(tntWaterSteel(), num, init, chargeCentre(), comm);
  Simulation<2> b(tntWaterSteel(), num, init, chargeCentre(), comm);
  for (int s = 0; s < 40; ++s) a.step(), b.step();
  const auto A = gatherById(a, init.x.size()), B = gatherById(b, init.x.size());
  long differ = 0;
  for (std::size_t id = 0; id < init.x.size(); ++id)
    differ +=
        A.x[id] != B.x[id] || A.v[id] != B.v[id] || A.rho[id] != B.rho[id] || A.e[id] != B.e[id];
  EXPECT_EQ(differ, 0);
  EXPECT_EQ(a.energy().total(), b.energy().total());
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Only rank 0 prints gtest's report; every rank runs every test (the collectives need them all).
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS();
  // One verdict for all ranks: a failure on any rank fails the run.
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed;
}
