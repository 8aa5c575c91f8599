// What `undex run` writes besides the solver's state, end to end on tiny cases: probes sampled
// after every step (or every output.probe_interval), the revolved 3D series of an r–z scene
// (output.revolve_sectors) and the plate metrics of cases/plate_contact_rz.toml.
// Seconds each on one thread; label regression.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <omp.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "case/case_file.hpp"
#include "geometry/lattice.hpp"
#include "geometry/lattice3d.hpp"
#include "render/poly_data.hpp"
#include "render/pvd.hpp"
#include "run_undex.hpp"
#include "sph/scene_setup.hpp"

namespace {

namespace fs = std::filesystem;
using undex::test::readFile;
using undex::test::run;

const fs::path kTinyCase = fs::path(UNDEX_RESTART_CASES) / "restart_tiny.toml";

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::path(UNDEX_TEST_OUTPUT_DIR) / "run_outputs" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// `text` with `line` added after the (unique) line `after`.
std::string withLine(std::string text, const std::string& after, const std::string& line) {
  const std::size_t at = text.find(after + "\n");
  EXPECT_NE(at, std::string::npos) << after;
  EXPECT_EQ(text.find(after + "\n", at + 1), std::string::npos) << after;
  text.insert(at + after.size() + 1, line + "\n");
  return text;
}

// Runs the case text `text` (written as <dir>/<file>) with `args` into <dir>; returns the run
// folder <dir>/<case name>.
fs::path runCase(const fs::path& dir, const std::string& file, const std::string& text,
                 const std::string& name, std::vector<std::string> args = {}) {
  const fs::path c = dir / file;
  std::ofstream(c) << text;
  std::vector<std::string> all = {"run", c.string(), "--output", dir.string(), "--threads", "1"};
  all.insert(all.end(), args.begin(), args.end());
  const int rc = run(all, dir / "log.txt");
  EXPECT_EQ(rc, 0) << readFile(dir / "log.txt");
  return dir / name;
}

struct Sample {
  double t, v;
  std::string line;  // as written: "name,quantity,time,value"
};
// probes.csv by probe name.
std::map<std::string, std::vector<Sample>> readProbes(const fs::path& csv) {
  std::map<std::string, std::vector<Sample>> out;
  std::istringstream in(readFile(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "probe,quantity,time_s,value_SI");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    EXPECT_EQ(f.size(), 4u) << line;
    if (f.size() == 4) out[f[0]].push_back({std::stod(f[2]), std::stod(f[3]), line});
  }
  return out;
}

// Last step number of energy.csv (time_s,step,...).
long lastStep(const fs::path& csv) {
  std::istringstream in(readFile(csv));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  const std::size_t a = last.find(',');
  return std::stol(last.substr(a + 1, last.find(',', a + 1) - a - 1));
}

double peak(const std::vector<Sample>& s) {
  double m = -INFINITY;
  for (const Sample& x : s) m = std::max(m, x.v);
  return m;
}

// Default: a sample after every solver step (and at t = 0); with probe_interval = the output
// interval (5 us), one at each output time — which are the same steps' samples, line for line,
// since sampling does not touch the state. The pressure probe 15 mm from the 15 mm charge's
// surface sees the shock rise within one output interval: the step-by-step peak is higher.
TEST(ProbeSampling, EveryStepByDefaultAndEveryIntervalWhenGiven) {
  const std::string text = readFile(kTinyCase);
  const fs::path every = runCase(freshDir("every_step"), "tiny.toml", text, "restart_tiny");
  const fs::path at_outputs =
      runCase(freshDir("at_outputs"), "tiny.toml",
              withLine(text, "interval = \"5 us\"", "probe_interval = \"5 us\""), "restart_tiny");
  const auto fine = readProbes(every / "probes.csv"),
             coarse = readProbes(at_outputs / "probes.csv");
  ASSERT_EQ(fine.size(), 2u);
  ASSERT_EQ(coarse.size(), 2u);
  const long steps = lastStep(every / "energy.csv");
  EXPECT_GT(steps, 100);
  for (const char* name : {"p30", "d40"}) {
    SCOPED_TRACE(name);
    const auto& f = fine.at(name);
    const auto& c = coarse.at(name);
    EXPECT_EQ(static_cast<long>(f.size()), steps + 1);
    EXPECT_EQ(c.size(), 13u);  // t = 0, 5, …, 60 us
    // Every interval sample is the step-by-step sample of the same time, to the last digit.
    std::size_t k = 0;
    for (const Sample& s : c) {
      while (k < f.size() && f[k].line != s.line) ++k;
      EXPECT_LT(k, f.size()) << "not in the step-by-step series: " << s.line;
    }
    // Sample times increase, by one step each.
    for (std::size_t i = 1; i < f.size(); ++i) ASSERT_GT(f[i].t, f[i - 1].t);
  }
  const double p_fine = peak(fine.at("p30")), p_coarse = peak(coarse.at("p30"));
  fmt::print("p30 peak: every step {:.4g} Pa, every 5 us {:.4g} Pa\n", p_fine, p_coarse);
  EXPECT_GT(p_fine, 1.2 * p_coarse);
  // The energy and damage series are those of the output times either way.
  EXPECT_EQ(readFile(every / "energy.csv"), readFile(at_outputs / "energy.csv"));
  EXPECT_EQ(readFile(every / "damage.csv"), readFile(at_outputs / "damage.csv"));
}

// The pressure probe's series of `undex run` is Simulation::samplePressure after every step of
// the same scene, stepped here in this process (one thread, as the run): every sample to the 10
// digits probes.csv keeps, so its peak is the maximum over the step-by-step series exactly.
TEST(ProbeSampling, SeriesIsSamplePressureAfterEveryStep) {
  const fs::path dir = freshDir("in_process");
  std::string text = readFile(kTinyCase);
  text.replace(text.find("end_time = \"60 us\""), 18, "end_time = \"20 us\"");
  const fs::path out = runCase(dir, "tiny.toml", text, "restart_tiny");
  const auto series = readProbes(out / "probes.csv").at("p30");

  omp_set_num_threads(1);
  const undex::Scene scene = undex::parseCase(text, "tiny.toml");
  undex::Simulation<2> sim = undex::makeSimulation(scene, undex::buildParticles(scene));
  const undex::Vec2 probe = undex::xy(scene.probes[0].position_m);
  std::vector<std::string> mine = {fmt::format("{:.9e}", sim.samplePressure(probe))};
  double max_here = -INFINITY, step_s = 0.0, sample_s = 0.0;
  using Clock = std::chrono::steady_clock;
  while (sim.time() < scene.numerics.end_time_s * (1 - 1e-12)) {
    const auto t0 = Clock::now();
    sim.step();
    const auto t1 = Clock::now();
    const double p = sim.samplePressure(probe);
    sample_s += std::chrono::duration<double>(Clock::now() - t1).count();
    step_s += std::chrono::duration<double>(t1 - t0).count();
    max_here = std::max(max_here, p);
    mine.push_back(fmt::format("{:.9e}", p));
  }
  // What sampling a pressure probe after every step costs (a loop over all particles).
  fmt::print("{} particles, {} steps: one samplePressure per step took {:.3g} % of the step time\n",
             sim.particles().n_real, sim.stepCount(), 100 * sample_s / step_s);
  ASSERT_EQ(series.size(), mine.size());
  for (std::size_t k = 0; k < mine.size(); ++k)
    ASSERT_EQ(series[k].line.substr(series[k].line.rfind(',') + 1), mine[k]) << "sample " << k;
  EXPECT_EQ(fmt::format("{:.9e}", peak(series)), fmt::format("{:.9e}", max_here));
}

vtkSmartPointer<vtkPolyData> readVtp(const fs::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << path;
  return reader->GetOutput();
}

// The 1 kg sphere in water (r–z) at dx = 20 mm for 40 us with revolve_sectors = 12:
// revolved/particles.pvd lists the same times as particles.pvd, and each revolved file holds
// every half-plane particle once at θ = 0 and the off-axis ones (r ≥ dx/2) 11 more times, at the
// same radius and height, with v_r turned by θ_k and the scalars as they are.
TEST(RevolvedSeries, EndToEndOnASphereInWater) {
  const fs::path dir = freshDir("revolved");
  const std::string text =
      withLine(readFile(fs::path(UNDEX_SOURCE_DIR) / "cases" / "free_field_sphere_1kg.toml"),
               "interval = \"10 us\"", "revolve_sectors = 12");
  const fs::path out = runCase(dir, "sphere.toml", text, "free_field_sphere_1kg",
                               {"--resolution", "4", "--end-time", "40 us", "--no-frames"});
  const auto half = undex::render::readPvd(out / "particles.pvd");
  const auto rev = undex::render::readPvd(out / "revolved" / "particles.pvd");
  ASSERT_EQ(half.size(), 5u);  // 0, 10, …, 40 us
  ASSERT_EQ(rev.size(), half.size());
  for (std::size_t k = 0; k < half.size(); ++k) EXPECT_EQ(rev[k].time_s, half[k].time_s);
  const auto h = readVtp(out / half.back().file);
  const auto r = readVtp(out / "revolved" / rev.back().file);
  const vtkIdType n = h->GetNumberOfPoints();
  const double dx = 0.02;
  vtkIdType off_axis = 0;
  for (vtkIdType i = 0; i < n; ++i) off_axis += h->GetPoint(i)[0] >= 0.5 * dx;
  EXPECT_GT(off_axis, n / 2);
  ASSERT_EQ(r->GetNumberOfPoints(), n + 11 * off_axis);
  EXPECT_EQ(undex::render::timeOf(r), undex::render::timeOf(h));
  vtkDataArray* vh = h->GetPointData()->GetArray("velocity_m_s");
  vtkDataArray* vr = r->GetPointData()->GetArray("velocity_m_s");
  vtkDataArray* ph = h->GetPointData()->GetArray("pressure_Pa");
  vtkDataArray* pr = r->GetPointData()->GetArray("pressure_Pa");
  ASSERT_TRUE(vh && vr && ph && pr);
  // The off-axis particle with the largest |v_r| (the most telling velocity), in sector 5 of 12.
  vtkIdType fast = -1;
  std::vector<vtkIdType> off_index(static_cast<std::size_t>(n), -1);
  for (vtkIdType i = 0, j = 0; i < n; ++i) {
    if (h->GetPoint(i)[0] < 0.5 * dx) continue;
    off_index[static_cast<std::size_t>(i)] = j++;
    if (fast < 0 || std::abs(vh->GetComponent(i, 0)) > std::abs(vh->GetComponent(fast, 0)))
      fast = i;
  }
  ASSERT_GE(fast, 0);
  const int k = 5;
  const double theta = 2 * std::acos(-1.0) * k / 12, c = std::cos(theta), s = std::sin(theta);
  const vtkIdType o = n + (k - 1) * off_axis + off_index[static_cast<std::size_t>(fast)];
  const double* p = r->GetPoint(o);
  const double* q = h->GetPoint(fast);
  EXPECT_NEAR(std::hypot(p[0], p[1]), q[0], 1e-15);  // the ring's radius
  EXPECT_NEAR(std::atan2(p[1], p[0]), theta, 1e-12);
  EXPECT_EQ(p[2], q[1]);  // z
  const double v_r = vh->GetComponent(fast, 0), v_z = vh->GetComponent(fast, 1);
  EXPECT_GT(std::abs(v_r), 10.0);
  EXPECT_NEAR(vr->GetComponent(o, 0), v_r * c, 1e-14 * std::abs(v_r));
  EXPECT_NEAR(vr->GetComponent(o, 1), v_r * s, 1e-14 * std::abs(v_r));
  EXPECT_EQ(vr->GetComponent(o, 2), v_z);
  EXPECT_EQ(pr->GetComponent(o, 0), ph->GetComponent(fast, 0));
}

// cases/plate_contact_rz.toml at dx = 1 mm (--resolution 2, 3 400 particles, ~4 s): damage.csv
// has the plate's four columns and no shell's; the centre dishes away from the charge without
// opening for the first 20 us (a hole opens between 36 and 38 us in this run, between 28 and
// 30 us at dx = 0.5 mm, so 20 us leaves a margin), and a hole is open at 40 us (0.73 R); the
// plastic zone grows from the axis; the plate figure is drawn.
TEST(PlateMetrics, ContactChargeDishesThenHolesThePlate) {
  const fs::path dir = freshDir("plate");
  const fs::path out = runCase(dir, "plate.toml",
                               readFile(fs::path(UNDEX_SOURCE_DIR) / "cases/plate_contact_rz.toml"),
                               "plate_contact_rz", {"--resolution", "2"});
  std::istringstream in(readFile(out / "damage.csv"));
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line,
            "time_s,hole_radius_plate_over_R,axis_deflection_plate_over_R,"
            "plastic_radius_plate_over_R,failed_plate_fraction");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) row.push_back(std::stod(x));
    ASSERT_EQ(row.size(), 5u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 21u);  // every 2 us to 40 us
  for (std::size_t k = 1; k < rows.size(); ++k) {
    SCOPED_TRACE("t = " + std::to_string(rows[k][0]));
    if (rows[k][0] <= 20e-6) {
      EXPECT_EQ(rows[k][1], 0.0);             // closed
      EXPECT_GT(rows[k][2], rows[k - 1][2]);  // dishing on
      EXPECT_GE(rows[k][3], rows[k - 1][3]);  // the plastic zone grows
    }
    EXPECT_GT(rows[k][2], 0.0);  // away from the charge
    EXPECT_GT(rows[k][3], 0.0);
    EXPECT_LE(rows[k][3], 6.0 + 1e-9);  // at most the plate's radius, 60 mm = 6 R
    EXPECT_LT(rows[k][4], 0.5);
  }
  EXPECT_GT(rows.back()[1], 0.1);  // a hole of more than 1 mm
  EXPECT_LT(rows.back()[1], 3.0);
  EXPECT_GT(rows.back()[4], 0.0);
  EXPECT_TRUE(fs::exists(out / "damage_plate.png"));
  EXPECT_FALSE(fs::exists(out / "damage_K.png"));  // no shell

  // `undex analyse` recomputes the same damage.csv from the .vtp series (the axis plane keeps
  // r ≥ 0; it once dropped every particle as the far side of a half model's mirror).
  const fs::path post = dir / "plate_post";
  fs::copy(out, post, fs::copy_options::recursive);
  fs::remove(post / "damage.csv");
  ASSERT_EQ(run({"analyse", post.string()}, dir / "analyse_log.txt"), 0)
      << readFile(dir / "analyse_log.txt");
  EXPECT_EQ(readFile(post / "damage.csv"), readFile(out / "damage.csv"));
}

// The 3D driver end to end: an octant of a 5 cm TNT sphere in a water box at dx = 10 mm (about
// 4 000 particles, seconds on one thread) to 20 us. The series holds every particle in 3D, the
// frames are drawn from the cut through z = 0 (the layer next to the mirror plane), the probes
// and energy are written in J; no damage.csv without a shell (no steel here), and no checkpoint
// in a run this short (every 10 min of wall time by default).
TEST(ThreeDimensionalRun, OctantChargeInWaterWritesSeriesCutFramesAndProbes) {
  const fs::path dir = freshDir("octant3d");
  const std::string text =
      "[case]\nend_time = \"20 us\"\n"
      "[numerics]\ngeometry = \"3d\"\ndx = \"10 mm\"\n"
      "symmetry = [\"x=0\", \"y=0\", \"z>=0\"]\n"
      "[materials.tnt]\npreset = \"tnt\"\n[materials.water]\npreset = \"water\"\n"
      "[[bodies]]\nname = \"charge\"\nmaterial = \"tnt\"\nshape = \"sphere\"\n"
      "radius = \"0.05 m\"\n"
      "[[bodies]]\nname = \"water\"\nmaterial = \"water\"\nshape = \"box\"\n"
      "min = [-0.15, -0.15, 0]\nmax = [0, 0, 0.15]\nsubtract_bodies = [\"charge\"]\n"
      "[detonation]\npoint = [0, 0, 0]\n"
      "[[probes]]\nname = \"p\"\nposition = [-0.08, -0.005, 0.005]\n"
      "[[probes]]\nname = \"d\"\nposition = [-0.06, -0.005, 0.005]\nquantity = "
      "\"displacement\"\n"
      "[output]\ninterval = \"10 us\"\ncut = \"z=0\"\nimage_size = 200\n"
      "pressure_region = { center = [-0.075, -0.075], radius = \"0.1 m\" }\n"
      "strain_region = { min = [-0.15, -0.15], max = [0, 0] }\n";
  const fs::path out = runCase(dir, "octant.toml", text, "octant");
  const auto series = undex::render::readPvd(out / "particles.pvd");
  ASSERT_EQ(series.size(), 3u);  // 0, 10, 20 us
  const undex::Scene scene = undex::parseCase(text, "octant.toml");
  const auto lat = undex::buildParticles3d(scene);
  const auto last = readVtp(out / series.back().file);
  ASSERT_EQ(last->GetNumberOfPoints(), static_cast<vtkIdType>(lat.size()));
  double z_min = INFINITY, z_max = -INFINITY;
  for (vtkIdType i = 0; i < last->GetNumberOfPoints(); ++i)
    z_min = std::min(z_min, last->GetPoint(i)[2]), z_max = std::max(z_max, last->GetPoint(i)[2]);
  EXPECT_GT(z_min, 0.0);  // the kept side of z >= 0
  EXPECT_GT(z_max, 0.1);
  ASSERT_NE(last->GetPointData()->GetArray("stress_Pa"), nullptr);
  EXPECT_EQ(last->GetPointData()->GetArray("stress_Pa")->GetNumberOfComponents(), 6);
  // The cut: the first layer (z = dx/2 at t = 0) and any expanded products reaching the plane;
  // points in (x, y, 0).
  const auto cut = undex::render::cutPlaneSlice(last, 2, 0.0, 0.01);
  vtkIdType layer = 0;
  for (const undex::Vec3& p : lat.position_m) layer += p.z() < 0.01;
  EXPECT_GE(cut->GetNumberOfPoints(), layer * 9 / 10);
  EXPECT_LT(cut->GetNumberOfPoints(), 2 * layer);
  for (vtkIdType i = 0; i < cut->GetNumberOfPoints(); ++i) ASSERT_EQ(cut->GetPoint(i)[2], 0.0);
  for (const char* f : {"pressure_00002.png", "plastic_strain_00002.png", "material_00002.png",
                        "montage_pressure.png"})
    EXPECT_TRUE(fs::exists(out / "frames" / f)) << f;
  const auto probes = readProbes(out / "probes.csv");
  ASSERT_EQ(probes.count("p"), 1u);
  ASSERT_EQ(probes.count("d"), 1u);
  EXPECT_GT(peak(probes.at("p")), 1e8);      // the shock has passed 3 cm from the charge by 20 us
  EXPECT_GT(probes.at("d").back().v, 1e-4);  // and moved the water 1 cm from it outward
  EXPECT_EQ(readFile(out / "energy.csv").rfind("time_s,step,kinetic_J,internal_J,total_J\n", 0),
            0u);
  EXPECT_FALSE(fs::exists(out / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(out / "damage.csv"));
}

}  // namespace
