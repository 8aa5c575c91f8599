// `undex study` end to end. speed-accuracy --quick: the CSV has a row per problem × method ×
// resolution with finite errors for the stable methods, and the charts are written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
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
  EXPECT_EQ(rows, 4 * 5 + 2 * 8 + 6 * 4 + 10 * 6);  // density ratio, CFL, tension, shell
  EXPECT_TRUE(quoted_row);
  EXPECT_GT(unstable, 0);
  EXPECT_EQ(shell_unstable, 0);
  for (const char* s : {"density_ratio", "cfl", "tension", "shell"})
    EXPECT_TRUE(fs::exists(out / (std::string("stability_") + s + ".png"))) << s;
  EXPECT_TRUE(fs::exists(out / "stability_shell_error.png"));  // the shell's error chart
}

namespace {

std::vector<std::vector<std::string>> readCsvRows(const fs::path& file, std::string& header) {
  std::ifstream in(file);
  std::getline(in, header);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(undex::io::splitCsvLine(line));
  return rows;
}

int runUndex(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string("env -u DISPLAY ") + UNDEX_EXE + " " + args + " > " + log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

}  // namespace

// `undex study damage` end to end at dx 40 mm to 20 µs (about 8 s): every hull × setting has a
// row, the settings reach the solver (a lower failure strain fails more of the shell; the
// quadratic solid gradient takes more steps, its stiffness bound on dt), a second call runs
// nothing again, and a plain `undex run` of the case given by --reuse stands in for the
// baseline with the same numbers.
TEST(StudySmoke, DamageStudyRunsEverySettingAndResumes) {
  const fs::path out = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_damage";
  const fs::path log = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_damage.log";
  fs::remove_all(out);
  const std::string args =
      "study damage --resolution 8 --resolutions 8 --end-time \"20 us\" "
      "--threads 1 --output " +
      out.string();
  ASSERT_EQ(runUndex(args, log), 0);
  std::string header;
  const auto rows = readCsvRows(out / "damage.csv", header);
  EXPECT_EQ(header,
            "hull,setting,label,dx_mm,particles,steps,wall_s,energy_drift,K,lost,H,failed,K_inner,"
            "H_inner,N_A,N_B,reused,status");
  ASSERT_EQ(rows.size(), 2u * 8u);  // 2 hulls × 8 settings, the baseline at one resolution
  std::map<std::string, std::vector<std::string>> single;  // setting → row of the single hull
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 18u);
    EXPECT_EQ(r[17], "done") << r[0] << " " << r[1];
    EXPECT_EQ(r[16], "0");
    if (r[0] == "single_hull") single[r[1]] = r;
  }
  ASSERT_EQ(single.size(), 8u);
  auto failed = [&](const char* s) { return std::stod(single[s][11]); };
  // Measured 0.0082, 0.0070, 0.0056, 0.0048: the same load fails more of the shell the lower the
  // strain it takes. Equal neighbours are allowed (a coarse ring fails whole particles).
  EXPECT_GE(failed("ef0.1"), failed("ef0.2"));
  EXPECT_GE(failed("ef0.2"), failed("ef0.3"));
  EXPECT_GE(failed("ef0.3"), failed("ef0.5"));
  EXPECT_GT(failed("ef0.1"), failed("ef0.5"));
  EXPECT_GT(std::stod(single["quadratic"][5]), 1.3 * std::stod(single["ef0.3"][5]));  // 138 / 79
  EXPECT_GT(std::stod(single["quadratic_wendland"][5]), 1.3 * std::stod(single["ef0.3"][5]));
  // The solid pairs' kernel reaches the solver: another run than the quadratic one.
  EXPECT_NE(single["quadratic_wendland"][10], single["quadratic"][10]);  // H
  for (const char* h : {"single_hull", "double_hull_100"})
    for (const char* m : {"K", "lost", "N_A", "N_B", "H", "failed"})
      EXPECT_TRUE(fs::exists(out / (std::string("damage_") + h + "_" + m + ".png"))) << h << m;
  std::ifstream md(out / "damage.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("## Which settings reproduce the paper"), std::string::npos);

  // Again: every run is found finished, none is run.
  ASSERT_EQ(runUndex(args, log), 0);
  std::ifstream again(log);
  const std::string again_text((std::istreambuf_iterator<char>(again)), {});
  EXPECT_EQ(again_text.find("running"), std::string::npos);
  const auto rows_again = readCsvRows(out / "damage.csv", header);
  ASSERT_EQ(rows_again.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows_again[k][16], "1");

  // --reuse: a plain run of the case at the same dx and end time is the baseline if it ran with
  // the baseline's kernel form of the solid stress; the case file as it is relies on the default
  // (the quadratic gradient with Wendland C2 solid pairs), so it is not taken.
  const fs::path plain = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_damage_plain";
  const fs::path out2 = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_damage_reuse";
  const auto plainRunThenReuse = [&](const std::string& case_path) {
    fs::remove_all(plain);
    fs::remove_all(out2);
    EXPECT_EQ(
        runUndex("run " + case_path +
                     " --resolution 8 --end-time \"20 us\" --threads 1 --no-frames --output " +
                     plain.string(),
                 log),
        0);
    EXPECT_EQ(runUndex("study damage --only single_hull,ef0.3 --resolution 8 --resolutions 8 "
                       "--end-time \"20 us\" --threads 1 --reuse " +
                           plain.string() + " --output " + out2.string(),
                       log),
              0);
    return readCsvRows(out2 / "damage.csv", header);
  };
  const std::string case_text = [] {
    std::ifstream in(std::string(UNDEX_SOURCE_DIR) + "/cases/single_hull.toml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  const fs::path kernel_case = fs::path(UNDEX_TEST_OUTPUT_DIR) / "single_hull.toml";
  {
    std::string text = case_text;
    const std::size_t at = text.find("[numerics]\n");
    ASSERT_NE(at, std::string::npos);
    text.insert(at + 11, "solid_gradient = \"kernel\"\n");
    std::ofstream(kernel_case) << text;
  }
  auto reused = plainRunThenReuse(std::string(UNDEX_SOURCE_DIR) + "/cases/single_hull.toml");
  ASSERT_EQ(reused.size(), 1u);
  EXPECT_EQ(reused[0][16], "0");  // run, not reused
  EXPECT_TRUE(fs::exists(out2 / "damage_runs"));
  reused = plainRunThenReuse(kernel_case.string());
  ASSERT_EQ(reused.size(), 1u);
  EXPECT_EQ(reused[0][16], "1");
  for (std::size_t c = 8; c < 16; ++c) EXPECT_EQ(reused[0][c], single["ef0.3"][c]) << c;
  EXPECT_FALSE(fs::exists(out2 / "damage_runs"));  // nothing was run

  // --collect-only in an empty folder: every row "not run", nothing run.
  const fs::path out3 = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_damage_collect";
  fs::remove_all(out3);
  ASSERT_EQ(runUndex("study damage --collect-only --resolution 8 --resolutions 8 --output " +
                         out3.string(),
                     log),
            0);
  const auto collected = readCsvRows(out3 / "damage.csv", header);
  ASSERT_EQ(collected.size(), 2u * 8u);
  for (const auto& r : collected) EXPECT_EQ(r[17], "not run");
  EXPECT_FALSE(fs::exists(out3 / "damage_runs"));
}

// `undex study axisymmetric --quick` end to end (about 5 s on one thread): the r–z section with a
// table row per probe and per Taylor resolution, each part's CSV with every cell, and the charts.
// The numbers are coarse (R0/dx 5 and 10, 3 and 6 across the bar) and checked only for what
// holds at any resolution: the peaks below the 1D reference (the smeared front clips them, never
// above), the arrivals within 3 % of it (measured −2.0 … +0.1 % here), and the mushroom growing
// with resolution towards the specimen's D_f from below. Then `--only taylor` again into the same
// folder: the spheres' tables and CSVs are kept, byte for byte, and the Taylor CSV comes out the
// same again (the wall times in its table differ).
TEST(StudySmoke, AxisymmetricQuickWritesTablesCsvAndCharts) {
  const fs::path out = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_axisymmetric";
  const fs::path log = fs::path(UNDEX_TEST_OUTPUT_DIR) / "study_axisymmetric.log";
  fs::remove_all(out);
  const auto study = [&](const std::string& args) {
    const std::string cmd = std::string("env -u DISPLAY ") + UNDEX_EXE +
                            " study axisymmetric --quick --threads 1 --output " + out.string() +
                            " " + args + " >> " + log.string() + " 2>&1";
    return std::system(cmd.c_str());
  };
  const auto read = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  ASSERT_EQ(study(""), 0);
  const std::string md = read(out / "axisymmetric.md");
  EXPECT_EQ(md.rfind("## Axisymmetric (r–z) verification", 0), 0u);
  for (const char* p :
       {"| axis_0.5m |", "| side_0.5m |", "| axis_1.5m |", "| side_1.5m |", "| 3 |", "| 6 |"})
    EXPECT_NE(md.find(p), std::string::npos) << p;

  int sphere_rows = 0;
  for (const char* part :
       {"axisymmetric_sphere_1kg.csv", "axisymmetric_sphere_51kg.csv",
        "axisymmetric_sphere_1kg_fine.csv", "axisymmetric_sphere_1kg_fine_1m.csv",
        "axisymmetric_sphere_51kg_fine.csv"}) {
    std::ifstream sphere(out / part);
    std::string line;
    std::getline(sphere, line);
    const std::size_t cols = undex::io::splitCsvLine(line).size();
    EXPECT_EQ(cols, 13u) << line;
    while (std::getline(sphere, line)) {
      const auto c = undex::io::splitCsvLine(line);
      ASSERT_EQ(c.size(), cols) << line;
      ++sphere_rows;
      const double p = std::stod(c[5]), p_ref = std::stod(c[6]);
      const double ta = std::stod(c[7]), ta_ref = std::stod(c[8]);
      EXPECT_GT(p, 0.5 * p_ref) << line;
      EXPECT_LT(p, p_ref) << line;
      EXPECT_LT(std::abs(ta / ta_ref - 1.0), 0.03) << line;
    }
  }
  // 1 kg at 0.5 m (three times: two dx and the wide run), 51.2 kg at 1.5 m (two dx) and 1 kg at
  // 1.0 m, axis and side
  EXPECT_EQ(sphere_rows, 12);

  std::ifstream taylor(out / "axisymmetric_taylor.csv");
  std::string line;
  std::getline(taylor, line);
  const std::size_t taylor_cols = undex::io::splitCsvLine(line).size();
  EXPECT_EQ(taylor_cols, 10u) << line;
  std::vector<double> face;
  while (std::getline(taylor, line)) {
    const auto c = undex::io::splitCsvLine(line);
    ASSERT_EQ(c.size(), taylor_cols) << line;
    face.push_back(std::stod(c[5]) / std::stod(c[6]));
  }
  ASSERT_EQ(face.size(), 2u);  // 3 and 6 across
  EXPECT_LT(face[0], face[1]);
  EXPECT_LT(face[1], 1.0);
  for (const char* f : {"axisymmetric_free_field_sphere_1kg_0.5m.png",
                        "axisymmetric_free_field_sphere_1kg_fine_0.5m.png",
                        "axisymmetric_free_field_sphere_1kg_fine_wide_1m.png",
                        "axisymmetric_free_field_sphere_51kg_1.5m.png",
                        "axisymmetric_free_field_sphere_51kg_fine_1.5m.png",
                        "axisymmetric_taylor_convergence.png", "axisymmetric_taylor_profile.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  const std::string sphere_md = read(out / "axisymmetric_sphere_51kg.md");
  const std::string sphere_csv = read(out / "axisymmetric_sphere_51kg.csv");
  const std::string taylor_csv = read(out / "axisymmetric_taylor.csv");
  ASSERT_EQ(study("--only taylor"), 0);
  EXPECT_EQ(read(out / "axisymmetric_sphere_51kg.csv"), sphere_csv);
  EXPECT_EQ(read(out / "axisymmetric_taylor.csv"), taylor_csv);  // a run is deterministic
  const std::string md2 = read(out / "axisymmetric.md");
  EXPECT_NE(md2.find(sphere_md), std::string::npos);
  EXPECT_NE(md2.find("| axis_0.5m |"), std::string::npos);  // the 1 kg part kept too
  EXPECT_NE(md2.find("| 6 |"), std::string::npos);          // and the Taylor part written again
}
