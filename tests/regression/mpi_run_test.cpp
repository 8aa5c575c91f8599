// `mpirun -np N undex run`: what N ranks write against one process, a signal and a resume on as
// many ranks (bit for bit), resumes on other rank counts, a rank that dies. The ranks run
// oversubscribed on this 2-core machine with one thread each.
//
// Tolerances: with the grid, halos and cell order of parallel/decomposition.hpp every particle's
// state is bit for bit the one-process state (tests/mpi); only totals (energy, a probe's kernel
// sum) are summed in another order, 1e-15 apart. The CSV files print 10 significant digits, so
// the series must agree to the last digit but for rounding at a digit boundary: 1e-9 of each
// column's largest magnitude.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "io/checkpoint.hpp"
#include "render/pvd.hpp"
#include "render/render_series.hpp"
#include "run_undex.hpp"
#include "same_run_files.hpp"

namespace {

namespace fs = std::filesystem;
using undex::test::readFile;
using undex::test::waitFor;
// An MPI launch on an oversubscribed machine starts slower: twice the one-process wait.
bool waitForFile(pid_t pid, const fs::path& file) {
  return undex::test::waitForFile(pid, file, std::chrono::seconds(120));
}
using namespace std::chrono_literals;

const fs::path kCase = fs::path(UNDEX_RESTART_CASES) / "mpi_tiny.toml";
const fs::path kCase3d = fs::path(UNDEX_RESTART_CASES) / "restart_tiny_3d.toml";

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(UNDEX_TEST_OUTPUT_DIR) / "mpi" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// `mpirun -np ranks undex args...` (ranks 0: undex alone), output in `log`.
pid_t spawnRanks(int ranks, const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    setenv("OMP_NUM_THREADS", "1", 1);
    // CI and containers run as root, which OpenMPI refuses unless told both.
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    std::vector<std::string> all;
    if (ranks > 0) all = {UNDEX_MPIEXEC, "-np", std::to_string(ranks), "--oversubscribe"};
    all.push_back(UNDEX_EXE);
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int runRanks(int ranks, const std::vector<std::string>& args, const fs::path& log) {
  return waitFor(spawnRanks(ranks, args, log));
}

// The `undex` processes mpirun started (its children).
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> kids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && line.find("(undex)") != std::string::npos)
      kids.push_back(std::stoi(name));
  }
  return kids;
}

// Largest difference of two CSV files' numbers, relative to each column's largest magnitude;
// -1 if their shapes differ.
double csvDifference(const fs::path& a, const fs::path& b) {
  auto rows = [](const fs::path& p) {
    std::vector<std::vector<std::string>> r;
    std::istringstream in(readFile(p));
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ls(line);
      std::string c;
      while (std::getline(ls, c, ',')) cells.push_back(c);
      r.push_back(cells);
    }
    return r;
  };
  const auto A = rows(a), B = rows(b);
  if (A.size() != B.size() || A.empty()) return -1;
  std::vector<double> scale(A[0].size(), 0.0), diff(A[0].size(), 0.0);
  for (std::size_t i = 1; i < A.size(); ++i) {
    if (A[i].size() != B[i].size() || A[i].size() != scale.size()) return -1;
    for (std::size_t k = 0; k < A[i].size(); ++k) {
      char *ea = nullptr, *eb = nullptr;
      const double x = std::strtod(A[i][k].c_str(), &ea), y = std::strtod(B[i][k].c_str(), &eb);
      if (*ea || *eb) {  // text (probe names): equal or not at all
        if (A[i][k] != B[i][k]) return -1;
        continue;
      }
      scale[k] = std::max(scale[k], std::abs(x));
      diff[k] = std::max(diff[k], std::abs(x - y));
    }
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < scale.size(); ++k)
    if (scale[k] > 0) worst = std::max(worst, diff[k] / scale[k]);
  return worst;
}

// The reference: one process, computed once per test process.
const fs::path& oneProcessRun() {
  static const fs::path dir = [] {
    const fs::path root =
        freshDir("one_process_" +
                 std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    EXPECT_EQ(runRanks(0, {"run", kCase.string(), "--output", root.string()}, root / "log.txt"), 0)
        << readFile(root / "log.txt");
    return root / "mpi_tiny";
  }();
  return dir;
}

}  // namespace

TEST(MpiRun, TwoAndFourRanksWriteWhatOneProcessWrites) {
  const fs::path one = oneProcessRun();
  for (int ranks : {2, 4}) {
    SCOPED_TRACE(std::to_string(ranks) + " ranks");
    const fs::path root = freshDir("ranks_" + std::to_string(ranks));
    ASSERT_EQ(runRanks(ranks, {"run", kCase.string(), "--output", root.string()}, root / "log.txt"),
              0)
        << readFile(root / "log.txt");
    const fs::path out = root / "mpi_tiny";
    for (const char* f : {"energy.csv", "probes.csv", "damage.csv"}) {
      const double d = csvDifference(one / f, out / f);
      std::printf("%d ranks: %s differs from one process by %.2e of its columns' scale\n", ranks, f,
                  d);
      EXPECT_GE(d, 0.0) << f << ": another shape";
      EXPECT_LE(d, 1e-9) << f;
    }
    // The collection lists one .pvtp per output, each with one piece per rank, which ParaView's
    // reader (VTK's vtkXMLPPolyDataReader) reads back as all the particles.
    const auto series = undex::render::readPvd(out / "particles.pvd");
    const auto reference = undex::render::readPvd(one / "particles.pvd");
    ASSERT_EQ(series.size(), reference.size());
    const auto last = undex::render::readParticleFile(out / series.back().file);
    const auto last1 = undex::render::readParticleFile(one / reference.back().file);
    EXPECT_EQ(fs::path(series.back().file).extension(), ".pvtp");
    EXPECT_EQ(last->GetNumberOfPoints(), last1->GetNumberOfPoints());
    EXPECT_TRUE(fs::exists(out / fmt::format("vtp/particles_00006_p{:04d}.vtp", ranks - 1)));
    // Every particle's state at the end, found by its particle_id: bit for bit the one-process
    // run's (the decomposition keeps each particle's pair order; tests/mpi).
    auto byId = [](vtkPolyData* poly, const char* array) {
      vtkDataArray* ids = poly->GetPointData()->GetArray("particle_id");
      vtkDataArray* a = poly->GetPointData()->GetArray(array);
      std::vector<std::vector<double>> v(std::size_t(poly->GetNumberOfPoints()));
      for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
        auto& row = v.at(std::size_t(ids->GetComponent(i, 0)));
        double p[3];
        poly->GetPoint(i, p);
        row.assign(p, p + 3);
        for (int c = 0; c < a->GetNumberOfComponents(); ++c) row.push_back(a->GetComponent(i, c));
      }
      return v;
    };
    for (const char* array : {"pressure_Pa", "velocity_m_s", "stress_Pa", "plastic_strain"})
      EXPECT_TRUE(byId(last, array) == byId(last1, array)) << array;
    // Frames from the gathered particles, byte for byte what one process draws (the splats go
    // in particle id order, whatever order the ranks hold them in).
    int frames = 0;
    for (const auto& e : fs::directory_iterator(one / "frames")) {
      if (e.path().extension() != ".png") continue;
      EXPECT_TRUE(readFile(e.path()) == readFile(out / "frames" / e.path().filename()))
          << e.path().filename();
      ++frames;
    }
    EXPECT_GE(frames, 7);
  }
}

// SIGTERM reaches the ranks (a batch system's time limit); they stop at one step, write the
// checkpoint (rank files and index) and the resumed 2-rank run writes the uninterrupted 2-rank
// run's files bit for bit.
TEST(MpiRun, SigtermAndResumeOnTwoRanksIsBitIdentical) {
  const fs::path ref_root = freshDir("sigterm_reference");
  ASSERT_EQ(
      runRanks(2, {"run", kCase.string(), "--output", ref_root.string()}, ref_root / "log.txt"), 0)
      << readFile(ref_root / "log.txt");
  const fs::path ref = ref_root / "mpi_tiny";
  const fs::path root = freshDir("sigterm");
  const fs::path out = root / "mpi_tiny";
  const pid_t mpirun =
      spawnRanks(2, {"run", kCase.string(), "--output", root.string()}, root / "log1.txt");
  ASSERT_TRUE(waitForFile(mpirun, out / "checkpoint.h5")) << readFile(root / "log1.txt");
  for (pid_t p : childrenOf(mpirun)) kill(p, SIGTERM);
  EXPECT_NE(waitFor(mpirun), 0) << "the run ended before the signal; lengthen the case";
  const std::string log1 = readFile(root / "log1.txt");
  ASSERT_NE(log1.find("stopped by SIGTERM"), std::string::npos) << log1;
  const auto stopped = undex::io::readCheckpoint(out / "checkpoint.h5");
  EXPECT_EQ(stopped.integers.at("mpi.ranks"), 2);
  EXPECT_LT(stopped.clock.time, 30e-6);

  ASSERT_EQ(runRanks(2, {"run", "--resume", out.string()}, root / "log2.txt"), 0)
      << readFile(root / "log2.txt");
  // 7 outputs: a .pvtp and two pieces each.
  EXPECT_EQ(undex::test::expectSameRunFiles(ref, out), 7 * 3);
}

// The 2-rank checkpoint continued in one process and on 3 ranks; a one-process checkpoint on 2
// ranks: the same run (the states do not depend on the decomposition; the CSV totals to their
// printed digits).
TEST(MpiRun, ResumeOnAnotherNumberOfRanks) {
  const fs::path one = oneProcessRun();
  struct Case {
    int first, then;
  };
  for (const Case c : {Case{2, 0}, Case{2, 3}, Case{0, 2}}) {
    SCOPED_TRACE(std::to_string(c.first) + " then " + std::to_string(c.then));
    const fs::path root = freshDir(fmt::format("resume_{}_{}", c.first, c.then));
    const fs::path out = root / "mpi_tiny";
    const pid_t pid =
        spawnRanks(c.first, {"run", kCase.string(), "--output", root.string()}, root / "log1.txt");
    ASSERT_TRUE(waitForFile(pid, out / "checkpoint.h5")) << readFile(root / "log1.txt");
    if (c.first > 0)
      for (pid_t p : childrenOf(pid)) kill(p, SIGTERM);
    else
      kill(pid, SIGTERM);
    EXPECT_NE(waitFor(pid), 0);
    ASSERT_EQ(runRanks(c.then, {"run", "--resume", out.string()}, root / "log2.txt"), 0)
        << readFile(root / "log2.txt");
    EXPECT_NE(readFile(root / "log2.txt").find("process(es), this continues on"),
              std::string::npos);
    for (const char* f : {"energy.csv", "probes.csv", "damage.csv"}) {
      const double d = csvDifference(one / f, out / f);
      std::printf("%d then %d ranks: %s differs from one process by %.2e\n", c.first, c.then, f, d);
      EXPECT_GE(d, 0.0) << f;
      EXPECT_LE(d, 1e-9) << f;
    }
  }
}

// A rank killed outright (a node lost): the run ends with an error and the last checkpoint stays
// whole, so that the run can be resumed from it.
TEST(MpiRun, ARankThatDiesLeavesTheLastGoodCheckpoint) {
  const fs::path root = freshDir("rank_dies");
  const fs::path out = root / "mpi_tiny";
  const pid_t mpirun =
      spawnRanks(2, {"run", kCase.string(), "--output", root.string()}, root / "log1.txt");
  ASSERT_TRUE(waitForFile(mpirun, out / "checkpoint.h5")) << readFile(root / "log1.txt");
  const auto kids = childrenOf(mpirun);
  ASSERT_EQ(kids.size(), 2u);
  kill(kids[1], SIGKILL);
  EXPECT_NE(waitFor(mpirun), 0);
  ASSERT_EQ(runRanks(2, {"run", "--resume", out.string()}, root / "log2.txt"), 0)
      << readFile(root / "log2.txt");
  EXPECT_LE(csvDifference(oneProcessRun() / "energy.csv", out / "energy.csv"), 1e-9);
}

// 3D on 3 ranks against one process.
TEST(MpiRun, ThreeDimensionalOnThreeRanksWritesWhatOneProcessWrites) {
  const fs::path a = freshDir("3d_one"), b = freshDir("3d_three");
  ASSERT_EQ(
      runRanks(0, {"run", kCase3d.string(), "--output", a.string(), "--no-frames"}, a / "log.txt"),
      0)
      << readFile(a / "log.txt");
  ASSERT_EQ(
      runRanks(3, {"run", kCase3d.string(), "--output", b.string(), "--no-frames"}, b / "log.txt"),
      0)
      << readFile(b / "log.txt");
  for (const char* f : {"energy.csv", "probes.csv", "damage.csv"}) {
    const double d = csvDifference(a / "restart_tiny_3d" / f, b / "restart_tiny_3d" / f);
    std::printf("3D, 3 ranks: %s differs from one process by %.2e\n", f, d);
    EXPECT_GE(d, 0.0) << f;
    EXPECT_LE(d, 1e-9) << f;
  }
}

// Commands other than `run` say they do not run under MPI, on every rank, with exit code 2.
TEST(MpiRun, OtherCommandsRefuseSeveralProcesses) {
  const fs::path root = freshDir("refuse");
  EXPECT_EQ(runRanks(2, {"check", kCase.string()}, root / "log.txt"), 2);
  EXPECT_NE(readFile(root / "log.txt").find("only `undex run` runs on several processes"),
            std::string::npos)
      << readFile(root / "log.txt");
}

// A write that fails on one rank only (its piece of an output cannot replace what is in the way,
// as on a full disk there): every rank stops with exit code 4 and the last checkpoint stays whole.
TEST(MpiRun, AWriteFailingOnOneRankStopsEveryRankWithCode4) {
  const fs::path root = freshDir("one_rank_cannot_write");
  const fs::path out = root / "mpi_tiny";
  const pid_t mpirun =
      spawnRanks(2, {"run", kCase.string(), "--output", root.string()}, root / "log.txt");
  ASSERT_TRUE(waitForFile(mpirun, out / "vtp" / "particles_00001.pvtp"))
      << readFile(root / "log.txt");
  // A folder where rank 1's piece of output 4 goes: the atomic rename onto it fails there only.
  fs::create_directories(out / "vtp" / "particles_00004_p0001.vtp" / "in_the_way");
  const int rc = waitFor(mpirun);
  const std::string log = readFile(root / "log.txt");
  EXPECT_EQ(rc, 4) << log;
  EXPECT_NE(log.find("cannot write output"), std::string::npos) << log;
  const auto kept = undex::io::readCheckpoint(out / "checkpoint.h5");
  EXPECT_EQ(kept.integers.at("mpi.ranks"), 2);
  EXPECT_LT(kept.clock.time, 20e-6);  // the output at 20 us was never completed
  EXPECT_FALSE(fs::exists(out / "vtp" / "particles_00004.pvtp"));
}
