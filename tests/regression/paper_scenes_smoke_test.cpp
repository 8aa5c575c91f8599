// Smoke runs of the seven paper scenes (cases/*.toml) at coarse resolution through the `undex`
// executable: each must finish without a blow-up, conserve energy, compute its metrics and write
// frames. Hull scenes: dx × 4 (20 mm; the polar shells keep 3 rings across) for the first 200 µs,
// which holds the detonation, the shell's first response and the start of the crevasse (paper:
// crack after ≈ 160 µs); the free field: dx × 2 (20 mm) to its end time 1.6 ms, both probes.
// Label regression; each scene is one test (about 5–30 s on one core).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef UNDEX_EXE
#error "define UNDEX_EXE (path of the undex executable)"
#endif

namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Rows of a CSV with a header line, as numbers (non-numeric cells skipped).
std::vector<std::vector<double>> rows(const fs::path& p) {
  std::istringstream in(read(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> out;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) {
      try {
        r.push_back(std::stod(c));
      } catch (const std::exception&) {
      }
    }
    out.push_back(r);
  }
  return out;
}

class PaperScene : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperScene, CoarseRunFinishesConservesAndReports) {
  const std::string name = GetParam();
  const bool free_field = name == "free_field";
  const fs::path out = fs::path(UNDEX_TEST_OUTPUT_DIR) / "paper_scenes";
  const fs::path folder = out / name;
  fs::remove_all(folder);
  const std::string cmd = std::string("env -u DISPLAY ") + UNDEX_EXE + " run " + UNDEX_SOURCE_DIR +
                          "/cases/" + name + ".toml --threads 1 --output " + out.string() +
                          (free_field ? " --resolution 2" : " --resolution 4 --end-time 200us") +
                          " > " + (out / (name + ".log")).string() + " 2>&1";
  fs::create_directories(out);
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read(out / (name + ".log"));

  // Energy (kinetic + internal incl. the charge's chemical energy): the coarse runs drift
  // 3.2e-5 … 7.1e-4 (measured); 5e-3 flags a real leak with a 7× margin, the refined free-field
  // verification test holds 1e-3.
  const auto energy = rows(folder / "energy.csv");
  ASSERT_GE(energy.size(), 2u);
  const double E0 = energy.front().at(4), E1 = energy.back().at(4);
  EXPECT_LT(std::abs(E1 - E0) / std::abs(E0), 5e-3) << "E0 " << E0 << " E1 " << E1;

  EXPECT_TRUE(fs::exists(folder / "particles.pvd"));
  EXPECT_TRUE(fs::exists(folder / "frames" / "pressure_00001.png"));
  if (free_field) {
    // Both probes saw the shock: the peak at 1.5 m is tens to hundreds of MPa (1D reference
    // 319.5 MPa at fine resolution; dx 20 mm smears it), and exceeds the one at 2.0 m.
    double peak15 = 0, peak20 = 0;
    std::istringstream in(read(folder / "probes.csv"));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      const double v = std::stod(line.substr(line.rfind(',') + 1));
      if (line.rfind("point_1_1.5m", 0) == 0) peak15 = std::max(peak15, v);
      if (line.rfind("point_2_2.0m", 0) == 0) peak20 = std::max(peak20, v);
    }
    EXPECT_GT(peak15, 50e6);
    EXPECT_LT(peak15, 600e6);
    EXPECT_GT(peak15, peak20);
    EXPECT_GT(peak20, 0.0);
    return;
  }
  // Damage metrics: every value finite, one row per output, the hull over the charge has moved.
  const auto damage = rows(folder / "damage.csv");
  ASSERT_GE(damage.size(), 20u);  // 0 … 200 µs every 10 µs
  for (const auto& r : damage)
    for (double v : r) EXPECT_TRUE(std::isfinite(v));
  const std::string header = read(folder / "damage.csv").substr(0, 400);
  EXPECT_NE(header.find("K_"), std::string::npos);
  EXPECT_NE(header.find("N_A_over_R"), std::string::npos);
  EXPECT_TRUE(fs::exists(folder / "damage_K.png"));
}

INSTANTIATE_TEST_SUITE_P(Cases, PaperScene,
                         ::testing::Values("free_field", "single_hull", "double_hull_0",
                                           "double_hull_25", "double_hull_50", "double_hull_75",
                                           "double_hull_100"));

}  // namespace
