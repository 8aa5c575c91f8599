// See decomposition.hpp.
#include "parallel/decomposition.hpp"

#include <mpi.h>
#include <zoltan.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace undex::parallel {
namespace {

void zcheck(int rc, const char* what) {
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN)
    throw std::runtime_error(std::string("Zoltan error in ") + what);
}

// What the Zoltan callbacks see: the real particles and their weights.
template <int Dim>
struct ZoltanInput {
  const Particles<Dim>* P = nullptr;
  const std::vector<double>* weight = nullptr;
};

template <int Dim>
int numObjects(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<int>(static_cast<ZoltanInput<Dim>*>(data)->P->n_real);
}

template <int Dim>
void objectList(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int wdim, float* wts,
                int* ierr) {
  const auto& in = *static_cast<ZoltanInput<Dim>*>(data);
  for (std::size_t i = 0; i < in.P->n_real; ++i) {
    gids[i] = static_cast<ZOLTAN_ID_TYPE>(in.P->id[i]);
    lids[i] = static_cast<ZOLTAN_ID_TYPE>(i);
    if (wdim == 1) wts[i] = static_cast<float>((*in.weight)[i]);
  }
  *ierr = ZOLTAN_OK;
}

template <int Dim>
int numGeometry(void*, int* ierr) {
  *ierr = ZOLTAN_OK;
  return Dim;
}

template <int Dim>
void geometryMulti(void* data, int, int, int nobj, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int ndim,
                   double* geom, int* ierr) {
  const auto& P = *static_cast<ZoltanInput<Dim>*>(data)->P;
  for (int k = 0; k < nobj; ++k)
    for (int d = 0; d < ndim; ++d) geom[k * ndim + d] = P.x[lids[k]][d];
  *ierr = ZOLTAN_OK;
}

// Bytes of one particle's record: the fields `use` selects.
template <int Dim, class Use>
std::size_t recordBytes(const Particles<Dim>& P, Use&& use) {
  std::size_t b = 0;
  P.forEachField([&](const auto& a, const FieldInfo& f) {
    if (use(f)) b += sizeof(a[0]);
  });
  return b;
}

// Appends the selected fields of particles `list` to `out`, field by field (each field's values
// contiguous).
template <int Dim, class Use>
void pack(const Particles<Dim>& P, const std::vector<std::size_t>& list, Use&& use,
          std::vector<char>& out) {
  P.forEachField([&](const auto& a, const FieldInfo& f) {
    if (!use(f)) return;
    using T = typename std::decay_t<decltype(a)>::value_type;
    const std::size_t at = out.size();
    out.resize(at + list.size() * sizeof(T));
    char* dst = out.data() + at;
    for (std::size_t k = 0; k < list.size(); ++k, dst += sizeof(T))
      std::memcpy(dst, &a[list[k]], sizeof(T));
  });
}

// Appends the particles of `buf` (pieces per source rank, each as pack() wrote it) after
// P[0, first); the other fields of the new particles are left value-initialised.
template <int Dim, class Use>
std::size_t unpack(Particles<Dim>& P, std::size_t first, const std::vector<char>& buf,
                   const std::vector<std::size_t>& piece_bytes, Use&& use) {
  const std::size_t rec = recordBytes(P, use);
  std::size_t total = 0;
  for (std::size_t b : piece_bytes) total += b / rec;
  P.resize(first + total);
  std::size_t offset = 0, dst_index = first;
  for (std::size_t bytes : piece_bytes) {
    const std::size_t count = bytes / rec;
    const char* src = buf.data() + offset;
    P.forEachField([&](auto& a, const FieldInfo& f) {
      if (!use(f)) return;
      using T = typename std::decay_t<decltype(a)>::value_type;
      for (std::size_t k = 0; k < count; ++k, src += sizeof(T))
        std::memcpy(static_cast<void*>(&a[dst_index + k]), src, sizeof(T));
    });
    offset += bytes;
    dst_index += count;
  }
  return total;
}

}  // namespace

template <int Dim>
Decomposition<Dim>::Decomposition(Communicator comm) : comm_(comm) {
  static bool zoltan_initialised = false;
  if (!zoltan_initialised) {
    float version = 0;
    zcheck(Zoltan_Initialize(0, nullptr, &version), "Initialize");
    zoltan_initialised = true;
  }
  zz_ = Zoltan_Create(MPI_Comm_f2c(comm_.fortranHandle()));
  if (!zz_) throw std::runtime_error("Zoltan_Create failed");
  const char* params[][2] = {
      {"DEBUG_LEVEL", "0"},
      {"LB_METHOD", "RCB"},
      {"NUM_GID_ENTRIES", "1"},
      {"NUM_LID_ENTRIES", "1"},
      {"OBJ_WEIGHT_DIM", "1"},
      {"RETURN_LISTS", "NONE"},
      {"KEEP_CUTS", "1"},
      {"RCB_OUTPUT_LEVEL", "0"},
      // Cuts half-way between the particles on either side, not through a lattice row.
      {"AVERAGE_CUTS", "1"},
      {"IMBALANCE_TOL", "1.02"},
  };
  for (const auto& p : params) zcheck(Zoltan_Set_Param(zz_, p[0], p[1]), p[0]);
}

template <int Dim>
Decomposition<Dim>::~Decomposition() {
  if (zz_) Zoltan_Destroy(&zz_);
}

template <int Dim>
std::size_t Decomposition<Dim>::rebalance(Particles<Dim>& P, const std::vector<double>& weight) {
  if (weight.size() != P.n_real) throw std::logic_error("Decomposition: one weight per particle");
  ZoltanInput<Dim> in{&P, &weight};
  Zoltan_Set_Num_Obj_Fn(zz_, numObjects<Dim>, &in);
  Zoltan_Set_Obj_List_Fn(zz_, objectList<Dim>, &in);
  Zoltan_Set_Num_Geom_Fn(zz_, numGeometry<Dim>, &in);
  Zoltan_Set_Geom_Multi_Fn(zz_, geometryMulti<Dim>, &in);
  int changes = 0, ngid = 0, nlid = 0, nimport = 0, nexport = 0;
  ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr,
                export_lids = nullptr;
  int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr,
      *export_parts = nullptr;
  zcheck(Zoltan_LB_Partition(zz_, &changes, &ngid, &nlid, &nimport, &import_gids, &import_lids,
                             &import_procs, &import_parts, &nexport, &export_gids, &export_lids,
                             &export_procs, &export_parts),
         "LB_Partition");
  Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
  Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
  boxes_.assign(std::size_t(comm_.size()), Region{});
  for (int r = 0; r < comm_.size(); ++r) {
    Region& b = boxes_[std::size_t(r)];
    int ndim = 0;
    zcheck(
        Zoltan_RCB_Box(zz_, r, &ndim, &b.lo[0], &b.lo[1], &b.lo[2], &b.hi[0], &b.hi[1], &b.hi[2]),
        "RCB_Box");
  }
  have_cuts_ = true;
  return migrate(P);
}

template <int Dim>
int Decomposition<Dim>::ownerOf(const Vec<Dim>& x) const {
  for (std::size_t r = 0; r < boxes_.size(); ++r) {
    bool in = true;
    for (int d = 0; d < Dim; ++d) in = in && boxes_[r].lo[d] <= x[d] && x[d] < boxes_[r].hi[d];
    if (in) return static_cast<int>(r);
  }
  return -1;  // beyond ±DBL_MAX: not a position (the blow-up check names it)
}

template <int Dim>
std::vector<double> Decomposition<Dim>::regions() const {
  std::vector<double> v;
  for (const Region& b : boxes_) {
    v.insert(v.end(), b.lo, b.lo + 3);
    v.insert(v.end(), b.hi, b.hi + 3);
  }
  return v;
}

template <int Dim>
void Decomposition<Dim>::restoreRegions(const std::vector<double>& v) {
  if (v.size() != 6 * std::size_t(comm_.size()))
    throw std::invalid_argument("the regions are those of another number of ranks");
  boxes_.assign(std::size_t(comm_.size()), Region{});
  for (std::size_t r = 0; r < boxes_.size(); ++r)
    for (int d = 0; d < 3; ++d) boxes_[r].lo[d] = v[6 * r + d], boxes_[r].hi[d] = v[6 * r + 3 + d];
  have_cuts_ = true;
}

template <int Dim>
bool Decomposition<Dim>::insideOwnRegion(const Vec<Dim>& x, double grow) const {
  for (int d = 0; d < Dim; ++d)
    if (!(x[d] - grow > own().lo[d] && x[d] + grow < own().hi[d])) return false;
  return true;
}

template <int Dim>
std::size_t Decomposition<Dim>::migrate(Particles<Dim>& P) {
  if (!have_cuts_) throw std::logic_error("Decomposition::migrate before rebalance");
  const std::size_t n = P.n_real;
  const int me = comm_.rank();
  const auto nranks = static_cast<std::size_t>(comm_.size());
  std::vector<std::vector<std::size_t>> to(nranks);
  std::vector<unsigned char> leaves(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (insideOwnRegion(P.x[i], 0.0)) continue;
    const int r = ownerOf(P.x[i]);
    if (r == me || r < 0) continue;
    to[static_cast<std::size_t>(r)].push_back(i);
    leaves[i] = 1;
  }
  auto all = [](const FieldInfo&) { return true; };
  std::vector<std::vector<char>> send(nranks);
  std::size_t left = 0;
  for (std::size_t r = 0; r < nranks; ++r) {
    pack(P, to[r], all, send[r]);
    left += to[r].size();
  }
  std::vector<std::size_t> piece;
  const std::vector<char> recv = comm_.exchange(send, piece);
  // Keep the rest in order, then append the arrivals.
  if (left > 0) {
    P.forEachArray([&](auto& a) {
      std::size_t w = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (!leaves[i]) a[w++] = a[i];
    });
  }
  const std::size_t kept = n - left;
  P.resize(kept);
  const std::size_t arrived = unpack(P, kept, recv, piece, all);
  P.n_real = kept + arrived;
  return left;
}

template <int Dim>
std::size_t Decomposition<Dim>::appendHalos(Particles<Dim>& P, double reach, double margin,
                                            const CellLattice* cells) {
  const std::size_t n = P.n_real;
  const int me = comm_.rank();
  const auto nranks = static_cast<std::size_t>(comm_.size());
  const double R = reach + margin;
  std::vector<std::vector<std::size_t>> to(nranks);
  for (std::size_t i = 0; i < n; ++i) {
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < Dim; ++d) {
      double a = P.x[i][d], b = P.x[i][d];
      if (cells) {  // the box of the particle's cell (CellGrid's binning)
        const double k = std::trunc((P.x[i][d] - cells->origin[d]) / cells->cell_m);
        a = cells->origin[d] + k * cells->cell_m;
        b = a + cells->cell_m;
      }
      lo[d] = a - R, hi[d] = b + R;
    }
    bool inside = true;  // the box meets no other region
    for (int d = 0; d < Dim; ++d) inside = inside && lo[d] > own().lo[d] && hi[d] < own().hi[d];
    if (inside) continue;
    for (std::size_t r = 0; r < nranks; ++r) {
      if (int(r) == me) continue;
      bool meets = true;
      for (int d = 0; d < Dim; ++d)
        meets = meets && lo[d] <= boxes_[r].hi[d] && boxes_[r].lo[d] <= hi[d];
      if (meets) to[r].push_back(i);
    }
  }
  auto ghostField = [](const FieldInfo& f) { return f.ghost != GhostCopy::No; };
  std::vector<std::vector<char>> send(nranks);
  halo_bytes_sent_ = 0;
  for (std::size_t r = 0; r < nranks; ++r) {
    pack(P, to[r], ghostField, send[r]);
    halo_bytes_sent_ += send[r].size();
  }
  std::vector<std::size_t> piece;
  const std::vector<char> recv = comm_.exchange(send, piece);
  return unpack(P, n, recv, piece, ghostField);
}

template <int Dim>
void Decomposition<Dim>::gather(const Particles<Dim>& P, Particles<Dim>& out, bool to_all) const {
  auto all = [](const FieldInfo&) { return true; };
  std::vector<std::size_t> list(P.n_real);
  for (std::size_t i = 0; i < P.n_real; ++i) list[i] = i;
  std::vector<char> mine;
  pack(P, list, all, mine);
  std::vector<char> recv;
  std::vector<std::size_t> piece;
  if (to_all) {
    recv = comm_.exchange(std::vector<std::vector<char>>(std::size_t(comm_.size()), mine), piece);
  } else {
    // Each piece's size from its particle count (the gather itself carries only bytes).
    const std::vector<long> counts = comm_.allGather(static_cast<long>(P.n_real));
    const std::size_t rec = recordBytes(P, all);
    recv = comm_.gatherToRoot(mine);
    if (comm_.rank() == 0)
      for (long c : counts) piece.push_back(std::size_t(c) * rec);
  }
  out.resize(0);
  const std::size_t n = unpack(out, 0, recv, piece, all);
  out.n_real = n;
  // In id order: the same layout whatever the number of ranks.
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return out.id[a] < out.id[b]; });
  out.forEachArray([&](auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    std::vector<T> tmp(n);
    for (std::size_t k = 0; k < n; ++k) tmp[k] = a[order[k]];
    a.swap(tmp);
  });
}

template class Decomposition<1>;
template class Decomposition<2>;
template class Decomposition<3>;

}  // namespace undex::parallel
