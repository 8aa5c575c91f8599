// Uniform cell grid for neighbour search: cell edge = kernel support (2 h_max), particles binned
// by a counting sort into `order` with `cell_start` offsets. Pairs are visited once each through a
// half stencil, so the pair loop can be pair-symmetric (no atomics: rows two apart are disjoint).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/types.hpp"

namespace undex {

template <int Dim>
class CellGrid {
 public:
  static_assert(Dim >= 1 && Dim <= 3, "the grid is written for 1D, 2D and 3D");

  // How the cells are laid out beyond the particles' own extent (all optional).
  struct Layout {
    // The cells start on the lattice origin + k·cell (origin at or below every particle) instead
    // of at the particles' lowest corner, and the 3D rows run along the longest axis of
    // [origin, extent_hi]: under MPI the ranks' grids are then pieces of the one grid a single
    // process builds from all particles.
    const Vec<Dim>* origin = nullptr;
    const Vec<Dim>* extent_hi = nullptr;
    // Each cell's particles in increasing key (then index) order instead of index order: with
    // the particles' ids, the pair loop's order no longer depends on how the arrays happen to be
    // ordered (cell sorts, MPI migration), only on the positions.
    const int* key = nullptr;
  };

  // Bin particles [0, n) of `x` into cells of edge `cell_size`.
  void build(const std::vector<Vec<Dim>>& x, std::size_t n, double cell_size,
             const Layout& layout = {}) {
    const Vec<Dim>* origin = layout.origin;
    cell_size_ = cell_size;
    lo_ = x[0];
    Vec<Dim> hi = x[0];
    // The bounding box: min and max are exact in any order, so the threads' partial boxes merge
    // to the serial loop's box.
#pragma omp parallel
    {
      Vec<Dim> lo_t = x[0], hi_t = x[0];
#pragma omp for schedule(static) nowait
      for (std::size_t i = 1; i < n; ++i) {
        lo_t = lo_t.cwiseMin(x[i]);
        hi_t = hi_t.cwiseMax(x[i]);
      }
#pragma omp critical
      {
        lo_ = lo_.cwiseMin(lo_t);
        hi = hi.cwiseMax(hi_t);
      }
    }
    // Cell k along an axis holds (x − lo)/cell ∈ [k + skip, k + skip + 1), truncated as one
    // process does with lo its lowest particle, so that both bin every particle alike.
    for (int d = 0; d < 3; ++d) skip_[d] = 0;
    if (origin) {
      for (int d = 0; d < Dim; ++d) skip_[d] = std::int64_t((lo_[d] - (*origin)[d]) / cell_size);
      lo_ = *origin;
    }
    std::int64_t cells[3] = {1, 1, 1};
    for (int d = 0; d < Dim; ++d)
      cells[d] =
          std::max<std::int64_t>(1, std::int64_t((hi[d] - lo_[d]) / cell_size) - skip_[d] + 1);
    // 3D: the rows (the grid's last, slowest axis, over which the stripes run in parallel) go
    // along the physical axis with the most cells, so that a thin slab or plate still has many
    // stripes; the other two keep their order. 1D and 2D: the natural order (rows along y).
    if constexpr (Dim == 3) {
      std::int64_t extent[3] = {cells[0], cells[1], cells[2]};
      if (origin && layout.extent_hi)
        for (int d = 0; d < Dim; ++d)
          extent[d] = std::int64_t(((*layout.extent_hi)[d] - lo_[d]) / cell_size) + 1;
      int longest = 2;
      for (int d = 1; d >= 0; --d)
        if (extent[d] > extent[longest]) longest = d;
      int k = 0;
      for (int d = 0; d < 3; ++d)
        if (d != longest) axis_[k++] = d;
      axis_[2] = longest;
    }
    std::size_t ncell = 1;
    for (int d = 0; d < Dim; ++d) {
      dims_[d] = cells[axis_[d]];
      ncell *= dims_[d];
    }
    cell_of_.resize(n);
    cell_start_.assign(ncell + 1, 0);
    order_.resize(n);
    if (!countingSortInParallel(x, n, ncell)) {
      for (std::size_t i = 0; i < n; ++i) {
        cell_of_[i] = static_cast<std::uint32_t>(cellIndex(x[i]));
        ++cell_start_[cell_of_[i] + 1];
      }
      for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
      fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
      for (std::size_t i = 0; i < n; ++i)
        order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }
    if (const int* key = layout.key) {  // a few particles per cell: insertion sort, stable
#pragma omp parallel for schedule(static)
      for (std::size_t c = 0; c < ncell; ++c)
        for (std::uint32_t k = cell_start_[c] + 1; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t moving = order_[k];
          std::uint32_t j = k;
          for (; j > cell_start_[c] && key[order_[j - 1]] > key[moving]; --j)
            order_[j] = order_[j - 1];
          order_[j] = moving;
        }
    }
  }

  // Visit each unordered pair of slots (k, l) — positions in `order()`, i.e. particles
  // order()[k], order()[l] — in the same or adjacent cells once, for the cell rows [row0, row1)
  // (rows along the last grid axis: y in 2D, the longest axis in 3D; in 1D the whole line). The
  // half stencil takes the neighbours ahead in (last axis, ..., x) order: in 2D the cell itself, +x
  // and the three cells of the next row; in 3D the cell itself, 4 in its own layer and the 9 of the
  // next layer. A row's stencil reaches the next row only, so stripes of rows two apart never touch
  // the same particles: that is what lets stripes run in parallel.
  // `cell_active` (optional, one entry per cell): a cell pair with both cells inactive is skipped.
  template <class F>
  void forEachSlotPair(std::int64_t row0, std::int64_t row1, const unsigned char* cell_active,
                       F&& f) const {
    // always_inline here and below: the visitors hold the pair loops' innermost loops (GCC's
    // limits left such a visitor out of line in the 3D vector loop: 8 % slower steps).
    forEachCellPair(
        row0, row1, cell_active, [&](const CellPair& c) __attribute__((always_inline)) {
          for (std::uint32_t k = c.a0; k < c.a1; ++k)
            for (std::uint32_t l = c.same ? k + 1 : c.b0; l < c.b1; ++l) f(k, l);
        });
  }

  // The box of a cell in physical coordinates, widened by a millionth of a cell on each side
  // (and without bound past the grid's first and last cells, where build() clamps): every
  // particle binned into the cell lies inside it, whatever the rounding of the binning.
  struct CellBox {
    Vec<Dim> lo, hi;
    // The squared distance from p to the box (0 inside): no particle of the cell is nearer.
    double squaredDistance(const Vec<Dim>& p) const {
      double d2 = 0.0;
      for (int a = 0; a < Dim; ++a) {
        const double g = std::max({lo[a] - p[a], p[a] - hi[a], 0.0});
        d2 += g * g;
      }
      return d2;
    }
    // Whether a point of the box can lie within `reach` of p. The factor keeps the answer on the
    // safe side of the roundings of this distance and of a pair's r² (~1e-16 relative each).
    bool reaches(const Vec<Dim>& p, double reach) const {
      return squaredDistance(p) <= reach * reach * (1.0 + 1e-12);
    }
  };
  // One cell pair of forEachCellPair: the slots [a0, a1) of cell a and [b0, b1) of cell b of its
  // half stencil (same: b is a, whose pairs are those with l > k), and b's box.
  struct CellPair {
    std::uint32_t a0, a1, b0, b1;
    std::size_t b;
    bool same;
    CellBox box;
  };
  // forEachSlotPair's cell pairs in its order: v(pair) for each.
  template <class V>
  void forEachCellPair(std::int64_t row0, std::int64_t row1, const unsigned char* cell_active,
                       V&& v) const {
    forEachStencil(
        row0, row1,
        [&](std::int64_t a, std::int64_t b, bool same, const std::int64_t* cb)
            __attribute__((always_inline)) {
              if (cell_active && !cell_active[a] && !cell_active[b]) return;
              // An empty cell has no pairs; a sparse 3D grid holds several per particle, whose
              // boxes would cost 15 % of the 3D steps.
              if (cell_start_[a] == cell_start_[a + 1] || cell_start_[b] == cell_start_[b + 1])
                return;
              v(CellPair{cell_start_[a], cell_start_[a + 1], cell_start_[b], cell_start_[b + 1],
                         std::size_t(b), same, cellBox(cb)});
            });
  }

 private:
  // visit(a, b, a == b, cb) for every cell a of rows [row0, row1) and each cell b of its half
  // stencil (forEachSlotPair), a's cells ascending from a itself; cb: b's cell coordinates along
  // the grid axes.
  template <class Visit>
  void forEachStencil(std::int64_t row0, std::int64_t row1, Visit&& visit) const {
    if constexpr (Dim == 1) {
      for (std::int64_t cx = 0; cx < dims_[0]; ++cx) {
        const std::int64_t here[3] = {cx, 0, 0}, next[3] = {cx + 1, 0, 0};
        visit(cx, cx, true, here);
        if (cx + 1 < dims_[0]) visit(cx, cx + 1, false, next);
      }
    } else if constexpr (Dim == 3) {
      const std::int64_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
      for (std::int64_t cz = row0; cz < std::min(row1, nz); ++cz)
        for (std::int64_t cy = 0; cy < ny; ++cy)
          for (std::int64_t cx = 0; cx < nx; ++cx) {
            const std::int64_t c = (cz * ny + cy) * nx + cx;
            const std::int64_t here[3] = {cx, cy, cz};
            visit(c, c, true, here);
            for (std::int64_t dz = 0; dz <= 1; ++dz)
              for (std::int64_t dy = -1; dy <= 1; ++dy)
                for (std::int64_t dx = -1; dx <= 1; ++dx) {
                  // Ahead of c: in the next layer, or the next row of this layer, or +x.
                  if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0))) continue;
                  const std::int64_t x = cx + dx, y = cy + dy, z = cz + dz;
                  if (x < 0 || x >= nx || y < 0 || y >= ny || z >= nz) continue;
                  const std::int64_t there[3] = {x, y, z};
                  visit(c, (z * ny + y) * nx + x, false, there);
                }
          }
    } else {
      const std::int64_t nx = dims_[0], ny = dims_[1];
      for (std::int64_t cy = row0; cy < std::min(row1, ny); ++cy)
        for (std::int64_t cx = 0; cx < nx; ++cx) {
          const std::int64_t c = cy * nx + cx;
          const std::int64_t here[3] = {cx, cy, 0}, right[3] = {cx + 1, cy, 0};
          visit(c, c, true, here);
          if (cx + 1 < nx) visit(c, c + 1, false, right);
          if (cy + 1 < ny) {
            const std::int64_t up_left[3] = {cx - 1, cy + 1, 0}, up[3] = {cx, cy + 1, 0},
                               up_right[3] = {cx + 1, cy + 1, 0};
            if (cx > 0) visit(c, c + nx - 1, false, up_left);
            visit(c, c + nx, false, up);
            if (cx + 1 < nx) visit(c, c + nx + 1, false, up_right);
          }
        }
    }
  }
  // The box of the cell at grid coordinates cb (CellBox).
  CellBox cellBox(const std::int64_t* cb) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double slack = 1e-6 * cell_size_;
    CellBox box;
    for (int d = 0; d < Dim; ++d) {
      const int a = axis_[d];
      const double lo = lo_[a] + double(cb[d] + skip_[a]) * cell_size_;
      box.lo[a] = cb[d] == 0 ? -inf : lo - slack;
      box.hi[a] = cb[d] == dims_[d] - 1 ? inf : lo + cell_size_ + slack;
    }
    return box;
  }

 public:
  // out[c] = 1 where any cell of the 3^Dim block around c (c included) has in[·] ≠ 0, else 0:
  // the cells whose particles forEachSlotPair(…, in, …) can pair with a particle of a cell marked
  // in `in` (every pair it visits has both cells within one block).
  void dilateCells(const unsigned char* in, unsigned char* out) const {
    const std::int64_t nx = dims_[0], ny = Dim >= 2 ? dims_[1] : 1, nz = Dim == 3 ? dims_[2] : 1;
#pragma omp parallel for schedule(static)
    for (std::int64_t c = 0; c < nx * ny * nz; ++c) {
      const std::int64_t cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      unsigned char any = 0;
      for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
        for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y)
          for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, nx - 1);
               ++x)
            any |= in[(z * ny + y) * nx + x];
      out[c] = any ? 1 : 0;
    }
  }

  // Cell rows (along the last grid axis: 2D y, 3D the physical axis with the most cells; 1D: 1)
  // and cells.
  std::int64_t rows() const {
    return Dim >= 2 ? dims_[Dim - 1] : 1;
  }
  // The row of the origin's lattice that is this grid's row 0 (0 unless Layout::origin).
  std::int64_t firstRow() const {
    return Dim >= 2 ? skip_[axis_[Dim - 1]] : 0;
  }
  std::size_t cellCount() const {
    return cell_start_.size() - 1;
  }
  // Slots [cellBegin(c), cellBegin(c + 1)) of `order()` hold the particles of cell c.
  std::uint32_t cellBegin(std::size_t c) const {
    return cell_start_[c];
  }

  // Frees the arrays (the next build allocates them again).
  void release() {
    for (auto* a : {&cell_of_, &cell_start_, &fill_, &order_, &block_count_})
      std::vector<std::uint32_t>().swap(*a);
  }
  std::size_t bytes() const {
    return 4 * (cell_of_.capacity() + cell_start_.capacity() + fill_.capacity() +
                order_.capacity() + block_count_.capacity());
  }

  // Particle indices in cell order (for physical re-sorting).
  const std::vector<std::uint32_t>& order() const {
    return order_;
  }

  // Visit every particle j within the 3^Dim cells around point `p`.
  template <class F>
  void forEachNear(const Vec<Dim>& p, F&& f) const {
    std::int64_t c[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d) {
      const int a = axis_[d];
      c[d] = std::int64_t(std::floor((p[a] - lo_[a]) / cell_size_)) - skip_[a];
      lo[d] = c[d] - 1, hi[d] = c[d] + 1;
    }
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
      if (Dim == 3 && (z < 0 || z >= dims_[2])) continue;
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        if (Dim >= 2 && (y < 0 || y >= dims_[1])) continue;
        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
          if (x < 0 || x >= dims_[0]) continue;
          const std::int64_t cell = (z * dims_[1] + y) * dims_[0] + x;
          for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) f(order_[k]);
        }
      }
    }
  }

 private:
  // The counting sort of build() with the particles cut into one contiguous block per thread:
  // each thread counts its block's particles per cell, the counts of the blocks before it give
  // its place inside each cell, so every cell holds its particles in index order, exactly as the
  // serial sort leaves them (the grid does not depend on the thread count). Declined (false:
  // the caller sorts serially) on one thread, for a few particles, or where the per-thread
  // counts would outweigh the particles (cells ≫ particles: a sparse 3D domain).
  bool countingSortInParallel(const std::vector<Vec<Dim>>& x, std::size_t n, std::size_t ncell) {
#ifdef _OPENMP
    const int threads = omp_get_max_threads();
    if (threads < 2 || n < 20000 || std::size_t(threads) * ncell > n) return false;
    block_count_.assign(std::size_t(threads) * ncell, 0);
    std::uint32_t* const count = block_count_.data();
#pragma omp parallel num_threads(threads)
    {
      const std::size_t t = std::size_t(omp_get_thread_num());
      const std::size_t blocks = std::size_t(omp_get_num_threads());
      const std::size_t i0 = n * t / blocks, i1 = n * (t + 1) / blocks;
      std::uint32_t* const mine = count + t * ncell;
      for (std::size_t i = i0; i < i1; ++i) {
        cell_of_[i] = static_cast<std::uint32_t>(cellIndex(x[i]));
        ++mine[cell_of_[i]];
      }
#pragma omp barrier
      // Per cell: its size, and each block's count turned into the block's offset in the cell.
#pragma omp for schedule(static)
      for (std::size_t c = 0; c < ncell; ++c) {
        std::uint32_t run = 0;
        for (std::size_t b = 0; b < blocks; ++b) {
          const std::uint32_t here = count[b * ncell + c];
          count[b * ncell + c] = run;
          run += here;
        }
        cell_start_[c + 1] = run;
      }
#pragma omp single
      for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
      for (std::size_t i = i0; i < i1; ++i) {
        const std::uint32_t c = cell_of_[i];
        order_[cell_start_[c] + mine[c]++] = static_cast<std::uint32_t>(i);
      }
    }
    return true;
#else
    (void)x, (void)n, (void)ncell;
    return false;
#endif
  }

  std::int64_t cellIndex(const Vec<Dim>& p) const {
    std::int64_t c = 0, stride = 1;
    for (int d = 0; d < Dim; ++d) {
      const int a = axis_[d];
      std::int64_t k = std::int64_t((p[a] - lo_[a]) / cell_size_) - skip_[a];
      k = std::clamp<std::int64_t>(k, 0, dims_[d] - 1);
      c += k * stride;
      stride *= dims_[d];
    }
    return c;
  }
  double cell_size_ = 1.0;
  Vec<Dim> lo_;                         // the grid's origin
  std::int64_t skip_[3] = {0, 0, 0};    // per physical axis: cells of the origin's lattice below
  std::int64_t dims_[3] = {1, 1, 1};    // cells along each grid axis
  int axis_[3] = {0, 1, 2};             // the physical axis of each grid axis
  std::vector<std::uint32_t> cell_of_;  // cell of each particle (cell counts stay below 2^32)
  std::vector<std::uint32_t> cell_start_, fill_, order_;
  std::vector<std::uint32_t> block_count_;  // countingSortInParallel: per thread, per cell
};

}  // namespace undex
