// `undex study speed-accuracy --quick` end to end: the CSV has a row per problem × method ×
// resolution with finite errors for the stable methods, and the charts are written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
