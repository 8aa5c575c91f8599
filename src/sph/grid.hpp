// Uniform cell grid for neighbour search: cell edge = kernel support (2 h_max), particles binned
// by a counting sort into `order` with `cell_start` offsets. Pairs are visited once each through a
// half stencil, so the pair loop can be pair-symmetric (no atomics: rows two apart are disjoint).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace undex {

template <int Dim>
class CellGrid {
 public:
  static_assert(Dim == 1 || Dim == 2, "the grid is written for 1D and 2D");

  // Bin particles [0, n) of `x` into cells of edge `cell_size`.
  void build(const std::vector<Vec<Dim>>& x, std::size_t n, double cell_size) {
    cell_size_ = cell_size;
    lo_ = x[0];
    Vec<Dim> hi = x[0];
    for (std::size_t i = 1; i < n; ++i) {
      lo_ = lo_.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
    }
    std::size_t ncell = 1;
    for (int d = 0; d < Dim; ++d) {
      dims_[d] = std::max<std::int64_t>(1, std::int64_t((hi[d] - lo_[d]) / cell_size) + 1);
      ncell *= dims_[d];
    }
    cell_of_.resize(n);
    cell_start_.assign(ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_[i] = static_cast<std::uint32_t>(cellIndex(x[i]));
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Visit each unordered pair of slots (k, l) — positions in `order()`, i.e. particles
  // order()[k], order()[l] — in the same or adjacent cells once, for the cell rows [row0, row1)
  // (2D; in 1D the whole line). The half stencil of a row reaches the next row only, so stripes of
  // rows two apart never touch the same particles: that is what lets stripes run in parallel.
  // `cell_active` (optional, one entry per cell): a cell pair with both cells inactive is skipped.
  template <class F>
  void forEachSlotPair(std::int64_t row0, std::int64_t row1, const unsigned char* cell_active,
                       F&& f) const {
    auto visit = [&](std::int64_t a, std::int64_t b, bool same) {
      if (cell_active && !cell_active[a] && !cell_active[b]) return;
      const std::uint32_t a0 = cell_start_[a], a1 = cell_start_[a + 1];
      const std::uint32_t b1 = cell_start_[b + 1];
      for (std::uint32_t k = a0; k < a1; ++k)
        for (std::uint32_t l = same ? k + 1 : cell_start_[b]; l < b1; ++l) f(k, l);
    };
    if constexpr (Dim == 1) {
      for (std::int64_t cx = 0; cx < dims_[0]; ++cx) {
        visit(cx, cx, true);
        if (cx + 1 < dims_[0]) visit(cx, cx + 1, false);
      }
    } else {
      const std::int64_t nx = dims_[0], ny = dims_[1];
      for (std::int64_t cy = row0; cy < std::min(row1, ny); ++cy)
        for (std::int64_t cx = 0; cx < nx; ++cx) {
          const std::int64_t c = cy * nx + cx;
          visit(c, c, true);
          if (cx + 1 < nx) visit(c, c + 1, false);
          if (cy + 1 < ny) {
            if (cx > 0) visit(c, c + nx - 1, false);
            visit(c, c + nx, false);
            if (cx + 1 < nx) visit(c, c + nx + 1, false);
          }
        }
    }
  }

  // Cell rows (2D: dims in y; 1D: 1) and cells.
  std::int64_t rows() const { return Dim == 2 ? dims_[1] : 1; }
  std::size_t cellCount() const { return cell_start_.size() - 1; }
  // Slots [cellBegin(c), cellBegin(c + 1)) of `order()` hold the particles of cell c.
  std::uint32_t cellBegin(std::size_t c) const { return cell_start_[c]; }

  // Frees the arrays (the next build allocates them again).
  void release() {
    for (auto* a : {&cell_of_, &cell_start_, &fill_, &order_})
      std::vector<std::uint32_t>().swap(*a);
  }
  std::size_t bytes() const {
    return 4 *
           (cell_of_.capacity() + cell_start_.capacity() + fill_.capacity() + order_.capacity());
  }

  // Particle indices in cell order (for physical re-sorting).
  const std::vector<std::uint32_t>& order() const { return order_; }

  // Visit every particle j within the 3^Dim cells around point `p`.
  template <class F>
  void forEachNear(const Vec<Dim>& p, F&& f) const {
    std::int64_t c[2] = {0, 0};
    for (int d = 0; d < Dim; ++d) c[d] = std::int64_t(std::floor((p[d] - lo_[d]) / cell_size_));
    const std::int64_t ylo = Dim == 2 ? c[1] - 1 : 0, yhi = Dim == 2 ? c[1] + 1 : 0;
    for (std::int64_t y = ylo; y <= yhi; ++y) {
      if (Dim == 2 && (y < 0 || y >= dims_[1])) continue;
      for (std::int64_t x = c[0] - 1; x <= c[0] + 1; ++x) {
        if (x < 0 || x >= dims_[0]) continue;
        const std::int64_t cell = Dim == 2 ? y * dims_[0] + x : x;
        for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) f(order_[k]);
      }
    }
  }

 private:
  std::int64_t cellIndex(const Vec<Dim>& p) const {
    std::int64_t c = 0, stride = 1;
    for (int d = 0; d < Dim; ++d) {
      std::int64_t k = std::int64_t((p[d] - lo_[d]) / cell_size_);
      k = std::clamp<std::int64_t>(k, 0, dims_[d] - 1);
      c += k * stride;
      stride *= dims_[d];
    }
    return c;
  }
  double cell_size_ = 1.0;
  Vec<Dim> lo_;
  std::int64_t dims_[2] = {1, 1};
  std::vector<std::uint32_t> cell_of_;  // cell of each particle (cell counts stay below 2^32)
  std::vector<std::uint32_t> cell_start_, fill_, order_;
};

}  // namespace undex
