// `undex study speed-accuracy --quick` end to end: the CSV has a row per problem × method ×
// resolution with finite errors for the stable methods, and the charts are written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv.hpp"

#ifndef UNDEX_EXE
#error "define UNDEX_EXE (path of the undex executable)"
#endif

namespace fs = std::filesystem;

TEST(StudySmoke, SpeedAccuracyQuickWritesCsvAndCharts) {
  const fs::path out = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study";
  fs::remove_all(out);
  const std::string cmd = std::string("env -u DISPLAY ") + UNDEX_EXE +
                          " study speed-accuracy --quick --output " + out.string() + " > " +
                          (fs::path(UNDEX_TEST_OUTPUT_DIR) / "study.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "speed_accuracy.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "problem,method,resolution,particles,steps,wall_s,error,blew_up,energy_drift");
  int rows = 0, blew_up = 0;
  while (std::getline(in, line)) {
    ++rows;
    blew_up += line.substr(line.rfind(',', line.rfind(',') - 1) + 1, 1) == "1";
  }
  // 3 tube problems × 7 methods × 2 resolutions, and the 2D free field × 7 methods at one
  // (dx 40 mm); only the standard form on the water–gas tube (density ratio 1000) blows up
  // (2 rows).
  EXPECT_EQ(rows, 3 * 7 * 2 + 7);
  EXPECT_EQ(blew_up, 2);
  for (const char* p : {"sod", "water_gas", "cj_water", "free_field_2d"})
    EXPECT_TRUE(fs::exists(out / (std::string("speed_accuracy_") + p + ".png"))) << p;
}

// `undex study stability` end to end (about 10 s): every CSV row has all 11 cells (row names such
// as "Eq. 6, own stress" are quoted), each sweep's map is written, and the map holds both verdicts
// (the tension box without artificial stress pairs; the shell sweep is stable throughout).
TEST(StudySmoke, StabilityWritesParseableCsvAndMaps) {
  const fs::path out = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_stability";
  fs::remove_all(out);
  const std::string cmd =
      std::string("env -u DISPLAY ") + UNDEX_EXE + " study stability --output " + out.string() +
      " > " + (fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_stability.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "stability.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(undex::io::splitCsvLine(line).size(), 11u) << line;
  int rows = 0, unstable = 0, shell_unstable = 0;
  bool quoted_row = false;
  while (std::getline(in, line)) {
    const auto cells = undex::io::splitCsvLine(line);
    ASSERT_EQ(cells.size(), 11u) << line;
    ++rows;
    unstable += cells[3] == "0";
    shell_unstable += cells[0] == "shell" && cells[3] == "0";
    quoted_row |= cells[1] == "Eq. 6, own stress";
  }
  EXPECT_EQ(rows, 4 * 5 + 2 * 8 + 4 * 4 + 8 * 6);  // density ratio, CFL, tension, shell
  EXPECT_TRUE(quoted_row);
  EXPECT_GT(unstable, 0);
  EXPECT_EQ(shell_unstable, 0);
  for (const char* s : {"density_ratio", "cfl", "tension", "shell"})
    EXPECT_TRUE(fs::exists(out / (std::string("stability_") + s + ".png"))) << s;
  EXPECT_TRUE(fs::exists(out / "stability_shell_error.png"));  // the shell's error chart
}
