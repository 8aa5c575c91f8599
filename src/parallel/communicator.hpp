// The processes of a run and the few collectives undex needs, over MPI (Debian's OpenMPI). A
// default-constructed Communicator is one process and makes no MPI call at all, so `undex run`
// without mpirun never touches MPI; Communicator::world() is every process of an mpirun/srun
// launch (MpiSession starts MPI only under such a launcher).
//
// Collectives that combine values do so in rank order (allGather, then a loop), never through
// MPI's own reduction operators, whose order is the implementation's: results stay the same from
// run to run on the same number of processes.
#pragma once
#include <cstddef>
#include <vector>

namespace undex::parallel {

class Communicator {
 public:
  Communicator() = default;  // this process alone; no MPI
  // Every process of the launch: MPI_COMM_WORLD once MPI is initialised, else this process alone.
  static Communicator world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  double min(double local) const;
  double max(double local) const;
  bool any(bool local) const;
  // Element-wise maximum over the ranks, on every rank (exact in any order).
  void maxInPlace(std::vector<double>& values) const;
  // Rank 0's bytes on every rank.
  void broadcast(std::vector<char>& bytes) const;
  // Every process's `count` values, in rank order (size()·count values).
  std::vector<double> allGather(const double* local, int count) const;
  std::vector<long> allGather(long local) const;
  // Personalised all-to-all of bytes: send[r] goes to rank r; returns what arrived, the pieces
  // concatenated in rank order, with from_rank_bytes[r] the size of rank r's piece.
  std::vector<char> exchange(const std::vector<std::vector<char>>& send,
                             std::vector<std::size_t>& from_rank_bytes) const;
  // Rank 0 gets every rank's bytes concatenated in rank order (others get an empty vector).
  std::vector<char> gatherToRoot(const std::vector<char>& local) const;
  void barrier() const;

  // The MPI_Comm as its Fortran handle (MPI_Comm_c2f), so that this header needs no mpi.h.
  int fortranHandle() const { return handle_; }

 private:
  int rank_ = 0, size_ = 1;
  int handle_ = -1;  // -1: no MPI
};

// MPI for the lifetime of main(): initialised only when a launcher started this process (mpirun,
// mpiexec or srun set their rank variables), finalised on destruction.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  static bool launchedByMpi();  // the launcher's environment variables are set

 private:
  bool owns_ = false;
};

}  // namespace undex::parallel
