// The cell grid's neighbour search against brute force, in 2D and 3D: every pair closer than
// the cell size is visited exactly once by the half stencil, stripes of rows two apart touch
// disjoint particles (what lets the pair loop run them in parallel), and forEachNear finds every
// particle within one cell size of a point.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "sph/grid.hpp"

namespace undex {
namespace {

template <int Dim>
std::vector<Vec<Dim>> randomPoints(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec<Dim>> x(n);
  for (auto& p : x)
    for (int d = 0; d < Dim; ++d) p[d] = u(rng) * (d == 0 ? 1.0 : 0.7);  // not a cube
  return x;
}

template <int Dim>
void checkAgainstBruteForce(std::size_t n, double cell) {
  const auto x = randomPoints<Dim>(n, 7u + Dim);
  CellGrid<Dim> grid;
  grid.build(x, n, cell);
  const auto& order = grid.order();
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  std::size_t visits = 0;
  // Stripes of two rows, even then odd, as the pair loop runs them.
  const std::int64_t stripes = (grid.rows() + 1) / 2;
  for (std::int64_t phase = 0; phase < 2; ++phase) {
    std::vector<int> owner(n, -1);  // stripe that touched each particle in this phase
    for (std::int64_t s = phase; s < stripes; s += 2)
      grid.forEachSlotPair(2 * s, 2 * s + 2, nullptr, [&](std::uint32_t k, std::uint32_t l) {
        const std::uint32_t i = order[k], j = order[l];
        for (std::uint32_t p : {i, j}) {
          EXPECT_TRUE(owner[p] == -1 || owner[p] == s) << "stripes " << owner[p] << " and " << s;
          owner[p] = static_cast<int>(s);
        }
        ++visits;
        if ((x[i] - x[j]).norm() < cell) seen.insert({std::min(i, j), std::max(i, j)});
      });
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> truth;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if ((x[i] - x[j]).norm() < cell) truth.insert({i, j});
  EXPECT_EQ(seen, truth);
  EXPECT_GT(truth.size(), n);  // dense enough that the test means something
  // Each unordered slot pair at most once: visits ≤ n(n−1)/2 and no pair twice (set sizes).
  std::set<std::pair<std::uint32_t, std::uint32_t>> all;
  grid.forEachSlotPair(0, grid.rows(), nullptr, [&](std::uint32_t k, std::uint32_t l) {
    EXPECT_TRUE(all.insert({std::min(k, l), std::max(k, l)}).second) << "pair visited twice";
  });
  EXPECT_EQ(all.size(), visits);

  // forEachNear: everything within one cell size of a few points.
  for (std::size_t q = 0; q < 20; ++q) {
    const Vec<Dim>& p = x[q * 37 % n];
    std::set<std::size_t> near, want;
    grid.forEachNear(p, [&](std::size_t j) {
      if ((x[j] - p).norm() < cell) near.insert(j);
    });
    for (std::size_t j = 0; j < n; ++j)
      if ((x[j] - p).norm() < cell) want.insert(j);
    EXPECT_EQ(near, want);
  }
}

TEST(CellGrid, HalfStencilFindsEveryPairOnceIn2D) {
  checkAgainstBruteForce<2>(1500, 0.08);
}
TEST(CellGrid, HalfStencilFindsEveryPairOnceIn3D) {
  checkAgainstBruteForce<3>(3000, 0.15);
}

// 3D: the stripes run over the axis with the most cells, so that a thin slab (here 2 cells
// thick in z, 20 long in x) still has 10 stripes for the threads, not 1; the pairs stay exact.
TEST(CellGrid, RowsRunAlongTheLongestAxisIn3D) {
  std::mt19937 rng(11u);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<3>> x(2000);
  for (auto& p : x) p = Vec<3>(u(rng), 0.5 * u(rng), 0.099 * u(rng));
  CellGrid<3> grid;
  grid.build(x, x.size(), 0.05);
  EXPECT_EQ(grid.rows(), 20);  // cells along x: floor(max x / 0.05) + 1
  std::size_t close = 0, found = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) close += (x[i] - x[j]).norm() < 0.05;
  grid.forEachSlotPair(0, grid.rows(), nullptr, [&](std::uint32_t k, std::uint32_t l) {
    found += (x[grid.order()[k]] - x[grid.order()[l]]).norm() < 0.05;
  });
  EXPECT_EQ(found, close);
  EXPECT_GT(close, x.size());
}

// The parallel counting sort (two threads here) leaves every cell's particles in the same order
// as the serial one, with and without the id key, in 2D and 3D: the pair loop's order, and with it
// every result, does not depend on the thread count. 40 000 random points (above the parallel
// sort's 20 000) in cells of ~14 points (2D) / ~10 (3D), so that 2 × cells ≤ particles.
template <int Dim>
void checkParallelSortMatchesSerial(double cell) {
  const std::size_t n = 40000;
  const int threads_before = omp_get_max_threads();
  const auto x = randomPoints<Dim>(n, 3u + Dim);
  std::vector<int> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = int((i * 7919) % n);  // a permutation
  for (const int* k : {static_cast<const int*>(nullptr), static_cast<const int*>(key.data())}) {
    typename CellGrid<Dim>::Layout layout;
    layout.key = k;
    CellGrid<Dim> serial, parallel;
    omp_set_num_threads(1);
    serial.build(x, n, cell, layout);
    omp_set_num_threads(2);
    parallel.build(x, n, cell, layout);
    ASSERT_LE(2 * parallel.cellCount(), n) << "the parallel sort would decline";
    EXPECT_EQ(parallel.order(), serial.order());
    ASSERT_EQ(parallel.cellCount(), serial.cellCount());
    for (std::size_t c = 0; c <= serial.cellCount(); ++c)
      ASSERT_EQ(parallel.cellBegin(c), serial.cellBegin(c)) << c;
    EXPECT_GT(parallel.bytes(), serial.bytes());  // it did take the parallel path
  }
  omp_set_num_threads(threads_before);
}
// dilateCells, which tells the pair loop's gather which slots a pair can reach: a cell is marked
// exactly where a particle of a marked cell lies in its 3^Dim block (forEachNear's cells, checked
// from every particle), and every pair the half stencil visits with the marks as its active cells
// has both particles in marked cells of the dilation (what gatherSlots relies on to leave the other
// slots ungathered). Active cells: those of ~3 % of the particles, picked at random.
template <int Dim>
void checkDilation(double cell) {
  const std::size_t n = 3000;
  const auto x = randomPoints<Dim>(n, 5u + Dim);
  CellGrid<Dim> grid;
  grid.build(x, n, cell);
  const std::size_t ncell = grid.cellCount();
  std::vector<std::size_t> cell_of(n);  // particle → cell
  for (std::size_t c = 0; c < ncell; ++c)
    for (std::uint32_t k = grid.cellBegin(c); k < grid.cellBegin(c + 1); ++k)
      cell_of[grid.order()[k]] = c;
  std::mt19937 rng(17u + Dim);
  std::vector<unsigned char> active(ncell, 0), needed(ncell, 7);
  for (std::size_t q = 0; q < n / 32; ++q) active[cell_of[rng() % n]] = 1;
  grid.dilateCells(active.data(), needed.data());
  std::size_t marked = 0, checked = 0;
  for (std::size_t c = 0; c < ncell; ++c) {
    ASSERT_TRUE(needed[c] == 0 || needed[c] == 1);
    marked += needed[c];
  }
  for (std::size_t i = 0; i < n; ++i) {
    bool near_active = false;
    grid.forEachNear(x[i], [&](std::size_t j) { near_active |= active[cell_of[j]] != 0; });
    EXPECT_EQ(needed[cell_of[i]], near_active ? 1 : 0) << "particle " << i;
    ++checked;
  }
  std::size_t visited = 0;
  grid.forEachSlotPair(0, grid.rows(), active.data(), [&](std::uint32_t k, std::uint32_t l) {
    EXPECT_TRUE(needed[cell_of[grid.order()[k]]] && needed[cell_of[grid.order()[l]]]);
    ++visited;
  });
  EXPECT_GT(visited, 0u);
  EXPECT_GT(marked, 0u);
  EXPECT_LT(marked, ncell);  // not everything: the dilation is local
  EXPECT_EQ(checked, n);
}
TEST(CellGrid, DilatedActiveCellsHoldEveryPairTheSkippingLoopVisits) {
  checkDilation<1>(0.01);
  checkDilation<2>(0.05);
  checkDilation<3>(0.15);
}

TEST(CellGrid, ParallelSortIsTheSerialOneIn2D) {
  checkParallelSortMatchesSerial<2>(0.03);
}
TEST(CellGrid, ParallelSortIsTheSerialOneIn3D) {
  checkParallelSortMatchesSerial<3>(0.1);
}

// The pair loop's skip of a neighbour cell out of a slot's reach (CellGrid::CellBox::reaches,
// with the reach support·½(h_k + the cell's largest h)): the pairs within support·h_kl it keeps
// are every such pair of brute force, with smoothing lengths from h0 to 2 h0 and cells of 2 h_max
// (an expanded charge's h sets the cell size for all). It fails with the slot's own h for the
// reach (a neighbour of larger h missed; checked). Not vacuous: many slot–cell visits are skipped
// (measured 21 % in 1D, 30 % in 2D, 40 % in 3D).
template <int Dim>
void checkReachSkip(std::size_t n, double h0) {
  const auto x = randomPoints<Dim>(n, 11u + Dim);
  std::mt19937 rng(5u + Dim);
  std::uniform_real_distribution<double> u(1.0, 2.0);
  std::vector<double> h(n);
  for (double& hi : h) hi = h0 * u(rng);
  const double h_max = *std::max_element(h.begin(), h.end());
  CellGrid<Dim> grid;
  grid.build(x, n, 2.0 * h_max);
  const auto& order = grid.order();
  std::vector<double> cell_h_max(grid.cellCount(), 0.0);
  for (std::size_t c = 0; c < grid.cellCount(); ++c)
    for (std::uint32_t k = grid.cellBegin(c); k < grid.cellBegin(c + 1); ++k)
      cell_h_max[c] = std::max(cell_h_max[c], h[order[k]]);
  auto inside = [&](std::uint32_t i, std::uint32_t j) {
    const double supp = 2.0 * (0.5 * (h[i] + h[j]));
    return (x[i] - x[j]).squaredNorm() < supp * supp;
  };
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  std::size_t visits = 0, skipped = 0;
  grid.forEachCellPair(0, grid.rows(), nullptr, [&](const typename CellGrid<Dim>::CellPair& c) {
    for (std::uint32_t k = c.a0; k < c.a1; ++k) {
      const std::uint32_t i = order[k];
      if (!c.same) {
        ++visits;
        if (!c.box.reaches(x[i], 2.0 * (0.5 * (h[i] + cell_h_max[c.b])))) {
          ++skipped;
          continue;
        }
      }
      for (std::uint32_t l = c.same ? k + 1 : c.b0; l < c.b1; ++l)
        if (inside(i, order[l])) seen.insert({std::min(i, order[l]), std::max(i, order[l])});
    }
  });
  std::set<std::pair<std::uint32_t, std::uint32_t>> truth;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (inside(i, j)) truth.insert({i, j});
  EXPECT_EQ(seen, truth);
  EXPECT_GT(truth.size(), 2 * n);
  EXPECT_GT(double(skipped), 0.15 * double(visits));
  std::printf("%dD: %zu of %zu slot-cell visits skipped\n", Dim, skipped, visits);
}
TEST(CellGrid, ReachSkipKeepsEveryPairWithinTheSupport) {
  checkReachSkip<1>(400, 0.004);
  checkReachSkip<2>(3000, 0.02);
  checkReachSkip<3>(4000, 0.06);
}

}  // namespace
}  // namespace undex
