// The `undex` executable under faults: SIGINT/SIGTERM write a checkpoint and say how to resume; the
// resumed run writes the same files, bit for bit, as an uninterrupted one; an earlier run is not
// overwritten; a full disk or an unwritable output folder stops the run with exit code 4 and the
// last good checkpoint intact; a particle leaving the domain stops it with exit code 3 and a dump.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/checkpoint.hpp"
#include "run_undex.hpp"
#include "same_run_files.hpp"

namespace {

namespace fs = std::filesystem;
using undex::test::readFile;
using undex::test::run;
using undex::test::spawn;
using undex::test::waitFor;
using undex::test::waitForFile;
using namespace std::chrono_literals;

const fs::path kCase = fs::path(UNDEX_RESTART_CASES) / "restart_tiny.toml";

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(UNDEX_TEST_OUTPUT_DIR) / "restart" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The uninterrupted reference run, computed once per test process. CTest runs each test in its
// own process, in parallel: each gets its own folder (a shared one raced).
const fs::path& referenceRun() {
  static const fs::path dir = [] {
    const fs::path root = freshDir(std::string("reference_") +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    const int rc =
        run({"run", kCase.string(), "--output", root.string(), "--threads", "1"}, root / "log.txt");
    EXPECT_EQ(rc, 0) << readFile(root / "log.txt");
    return root / "restart_tiny";
  }();
  return dir;
}

// Every particle array of two checkpoints, bit for bit.
void expectSameCheckpoint(const fs::path& a, const fs::path& b) {
  const undex::io::Checkpoint ca = undex::io::readCheckpoint(a), cb = undex::io::readCheckpoint(b);
  EXPECT_EQ(ca.clock.step, cb.clock.step);
  EXPECT_EQ(std::memcmp(&ca.clock.time, &cb.clock.time, sizeof(double)), 0);
  std::vector<std::string> da, db;
  auto bytes = [](std::vector<std::string>& out) {
    return [&out](const auto& v) {
      out.emplace_back(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
  };
  EXPECT_EQ(ca.dimension, cb.dimension);
  if (ca.dimension == 3) {
    ca.particles3d.forEachArray(bytes(da));
    cb.particles3d.forEachArray(bytes(db));
  } else {
    ca.particles.forEachArray(bytes(da));
    cb.particles.forEachArray(bytes(db));
  }
  ASSERT_EQ(da.size(), db.size());
  for (std::size_t k = 0; k < da.size(); ++k)
    EXPECT_TRUE(da[k] == db[k]) << "array " << undex::Particles<2>::fieldNames()[k];
  EXPECT_EQ(ca.texts, cb.texts);
  EXPECT_EQ(ca.series, cb.series);
}

TEST(Restart, SigintWritesCheckpointAndResumeIsBitIdentical) {
  const fs::path ref = referenceRun();
  const fs::path root = freshDir("sigint");
  const fs::path out = root / "restart_tiny";
  const pid_t pid = spawn({"run", kCase.string(), "--output", root.string(), "--threads", "1"},
                          root / "log1.txt");
  ASSERT_TRUE(waitForFile(pid, out / "checkpoint.h5")) << readFile(root / "log1.txt");
  // At once: the first checkpoint is at 5 of 60 µs and the whole run takes only about a second;
  // SIGINT lands in the steps after it, between two periodic checkpoints.
  kill(pid, SIGINT);
  ASSERT_EQ(waitFor(pid), 130) << "the run ended before the signal; lengthen the case\n"
                               << readFile(root / "log1.txt");
  const std::string log1 = readFile(root / "log1.txt");
  EXPECT_NE(log1.find("stopped by SIGINT"), std::string::npos) << log1;
  EXPECT_NE(log1.find("continue with: undex run --resume " + out.string()), std::string::npos)
      << log1;
  const auto stopped = undex::io::readCheckpoint(out / "checkpoint.h5");
  EXPECT_GT(stopped.clock.step, 0);
  EXPECT_LT(stopped.clock.time, 60e-6);

  // Running it again without a flag is refused and changes nothing.
  EXPECT_EQ(run({"run", kCase.string(), "--output", root.string()}, root / "log2.txt"), 2);
  EXPECT_NE(readFile(root / "log2.txt").find("an earlier run is here"), std::string::npos);
  EXPECT_EQ(undex::io::readCheckpoint(out / "checkpoint.h5").clock.step, stopped.clock.step);

  const int rc = run({"run", "--resume", out.string()}, root / "log3.txt");
  EXPECT_EQ(rc, 0) << readFile(root / "log3.txt");
  EXPECT_NE(readFile(root / "log3.txt").find("resuming case 'restart_tiny'"), std::string::npos);
  EXPECT_GE(undex::test::expectSameRunFiles(ref, out), 10);
  expectSameCheckpoint(ref / "checkpoint.h5", out / "checkpoint.h5");
}

// The same in 3D (tests/regression/cases/restart_tiny_3d.toml: an octant, no damage metrics,
// frames of a cut and of the plate): the checkpoint holds the 3D particles and the resumed run
// writes the uninterrupted run's files, bit for bit.
TEST(Restart, ThreeDimensionalSigintAndResumeIsBitIdentical) {
  const fs::path c3 = fs::path(UNDEX_RESTART_CASES) / "restart_tiny_3d.toml";
  const fs::path ref_root = freshDir("reference_3d");
  ASSERT_EQ(run({"run", c3.string(), "--output", ref_root.string(), "--threads", "1"},
                ref_root / "log.txt"),
            0)
      << readFile(ref_root / "log.txt");
  const fs::path ref = ref_root / "restart_tiny_3d";
  const fs::path root = freshDir("sigint_3d");
  const fs::path out = root / "restart_tiny_3d";
  const pid_t pid =
      spawn({"run", c3.string(), "--output", root.string(), "--threads", "1"}, root / "log1.txt");
  ASSERT_TRUE(waitForFile(pid, out / "checkpoint.h5")) << readFile(root / "log1.txt");
  kill(pid, SIGINT);
  ASSERT_EQ(waitFor(pid), 130) << "the run ended before the signal; lengthen the case\n"
                               << readFile(root / "log1.txt");
  const auto stopped = undex::io::readCheckpoint(out / "checkpoint.h5");
  EXPECT_EQ(stopped.dimension, 3);
  EXPECT_LT(stopped.clock.time, 60e-6);
  const int rc = run({"run", "--resume", out.string()}, root / "log2.txt");
  EXPECT_EQ(rc, 0) << readFile(root / "log2.txt");
  EXPECT_EQ(undex::test::expectSameRunFiles(ref, out), 13);  // 0, 5, ..., 60 us
  expectSameCheckpoint(ref / "checkpoint.h5", out / "checkpoint.h5");
  EXPECT_TRUE(fs::exists(out / "frames" / "solid_00012.png"));
}

TEST(Restart, SigtermAndForeignCaseRefused) {
  const fs::path root = freshDir("sigterm");
  const fs::path out = root / "restart_tiny";
  const pid_t pid = spawn({"run", kCase.string(), "--output", root.string(), "--threads", "1"},
                          root / "log1.txt");
  ASSERT_TRUE(waitForFile(pid, out / "checkpoint.h5"));
  kill(pid, SIGTERM);
  ASSERT_EQ(waitFor(pid), 143) << readFile(root / "log1.txt");
  EXPECT_NE(readFile(root / "log1.txt").find("stopped by SIGTERM"), std::string::npos);
  // Resuming with another case file is refused with a clear message.
  const fs::path other = root / "other.toml";
  std::ofstream(other) << readFile(kCase) << "# edited\n";
  EXPECT_EQ(run({"run", other.string(), "--resume", out.string()}, root / "log2.txt"), 2);
  const std::string log2 = readFile(root / "log2.txt");
  EXPECT_NE(log2.find("is not the case file the checkpoint"), std::string::npos) << log2;
  // --resume and --overwrite exclude each other.
  EXPECT_NE(run({"run", "--resume", out.string(), "--overwrite"}, root / "log3.txt"), 0);
  // A folder without a checkpoint.
  EXPECT_EQ(run({"run", "--resume", root.string()}, root / "log4.txt"), 2);
  EXPECT_NE(readFile(root / "log4.txt").find("no checkpoint here"), std::string::npos);
}

TEST(Restart, UnwritableOutputStopsWithCode4AndKeepsCheckpoint) {
  const fs::path ref = referenceRun();
  const fs::path root = freshDir("unwritable");
  const fs::path out = root / "restart_tiny";
  const pid_t pid = spawn({"run", kCase.string(), "--output", root.string(), "--threads", "1"},
                          root / "log1.txt");
  ASSERT_TRUE(waitForFile(pid, out / "checkpoint.h5"));
  // The series folder becomes a plain file: every later .vtp write fails (ENOTDIR), as root too.
  // The run is stopped meanwhile, so that it cannot write into the folder being removed.
  ASSERT_EQ(kill(pid, SIGSTOP), 0);
  int stop_status = 0;
  ASSERT_EQ(waitpid(pid, &stop_status, WUNTRACED), pid);
  ASSERT_TRUE(WIFSTOPPED(stop_status)) << "the run ended before the output could be broken";
  fs::remove_all(out / "vtp");
  std::ofstream(out / "vtp") << "in the way\n";
  ASSERT_EQ(kill(pid, SIGCONT), 0);
  ASSERT_EQ(waitFor(pid), 4) << readFile(root / "log1.txt");
  const std::string log1 = readFile(root / "log1.txt");
  EXPECT_NE(log1.find("cannot write output"), std::string::npos) << log1;
  EXPECT_NE(log1.find("the last good checkpoint is " + (out / "checkpoint.h5").string()),
            std::string::npos)
      << log1;
  EXPECT_NE(log1.find("resume with: undex run --resume"), std::string::npos) << log1;
  const auto kept = undex::io::readCheckpoint(out / "checkpoint.h5");
  EXPECT_GT(kept.clock.step, 0);
  // Fix the folder and resume: the CSV series come out as in the uninterrupted run.
  fs::remove(out / "vtp");
  EXPECT_EQ(run({"run", "--resume", out.string()}, root / "log2.txt"), 0)
      << readFile(root / "log2.txt");
  EXPECT_EQ(readFile(ref / "energy.csv"), readFile(out / "energy.csv"));
  EXPECT_EQ(readFile(ref / "probes.csv"), readFile(out / "probes.csv"));
}

TEST(Restart, FullDiskStopsWithCode4) {
  const fs::path root = freshDir("full_disk");
  const fs::path out = root / "restart_tiny";
  // 200 kB per file: the case file, CSVs and .vtp files fit, the 0.7 MB checkpoint does not.
  const int rc = run({"run", kCase.string(), "--output", root.string(), "--threads", "1"},
                     root / "log.txt", 200 * 1024);
  const std::string log = readFile(root / "log.txt");
  EXPECT_EQ(rc, 4) << log;
  EXPECT_NE(log.find("cannot write " + (out / "checkpoint.h5").string()), std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;
  EXPECT_NE(log.find("no checkpoint was written yet"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
  for (const auto& e : fs::directory_iterator(out))  // no temporary debris
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// Runs the tiny case with `numerics_line` added to its [numerics] table, in a fresh folder
// `name`; returns the exit code and fills `log`.
int runTinyWith(const std::string& name, const std::string& numerics_line, std::string& log) {
  const fs::path root = freshDir(name);
  std::string text = readFile(kCase);
  text.replace(text.find("[numerics]\n"), 11, "[numerics]\n" + numerics_line + "\n");
  const fs::path c = root / "restart_tiny.toml";
  std::ofstream(c) << text;
  const int rc =
      run({"run", c.string(), "--output", root.string(), "--threads", "1"}, root / "log.txt");
  log = readFile(root / "log.txt");
  return rc;
}

TEST(Restart, ParticleLeavingTheDomainStopsWithCode3AndDump) {
  // No margin: the water's free surface leaves the initial bounding box as soon as the shock
  // reaches it.
  std::string log;
  EXPECT_EQ(runTinyWith("blowup", "domain_margin = 0", log), 3) << log;
  EXPECT_NE(log.find("particle left the domain"), std::string::npos) << log;
  EXPECT_NE(log.find("blowup_neighbourhood.csv"), std::string::npos) << log;
  const std::string dump = readFile(fs::path(UNDEX_TEST_OUTPUT_DIR) /
                                    "restart/blowup/restart_tiny/blowup_neighbourhood.csv");
  EXPECT_EQ(dump.rfind("id,material,body,x_m", 0), 0u);
  EXPECT_GT(std::count(dump.begin(), dump.end(), '\n'), 3);
}

// CFL factor 1.0, beyond the stable limit: the run stays finite for a while, but its total energy
// grows (1.15 % by step 19, measured); the energy guard stops it with exit code 3 instead of
// writing a wrong result to the end (at the default 0.3 the drift is ~1e-4).
TEST(Restart, OverlargeCflIsStoppedByTheEnergyGuard) {
  std::string log;
  EXPECT_EQ(runTinyWith("cfl", "cfl = 1.0", log), 3) << log;
  EXPECT_NE(log.find("the run is unstable; reduce numerics.cfl"), std::string::npos) << log;
}

}  // namespace
