// See communicator.hpp.
#include "parallel/communicator.hpp"

#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace undex::parallel {
namespace {

MPI_Comm commOf(int handle) {
  return MPI_Comm_f2c(handle);
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

}  // namespace

Communicator Communicator::world() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  Communicator c;
  if (!initialised) return c;
  c.handle_ = MPI_Comm_c2f(MPI_COMM_WORLD);
  MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
  return c;
}

double Communicator::min(double local) const {
  if (!distributed()) return local;
  const auto all = allGather(&local, 1);
  return *std::min_element(all.begin(), all.end());
}

double Communicator::max(double local) const {
  if (!distributed()) return local;
  const auto all = allGather(&local, 1);
  return *std::max_element(all.begin(), all.end());
}

bool Communicator::any(bool local) const {
  if (!distributed()) return local;
  int in = local ? 1 : 0, out = 0;
  check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, commOf(handle_)), "Allreduce");
  return out != 0;
}

void Communicator::maxInPlace(std::vector<double>& values) const {
  if (!distributed() || values.empty()) return;
  check(MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE,
                      MPI_MAX, commOf(handle_)),
        "Allreduce");
}

void Communicator::broadcast(std::vector<char>& bytes) const {
  if (!distributed()) return;
  long n = static_cast<long>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_LONG, 0, commOf(handle_)), "Bcast");
  bytes.resize(static_cast<std::size_t>(n));
  if (n > static_cast<long>(INT32_MAX)) throw std::runtime_error("a broadcast over 2 GiB");
  check(MPI_Bcast(bytes.data(), static_cast<int>(n), MPI_BYTE, 0, commOf(handle_)), "Bcast");
}

std::vector<double> Communicator::allGather(const double* local, int count) const {
  std::vector<double> all(static_cast<std::size_t>(size_) * static_cast<std::size_t>(count));
  if (!distributed()) {
    std::copy(local, local + count, all.begin());
    return all;
  }
  check(MPI_Allgather(local, count, MPI_DOUBLE, all.data(), count, MPI_DOUBLE, commOf(handle_)),
        "Allgather");
  return all;
}

std::vector<long> Communicator::allGather(long local) const {
  std::vector<long> all(static_cast<std::size_t>(size_), local);
  if (distributed())
    check(MPI_Allgather(&local, 1, MPI_LONG, all.data(), 1, MPI_LONG, commOf(handle_)),
          "Allgather");
  return all;
}

std::vector<char> Communicator::exchange(const std::vector<std::vector<char>>& send,
                                         std::vector<std::size_t>& from_rank_bytes) const {
  const auto n = static_cast<std::size_t>(size_);
  if (send.size() != n) throw std::logic_error("Communicator::exchange: one piece per rank");
  from_rank_bytes.assign(n, 0);
  if (!distributed()) {
    from_rank_bytes[0] = send[0].size();
    return send[0];
  }
  // Byte counts as int (MPI's counts): a piece over 2 GiB is refused rather than truncated.
  std::vector<int> scount(n), rcount(n), sdispl(n), rdispl(n);
  std::size_t stotal = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (send[r].size() > static_cast<std::size_t>(INT32_MAX))
      throw std::runtime_error("a halo or migration message over 2 GiB");
    scount[r] = static_cast<int>(send[r].size());
    stotal += send[r].size();
  }
  check(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, commOf(handle_)),
        "Alltoall");
  std::vector<char> sbuf;
  sbuf.reserve(stotal);
  std::size_t rtotal = 0;
  for (std::size_t r = 0; r < n; ++r) {
    sdispl[r] = static_cast<int>(sbuf.size());
    sbuf.insert(sbuf.end(), send[r].begin(), send[r].end());
    rdispl[r] = static_cast<int>(rtotal);
    rtotal += static_cast<std::size_t>(rcount[r]);
    from_rank_bytes[r] = static_cast<std::size_t>(rcount[r]);
  }
  if (rtotal > static_cast<std::size_t>(INT32_MAX))
    throw std::runtime_error("halo or migration messages over 2 GiB into one rank");
  std::vector<char> rbuf(rtotal);
  check(MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_BYTE, rbuf.data(),
                      rcount.data(), rdispl.data(), MPI_BYTE, commOf(handle_)),
        "Alltoallv");
  return rbuf;
}

std::vector<char> Communicator::gatherToRoot(const std::vector<char>& local) const {
  if (!distributed()) return local;
  if (local.size() > static_cast<std::size_t>(INT32_MAX))
    throw std::runtime_error("a gather message over 2 GiB");
  const int count = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), displ(counts.size());
  check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, commOf(handle_)), "Gather");
  std::vector<char> all;
  if (rank_ == 0) {
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      displ[r] = static_cast<int>(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    if (total > static_cast<std::size_t>(INT32_MAX))
      throw std::runtime_error("gathered output over 2 GiB");
    all.resize(total);
  }
  check(MPI_Gatherv(local.data(), count, MPI_BYTE, all.data(), counts.data(), displ.data(),
                    MPI_BYTE, 0, commOf(handle_)),
        "Gatherv");
  return all;
}

void Communicator::barrier() const {
  if (distributed()) check(MPI_Barrier(commOf(handle_)), "Barrier");
}

bool MpiSession::launchedByMpi() {
  // OpenMPI's mpirun, MPICH/Hydra and PMIx (srun --mpi=pmix) set one of these in every process.
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launchedByMpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  // Threads: OpenMP runs inside each rank, MPI is called from the master thread only.
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "Init_thread");
  owns_ = true;
}

MpiSession::~MpiSession() {
  if (owns_) MPI_Finalize();
}

}  // namespace undex::parallel
