// Domain decomposition across MPI ranks: each rank owns the particles in its region of space and
// sees copies (halos) of the other ranks' particles within the kernel's reach of that region.
//
// - Regions: Zoltan's recursive coordinate bisection (RCB; Berger & Bokhari 1987, as in LAMMPS's
//   `balance rcb` and Spheral's redistribution), cut by the particles' cost weights. The cuts
//   make one box per rank (Zoltan_RCB_Box; unbounded on the outer sides) and the boxes tile
//   space; a particle belongs to the box with lo ≤ x < hi on every axis, so a particle on a cut
//   belongs to exactly one rank. The boxes are all the decomposition's state: a checkpoint keeps
//   them, so that a resume on as many ranks continues with the same regions.
// - Migration: between rebalances the cuts stay put and particles that crossed one move to their
//   new owner, every field with them (Particles::forEachField).
// - Halos: every particle whose box x ± reach meets another rank's region (Zoltan_LB_Box_PP_Assign)
//   is copied there, with the fields the pair loop reads (GhostCopy ≠ No), and appended after that
//   rank's real particles, where the pair loop treats it as it treats a mirror ghost: its pairs
//   act on the real particle only. Mirror ghosts are then built from real and halo particles.
//
// Order is deterministic: kept particles keep their order, arrivals are appended by source rank
// and in the source's order.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "parallel/communicator.hpp"
#include "sph/particles.hpp"

struct Zoltan_Struct;

namespace undex::parallel {

template <int Dim>
class Decomposition {
 public:
  explicit Decomposition(Communicator comm);
  ~Decomposition();
  Decomposition(const Decomposition&) = delete;
  Decomposition& operator=(const Decomposition&) = delete;

  // New RCB cuts balancing Σ weight (one per real particle) over the ranks, then migrate();
  // returns how many particles left this rank.
  std::size_t rebalance(Particles<Dim>& P, const std::vector<double>& weight);
  // Every real particle outside this rank's region goes to the rank whose region holds it.
  // Returns how many left this rank.
  std::size_t migrate(Particles<Dim>& P);
  // Appends, after the real particles, copies of every other rank's real particles that lie
  // within `reach` (in each coordinate) of this rank's region grown by `margin` (how far any
  // particle may have moved since the last migration). Returns how many arrived.
  // With `cells` (the origin of the one grid all ranks bin into, and its cell edge) whole cells
  // travel: a particle goes wherever its cell's box grown by reach + margin meets a region, so
  // that every cell next to one of the receiver's holds what it holds in one process (and the
  // pair loop's quiescent-cell skip decides alike).
  struct CellLattice {
    Vec<Dim> origin;
    double cell_m;
  };
  std::size_t appendHalos(Particles<Dim>& P, double reach, double margin,
                          const CellLattice* cells = nullptr);

  // Every rank's real particles (all fields) in `out`, ordered by id, on rank 0 only (`to_all`
  // false: `out` is empty elsewhere) or on every rank.
  void gather(const Particles<Dim>& P, Particles<Dim>& out, bool to_all) const;

  bool balanced() const { return have_cuts_; }
  // The regions as 6 numbers per rank (lo x y z, hi x y z), for checkpoints; restoreRegions
  // takes them back (as many ranks as wrote them).
  std::vector<double> regions() const;
  void restoreRegions(const std::vector<double>& boxes);
  // Bytes sent by the last appendHalos (for the bench's communication account).
  std::size_t haloBytesSent() const { return halo_bytes_sent_; }
  const Communicator& communicator() const { return comm_; }

 private:
  struct Region {  // one rank's RCB box (±DBL_MAX on outer sides)
    double lo[3], hi[3];
  };
  int ownerOf(const Vec<Dim>& x) const;
  bool insideOwnRegion(const Vec<Dim>& x, double grow) const;
  const Region& own() const { return boxes_[std::size_t(comm_.rank())]; }

  Communicator comm_;
  Zoltan_Struct* zz_ = nullptr;
  bool have_cuts_ = false;
  std::vector<Region> boxes_;  // every rank's region, by rank
  std::size_t halo_bytes_sent_ = 0;
};

extern template class Decomposition<1>;
extern template class Decomposition<2>;
extern template class Decomposition<3>;

}  // namespace undex::parallel
