// End-to-end smoke test of the damage analysis and the report: `undex run` on two tiny cases (a
// plate over a charge, and a charge in water named free_field) for a few microseconds each, then
// `undex report` on them and on a folder that does not exist. Checks that damage.csv holds
// finite numbers with the expected columns, that the plots and report.md are written, and that
// the missing case is reported as "not run". Seconds; label regression.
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

const char* kPlate = R"toml(
[case]
name = "smoke_plate"
end_time = "20 us"
charge_radius = "15 mm"
[numerics]
dx = "4 mm"
symmetry = ["x=0"]
[materials.tnt]
preset = "tnt"
[materials.water]
preset = "water"
[materials.steel]
preset = "steel"
[[bodies]]
name = "plate"
material = "steel"
shape = "rectangle"
min = [-0.1, 0.0]
max = [0.0, 0.012]
[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
center = [0.0, -0.015]
radius = "15 mm"
[[bodies]]
name = "water"
material = "water"
shape = "rectangle"
min = [-0.1, -0.1]
max = [0.0, 0.0]
subtract_bodies = ["charge"]
[detonation]
point = [0.0, -0.015]
[[probes]]
name = "A"
position = [0.0, 0.002]
quantity = "displacement"
[output]
interval = "5 us"
image_size = 64
)toml";

const char* kFreeField = R"toml(
[case]
name = "free_field"
end_time = "30 us"
[numerics]
dx = "4 mm"
symmetry = ["x=0"]
[materials.tnt]
preset = "tnt"
[materials.water]
preset = "water"
[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
radius = "15 mm"
[[bodies]]
name = "water"
material = "water"
shape = "disk"
radius = "0.12 m"
subtract_bodies = ["charge"]
[detonation]
point = [0.0, 0.0]
[[probes]]
name = "p1"
position = [-0.05, 0.0]
[[probes]]
name = "p2"
position = [-0.08, 0.0]
[output]
interval = "2 us"
image_size = 64
)toml";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args) {
  const std::string cmd = std::string("env -u DISPLAY ") + UNDEX_EXE + " " + args + " > /dev/null";
  return std::system(cmd.c_str());
}

TEST(AnalysisSmoke, RunWritesDamageAndReportComparesCases) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / "analysis_smoke";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "smoke_plate.toml") << kPlate;
  std::ofstream(dir / "free_field.toml") << kFreeField;
  const std::string out = (dir / "output").string();
  ASSERT_EQ(run("run " + (dir / "smoke_plate.toml").string() + " --threads 1 --output " + out), 0);
  ASSERT_EQ(run("run " + (dir / "free_field.toml").string() + " --threads 1 --output " + out), 0);

  // damage.csv: header with the plate's metrics, rows of finite numbers (0 µs … 20 µs: 5 rows).
  std::istringstream csv(read(dir / "output/smoke_plate/damage.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line,
            "time_s,K_plate_over_R,lost_plate_over_R,H_plate_over_R,H_sigmaA_plate_over_R,"
            "H_sigmaB_plate_over_R,failed_plate_fraction,N_A_over_R");
  int rows = 0;
  std::vector<double> last;
  while (std::getline(csv, line)) {
    ++rows;
    last.clear();
    std::istringstream cells(line);
    std::string c;
    while (std::getline(cells, c, ',')) last.push_back(std::stod(c));
    for (double v : last) EXPECT_TRUE(std::isfinite(v)) << line;
  }
  EXPECT_GE(rows, 5);
  ASSERT_EQ(last.size(), 8u);
  EXPECT_GT(last[7], 0.0);  // the plate over the charge has moved
  EXPECT_GT(last[4], 0.0);  // and seen more than σ_A = 355 MPa at the contact point
  EXPECT_NE(read(dir / "output/smoke_plate/run_info.toml").find("dx_m = 0.004"), std::string::npos);
  // The steel's stress divergence as the case-file defaults resolved it (plane strain, strength:
  // the quadratic gradient with Wendland C2 solid pairs); no strength: the kernel form.
  EXPECT_NE(read(dir / "output/smoke_plate/run_info.toml")
                .find("solid_stress = \"quadratic, wendland_c2 solid pairs\""),
            std::string::npos);
  EXPECT_NE(read(dir / "output/free_field/run_info.toml").find("solid_stress = \"kernel\""),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "output/smoke_plate/damage_K.png"));
  EXPECT_TRUE(fs::exists(dir / "output/smoke_plate/damage_N.png"));
  EXPECT_FALSE(fs::exists(dir / "output/free_field/damage.csv"));  // no shell: no damage file

  const fs::path rep = dir / "report";
  ASSERT_EQ(run("report " + out + "/smoke_plate " + out + "/free_field " + out +
                "/double_hull_100 --output " + rep.string()),
            0);
  const std::string md = read(rep / "report.md");
  EXPECT_NE(md.find("| smoke_plate |"), std::string::npos);
  EXPECT_NE(md.find("| quadratic, wendland_c2 solid pairs | 0.020 |"), std::string::npos) << md;
  EXPECT_NE(md.find("not run (folder does not exist)"), std::string::npos);
  EXPECT_NE(md.find("| p1 |"), std::string::npos);  // the free-field table
  EXPECT_NE(md.find("| smoke_plate | `K_plate_over_R` |"), std::string::npos);  // all metrics
  EXPECT_TRUE(fs::exists(rep / "report_free_field.png"));
  EXPECT_TRUE(fs::exists(rep / "report_N_A.png"));

  // `undex analyse` recomputes damage.csv from the .vtp series: K, the lost length, H, the failed
  // fraction and N (columns 1, 2, 3, 6, 7) are the run's exactly; the σ_A/σ_B columns only see
  // output times, so they are at most the run's (which samples the peak pressure every step).
  const fs::path post = dir / "output/smoke_plate_post";
  fs::remove_all(post);
  fs::copy(dir / "output/smoke_plate", post, fs::copy_options::recursive);
  fs::remove(post / "damage.csv");
  ASSERT_EQ(run("analyse " + post.string()), 0);
  std::istringstream a(read(dir / "output/smoke_plate/damage.csv")), b(read(post / "damage.csv"));
  std::string la, lb;
  int compared = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    if (la.rfind("time_s", 0) == 0) {
      EXPECT_EQ(la, lb);
      continue;
    }
    std::vector<double> va, vb;
    for (auto [line, v] : {std::pair{&la, &va}, std::pair{&lb, &vb}}) {
      std::istringstream row(*line);
      std::string cell;
      while (std::getline(row, cell, ',')) v->push_back(std::stod(cell));
    }
    ASSERT_EQ(va.size(), vb.size());
    for (std::size_t c : {0u, 1u, 2u, 3u, 6u, 7u}) EXPECT_DOUBLE_EQ(va[c], vb[c]) << "column " << c;
    for (std::size_t c : {4u, 5u}) EXPECT_LE(vb[c], va[c] + 1e-12) << "column " << c;
    ++compared;
  }
  EXPECT_GE(compared, 5);
}

// The report's comparison between fills: the double hulls at 0 and 100 % are shared by every
// fill reading, the part fills are compared within their own reading (README, "The interlayer
// fill"), and the runs table says which fill each run has. dx 40 mm, 10 µs: seconds.
TEST(AnalysisSmoke, ReportComparesDoubleHullsWithinEachFillReading) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / "analysis_smoke_fills";
  fs::remove_all(dir);
  const std::string out = (dir / "output").string();
  std::string folders;
  for (const char* c : {"double_hull_0", "double_hull_modelled_50", "double_hull_layer_inner_50",
                        "double_hull_100"}) {
    ASSERT_EQ(
        run(std::string("run ") + UNDEX_SOURCE_DIR + "/cases/" + c +
            ".toml --resolution 8 --end-time \"10 us\" --no-frames --threads 1 --output " + out),
        0)
        << c;
    folders += " " + out + "/" + c;
  }
  ASSERT_EQ(run("report" + folders + " --output " + (dir / "report").string()), 0);
  const std::string md = read(dir / "report/report.md");
  EXPECT_NE(md.find("| 0 % |"), std::string::npos);
  EXPECT_NE(md.find("| 50 % (modelled) |"), std::string::npos);
  EXPECT_NE(md.find("| 50 % (layer_inner) |"), std::string::npos);
  EXPECT_NE(md.find("| 100 % |"), std::string::npos);
  for (const std::string reading : {"modelled", "layer_inner"}) {
    const std::size_t at =
        md.find("| more interlayer water ⇒ larger deflection N_A [fill: " + reading + "] |");
    ASSERT_NE(at, std::string::npos) << reading;
    const std::string line = md.substr(at, md.find('\n', at) - at);
    for (const char* f : {"0 % = ", "50 % = ", "100 % = "})
      EXPECT_NE(line.find(f), std::string::npos) << reading << ": " << line;
  }
}

}  // namespace
