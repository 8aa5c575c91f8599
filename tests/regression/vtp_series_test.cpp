// VTK XML series: exact round trip of every array and time, the .pvd index, mirror mode, and
// atomic writes that fail loudly without damaging earlier files.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "render/image_io.hpp"
#include "render/poly_data.hpp"
#include "render/pvd.hpp"
#include "render/vtp_series_writer.hpp"
#include "synthetic_particles.hpp"

namespace fs = std::filesystem;
using namespace undex;
using namespace undex::render;
using undex::test::SyntheticState;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

vtkSmartPointer<vtkPolyData> readBack(const fs::path& path) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << path;
  vtkSmartPointer<vtkPolyData> out = reader->GetOutput();
  return out;
}

// Every field, int field, position and field-data value of `view` is in `pd`, bit for bit.
void expectSameAsView(const ParticleView& view, vtkPolyData* pd) {
  ASSERT_EQ(pd->GetNumberOfPoints(), static_cast<vtkIdType>(view.count));
  ASSERT_EQ(pd->GetNumberOfVerts(), static_cast<vtkIdType>(view.count));
  for (std::size_t i = 0; i < view.count; ++i) {
    double p[3];
    pd->GetPoint(static_cast<vtkIdType>(i), p);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(p[c], view.position_m[3 * i + c]) << "point " << i;
  }
  for (const FieldRef& f : view.fields) {
    vtkDataArray* a = pd->GetPointData()->GetArray(f.name.c_str());
    ASSERT_NE(a, nullptr) << f.name;
    EXPECT_EQ(a->GetDataType(), VTK_DOUBLE) << f.name;
    ASSERT_EQ(a->GetNumberOfComponents(), f.components) << f.name;
    for (std::size_t i = 0; i < view.count; ++i) {
      for (int c = 0; c < f.components; ++c) {
        ASSERT_EQ(a->GetComponent(static_cast<vtkIdType>(i), c), f.data[f.components * i + c])
            << f.name << " particle " << i << " component " << c;
      }
    }
  }
  for (const IntFieldRef& f : view.int_fields) {
    auto* a = vtkIntArray::SafeDownCast(pd->GetPointData()->GetArray(f.name.c_str()));
    ASSERT_NE(a, nullptr) << f.name << " must be a vtkIntArray";
    for (std::size_t i = 0; i < view.count; ++i) {
      ASSERT_EQ(a->GetValue(static_cast<vtkIdType>(i)), f.data[i]) << f.name << " " << i;
    }
  }
  EXPECT_EQ(pd->GetPointData()->GetNumberOfArrays(),
            static_cast<int>(view.fields.size() + view.int_fields.size()));
  EXPECT_EQ(timeOf(pd, -1.0), view.time_s);
  EXPECT_EQ(stepOf(pd, -1), view.step);
  EXPECT_EQ(particleSpacingOf(pd), view.particle_spacing_m);
  EXPECT_EQ(stringsOf(pd, field_data::kMaterialNames), view.material_names);
  EXPECT_EQ(stringsOf(pd, field_data::kBodyNames), view.body_names);
  EXPECT_EQ(stringsOf(pd, field_data::kCaseName), std::vector<std::string>{view.case_name});
  EXPECT_FALSE(isMirrored(pd));
}

}  // namespace

TEST(VtpSeries, RoundTripThreeStepsExactly) {
  const fs::path dir = freshDir("round_trip");
  // Times that are not short decimals, to prove the .pvd keeps all 17 digits.
  const double times[3] = {0.0, 1.0 / 3.0 * 1e-4, 2.0e-4 + 1e-19};
  std::vector<SyntheticState> states;
  for (int k = 0; k < 3; ++k) states.emplace_back(k, times[k], 100L * k + 7);
  ASSERT_GE(states[0].count(), 2000u);

  VtpSeriesWriter writer(dir);
  for (int k = 0; k < 3; ++k) {
    const fs::path written = writer.write(states[k].view());
    EXPECT_EQ(written, dir / ("vtp/particles_0000" + std::to_string(k) + ".vtp"));
    // The collection is complete after every file.
    ASSERT_EQ(readPvd(dir / "particles.pvd").size(), static_cast<std::size_t>(k + 1));
  }

  const std::vector<PvdEntry> entries = readPvd(dir / "particles.pvd");
  ASSERT_EQ(entries.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    EXPECT_EQ(entries[k].time_s, times[k]);
    EXPECT_EQ(entries[k].file, "vtp/particles_0000" + std::to_string(k) + ".vtp");
    expectSameAsView(states[k].view(), readBack(dir / entries[k].file));
  }
  // The written files say what the brief asks for: inline binary, zlib, 64-bit headers.
  const std::string head = slurp(dir / entries[0].file).substr(0, 400);
  EXPECT_NE(head.find("header_type=\"UInt64\""), std::string::npos) << head;
  EXPECT_NE(head.find("vtkZLibDataCompressor"), std::string::npos) << head;
  // No temporary files left behind.
  for (const auto& e : fs::directory_iterator(dir / "vtp")) {
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  }
}

// VTK 9.1-9.2.6 readers fail on <AppendedData> under expat's reparse deferral (VTK issue 19258):
// Debian 12's ParaView 5.11 cannot open such files, so no file of a series may have one.
TEST(VtpSeries, SeriesFilesAreInlineBinaryWithoutAppendedData) {
  const fs::path dir = freshDir("inline_binary");
  std::vector<SyntheticState> states;
  for (int k = 0; k < 3; ++k) states.emplace_back(k, 1e-4 * k, 10L * k);
  {
    VtpSeriesWriter writer(dir);  // the options run_case uses, apart from mirroring
    for (const SyntheticState& s : states) writer.write(s.view());
  }
  {
    VtpSeriesWriter writer(dir / "mirrored", {.mirror_full_model = true, .resume = false});
    writer.write(states[1].view());
  }
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".vtp") continue;
    ++files;
    const std::string text = slurp(e.path());
    const auto has = [&](const char* what) { return text.find(what) != std::string::npos; };
    EXPECT_FALSE(has("<AppendedData")) << e.path() << " has an <AppendedData> section";
    EXPECT_FALSE(has("format=\"appended\"")) << e.path();
    EXPECT_TRUE(has("format=\"binary\"")) << e.path() << " has no inline binary array";
    EXPECT_TRUE(has("compressor=\"vtkZLibDataCompressor\"")) << e.path();
    EXPECT_TRUE(has("header_type=\"UInt64\"")) << e.path();
  }
  EXPECT_EQ(files, 4);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    expectSameAsView(states[k].view(),
                     readBack(dir / ("vtp/particles_0000" + std::to_string(k) + ".vtp")));
  }
}

// The appended encoding, kept for `undex bench`, still round-trips and is smaller; both are
// deterministic (a rewrite gives the same bytes, as restarts need).
TEST(VtpSeries, AppendedEncodingStillRoundTrips) {
  const fs::path dir = freshDir("appended");
  SyntheticState state(2, 2e-4, 20);
  VtpSeriesWriter appended(
      dir / "appended",
      {.mirror_full_model = false, .resume = false, .encoding = VtpEncoding::Appended});
  const fs::path a = appended.write(state.view());
  VtpSeriesWriter inline_binary(dir / "inline");
  const fs::path b = inline_binary.write(state.view());
  const std::string a_bytes = slurp(a), b_bytes = slurp(b);
  EXPECT_NE(a_bytes.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_LT(a_bytes.size(), b_bytes.size());
  expectSameAsView(state.view(), readBack(a));
  writeVtp(toPolyData(state.view()), dir / "again_appended.vtp", VtpEncoding::Appended);
  writeVtp(toPolyData(state.view()), dir / "again_inline.vtp");
  EXPECT_TRUE(slurp(dir / "again_appended.vtp") == a_bytes);
  EXPECT_TRUE(slurp(dir / "again_inline.vtp") == b_bytes);
}

// output.vtp_compression = "lz4": the header names the compressor (VTK's reader picks it from
// there), the arrays read back exactly, and a rewrite gives the same bytes.
TEST(VtpSeries, Lz4CompressionRoundTripsExactly) {
  const fs::path dir = freshDir("lz4");
  SyntheticState state(2, 2e-4, 20);
  VtpSeriesWriter lz4(dir / "lz4", {.compression = VtpCompression::LZ4});
  const fs::path a = lz4.write(state.view());
  const std::string bytes = slurp(a);
  EXPECT_NE(bytes.find("compressor=\"vtkLZ4DataCompressor\""), std::string::npos);
  EXPECT_EQ(bytes.find("vtkZLibDataCompressor"), std::string::npos);
  expectSameAsView(state.view(), readBack(a));
  writeVtp(toPolyData(state.view()), dir / "again.vtp", VtpEncoding::InlineBinary,
           VtpCompression::LZ4);
  EXPECT_TRUE(slurp(dir / "again.vtp") == bytes);
}

// Borrowed arrays are the view's own memory (nothing copied), and the file written from them is
// byte-identical to the one written from a copy: borrowing saves memory and changes no output.
TEST(VtpSeries, BorrowedViewWritesTheSameBytesAsACopy) {
  const fs::path dir = freshDir("borrow");
  SyntheticState state(1, 2.5e-5, 42);
  const ParticleView view = state.view();
  auto copied = toPolyData(view, false, ViewData::Copy);
  auto borrowed = toPolyData(view, false, ViewData::Borrow);
  expectSameAsView(view, borrowed);
  for (const FieldRef& f : view.fields) {
    EXPECT_EQ(borrowed->GetPointData()->GetArray(f.name.c_str())->GetVoidPointer(0),
              static_cast<const void*>(f.data))
        << f.name;
    EXPECT_NE(copied->GetPointData()->GetArray(f.name.c_str())->GetVoidPointer(0),
              static_cast<const void*>(f.data))
        << f.name;
  }
  writeVtp(copied, dir / "copied.vtp");
  writeVtp(borrowed, dir / "borrowed.vtp");
  const std::string a = slurp(dir / "copied.vtp"), b = slurp(dir / "borrowed.vtp");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "sizes " << a.size() << " vs " << b.size();
  borrowed = nullptr;  // releasing the borrowed arrays must not free the view's memory
  EXPECT_EQ(view.fields.front().data[0], state.view().fields.front().data[0]);
}

TEST(VtpSeries, MirrorDoublesCountAndFlipsSigns) {
  SyntheticState state(1, 1e-4, 5);
  const ParticleView view = state.view();
  auto half = toPolyData(view, false);
  auto full = toPolyData(view, true);
  const auto n = static_cast<vtkIdType>(view.count);
  ASSERT_EQ(full->GetNumberOfPoints(), 2 * n);
  ASSERT_EQ(full->GetNumberOfVerts(), 2 * n);
  EXPECT_TRUE(isMirrored(full));
  EXPECT_EQ(timeOf(full), view.time_s);

  vtkPointData* pd = full->GetPointData();
  vtkDataArray* v = pd->GetArray("velocity_m_s");
  vtkDataArray* u = pd->GetArray("displacement_m");
  vtkDataArray* s = pd->GetArray("stress_Pa");
  vtkDataArray* p = pd->GetArray("pressure_Pa");
  vtkDataArray* m = pd->GetArray("material_id");
  ASSERT_TRUE(v && u && s && p && m);
  EXPECT_NE(vtkIntArray::SafeDownCast(m), nullptr);
  for (vtkIdType i = 0; i < n; ++i) {
    double a[3], b[3];
    full->GetPoint(i, a);
    full->GetPoint(n + i, b);
    ASSERT_EQ(b[0], -a[0]);
    ASSERT_EQ(b[1], a[1]);
    ASSERT_EQ(a[0], view.position_m[3 * i]);  // the original half comes first, unchanged
    ASSERT_EQ(v->GetComponent(n + i, 0), -v->GetComponent(i, 0));
    ASSERT_EQ(v->GetComponent(n + i, 1), v->GetComponent(i, 1));
    ASSERT_EQ(u->GetComponent(n + i, 0), -u->GetComponent(i, 0));
    ASSERT_EQ(u->GetComponent(n + i, 1), u->GetComponent(i, 1));
    for (int c : {0, 1, 2, 4}) ASSERT_EQ(s->GetComponent(n + i, c), s->GetComponent(i, c)) << c;
    for (int c : {3, 5}) ASSERT_EQ(s->GetComponent(n + i, c), -s->GetComponent(i, c)) << c;
    ASSERT_EQ(p->GetComponent(n + i, 0), p->GetComponent(i, 0));
    ASSERT_EQ(m->GetComponent(n + i, 0), m->GetComponent(i, 0));
  }
  // The mirrored series is written and read back like any other.
  const fs::path dir = freshDir("mirror");
  VtpSeriesWriter writer(dir, {.mirror_full_model = true, .resume = false});
  const auto back = readBack(writer.write(view));
  EXPECT_EQ(back->GetNumberOfPoints(), 2 * n);
  EXPECT_TRUE(isMirrored(back));
}

// An r–z half-plane revolved about its axis (revolveAboutAxis, output.revolve_sectors): written
// as a series and read back with VTK. Three rings — one inside dx/2 of the axis (one copy), one
// at exactly dx/2 and one at 0.3 m (N copies each) — with known velocity and stress: the count,
// every copy's radius, angle and height, the velocity (v_r cos θ, v_r sin θ, v_z), the stress
// rotated from (r, z, θ) to Cartesian (checked against the closed form; its trace kept), scalars
// and ints copied, the time and the sector count in the field data.
TEST(VtpSeries, RevolvedAboutTheAxisReadsBack) {
  const double dx = 0.02;
  const std::vector<double> r = {0.2 * dx, 0.5 * dx, 0.3}, z = {-0.1, 0.05, 0.2};
  std::vector<double> pos, vel, stress, pressure;
  std::vector<int> mat;
  for (std::size_t i = 0; i < r.size(); ++i) {
    pos.insert(pos.end(), {r[i], z[i], 0.0});
    vel.insert(vel.end(), {10.0 + i, -3.0 * (i + 1), 0.0});
    // rr zz θθ rz zθ rθ, as Simulation::view writes an r–z scene (zθ = rθ = 0 there).
    stress.insert(stress.end(), {-1e8 - i, -2e8, -3e8 + 5e7 * i, 4e7 * (i + 1), 0.0, 0.0});
    pressure.push_back(1e6 * (i + 1));
    mat.push_back(static_cast<int>(i));
  }
  ParticleView view;
  view.count = r.size();
  view.time_s = 1.25e-5;
  view.step = 42;
  view.position_m = pos.data();
  view.fields = {{"pressure_Pa", 1, pressure.data()},
                 {"velocity_m_s", 3, vel.data()},
                 {"stress_Pa", 6, stress.data()}};
  view.int_fields = {{"material_id", mat.data()}};
  view.particle_spacing_m = dx;
  view.case_name = "rz";
  const int N = 8;
  const fs::path dir = freshDir("revolved");
  VtpSeriesWriter writer(dir / "revolved");
  const fs::path file = writer.write(revolveAboutAxis(toPolyData(view), N, 0.5 * dx));
  EXPECT_EQ(file, dir / "revolved/vtp/particles_00000.vtp");
  ASSERT_EQ(readPvd(dir / "revolved/particles.pvd").size(), 1u);
  const auto back = readBack(file);
  ASSERT_EQ(back->GetNumberOfPoints(), 1 + 2 * N);
  ASSERT_EQ(back->GetNumberOfVerts(), 1 + 2 * N);
  EXPECT_EQ(timeOf(back), view.time_s);
  EXPECT_EQ(stepOf(back), view.step);
  vtkDataArray* sectors = back->GetFieldData()->GetArray(field_data::kRevolvedSectors);
  ASSERT_NE(sectors, nullptr);
  EXPECT_EQ(sectors->GetComponent(0, 0), N);
  vtkDataArray* v = back->GetPointData()->GetArray("velocity_m_s");
  vtkDataArray* sg = back->GetPointData()->GetArray("stress_Pa");
  vtkDataArray* p = back->GetPointData()->GetArray("pressure_Pa");
  auto* m = vtkIntArray::SafeDownCast(back->GetPointData()->GetArray("material_id"));
  ASSERT_TRUE(v && sg && p && m);
  // Output order: sector 0 (all three), then sectors 1 … N − 1 (the two off the axis).
  auto check = [&](vtkIdType o, std::size_t i, int k) {
    SCOPED_TRACE("point " + std::to_string(o));
    const double th = 2 * std::acos(-1.0) * k / N, c = std::cos(th), s = std::sin(th);
    double x[3];
    back->GetPoint(o, x);
    EXPECT_NEAR(std::hypot(x[0], x[1]), r[i], 1e-15);
    if (k > 0) {
      EXPECT_NEAR(std::remainder(std::atan2(x[1], x[0]) - th, 2 * std::acos(-1.0)), 0.0, 1e-13);
    }
    EXPECT_EQ(x[2], z[i]);
    const double vr = vel[3 * i], vz = vel[3 * i + 1];
    EXPECT_NEAR(v->GetComponent(o, 0), vr * c, 1e-14);
    EXPECT_NEAR(v->GetComponent(o, 1), vr * s, 1e-14);
    EXPECT_EQ(v->GetComponent(o, 2), vz);
    const double rr = stress[6 * i], zz = stress[6 * i + 1], tt = stress[6 * i + 2],
                 rz = stress[6 * i + 3];
    const double tol = 1e-7;  // of stresses ~1e8 Pa: round-off of Q T Qᵀ
    EXPECT_NEAR(sg->GetComponent(o, 0), rr * c * c + tt * s * s, tol);  // XX
    EXPECT_NEAR(sg->GetComponent(o, 1), rr * s * s + tt * c * c, tol);  // YY
    EXPECT_EQ(sg->GetComponent(o, 2), zz);                              // ZZ: the axial stress
    EXPECT_NEAR(sg->GetComponent(o, 3), (rr - tt) * c * s, tol);        // XY
    EXPECT_NEAR(sg->GetComponent(o, 4), rz * s, tol);                   // YZ
    EXPECT_NEAR(sg->GetComponent(o, 5), rz * c, tol);                   // XZ
    EXPECT_NEAR(sg->GetComponent(o, 0) + sg->GetComponent(o, 1) + sg->GetComponent(o, 2),
                rr + zz + tt, tol);
    EXPECT_EQ(p->GetComponent(o, 0), pressure[i]);
    EXPECT_EQ(m->GetValue(o), mat[i]);
  };
  for (std::size_t i = 0; i < 3; ++i) check(static_cast<vtkIdType>(i), i, 0);
  for (int k = 1; k < N; ++k)
    for (std::size_t j = 0; j < 2; ++j)
      check(3 + 2 * (k - 1) + static_cast<vtkIdType>(j), j + 1, k);
  // A mirrored full model is not a half-plane.
  EXPECT_THROW(revolveAboutAxis(toPolyData(view, true), N, 0.5 * dx), std::invalid_argument);
  EXPECT_THROW(revolveAboutAxis(toPolyData(view), 0, 0.5 * dx), std::invalid_argument);
}

TEST(VtpSeries, UnwritableFolderThrowsWithPath) {
  const fs::path dir = freshDir("unwritable");
  const fs::path blocker = dir / "a_file";
  std::ofstream(blocker) << "not a folder";
  const fs::path target = blocker / "case";  // cannot exist: its parent is a regular file
  try {
    VtpSeriesWriter writer(target);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  SyntheticState state;
  try {
    writeVtp(toPolyData(state.view()), target / "x.vtp");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((target / "x.vtp").string()), std::string::npos)
        << e.what();
  }
  // Without root rights a read-only folder is the natural case; root ignores permissions.
  if (geteuid() != 0) {
    const fs::path ro = freshDir("read_only");
    VtpSeriesWriter writer(ro);
    const fs::path first = writer.write(state.view());
    const std::string before = slurp(first);
    fs::permissions(ro / "vtp", fs::perms::owner_read | fs::perms::owner_exec);
    EXPECT_THROW(writer.write(state.view()), std::runtime_error);
    fs::permissions(ro / "vtp", fs::perms::owner_all);
    EXPECT_EQ(slurp(first), before);
  }
}

// "Disk full" while replacing an existing file: the file size limit (RLIMIT_FSIZE, honoured for
// root too) makes the write fail halfway. The good file must survive untouched, the .pvd too,
// and no temporary file may remain.
TEST(VtpSeries, FailedWriteLeavesPreviousFilesIntact) {
  const fs::path dir = freshDir("disk_full");
  {
    VtpSeriesWriter writer(dir);
    writer.write(SyntheticState(0, 0.0, 0).view());
    writer.write(SyntheticState(1, 1e-4, 10).view());
  }
  const fs::path second = dir / "vtp/particles_00001.vtp";
  const std::string good_vtp = slurp(second);
  ASSERT_GT(good_vtp.size(), 20000u);

  // Resume from a checkpoint at t = 0: the next write replaces particles_00001.vtp.
  VtpSeriesWriter writer(dir, {.mirror_full_model = false, .resume = true});
  ASSERT_EQ(writer.entries().size(), 2u);
  writer.dropEntriesAfter(0.0);
  ASSERT_EQ(readPvd(writer.pvdPath()).size(), 1u);
  const std::string good_pvd = slurp(writer.pvdPath());

  rlimit old_limit{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // get EFBIG instead of a kill
  rlimit small = old_limit;
  small.rlim_cur = 8192;  // far less than one file
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string message;
  try {
    writer.write(SyntheticState(2, 2e-4, 20).view());
  } catch (const std::runtime_error& e) {
    threw = true;
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_TRUE(threw);
  EXPECT_NE(message.find(second.string()), std::string::npos) << message;
  EXPECT_EQ(slurp(second), good_vtp);
  EXPECT_EQ(slurp(writer.pvdPath()), good_pvd);
  EXPECT_EQ(writer.entries().size(), 1u);
  for (const auto& e : fs::directory_iterator(dir / "vtp")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  // And after the "disk" has room again, the series continues where it should.
  writer.write(SyntheticState(2, 2e-4, 20).view());
  const auto entries = readPvd(writer.pvdPath());
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].file, "vtp/particles_00001.vtp");
  EXPECT_EQ(entries[1].time_s, 2e-4);
  EXPECT_EQ(stepOf(readBack(second)), 20);
}

// A particle cloud as large as a small run's (the synthetic state's 2100 particles fit VTK's
// buffers whole; the crash needed arrays of several compression blocks): `n` points on a line
// with smooth double fields, shifted by `phase`.
vtkSmartPointer<vtkPolyData> largeCloud(int n, double phase) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  for (int i = 0; i < n; ++i) {
    points->InsertNextPoint(1e-3 * i, std::sin(1e-3 * i + phase), 0.0);
    const vtkIdType id = i;
    verts->InsertNextCell(1, &id);
  }
  pd->SetPoints(points);
  pd->SetVerts(verts);
  for (const char* name : {"pressure_Pa", "density_kg_m3", "energy_J_kg", "plastic_strain"}) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfValues(n);
    for (int i = 0; i < n; ++i) a->SetValue(i, std::cos(2e-4 * i * (name[0] - 'a') + phase));
    pd->GetPointData()->AddArray(a);
  }
  return pd;
}

// Runs `body` in a child process whose `dir` is a private tmpfs of `bytes` (a real file system
// that fills: writes fail with ENOSPC, which a file-size limit does not reproduce). Returns the
// child's exit code, 100 + the signal if it died, or 77 where this machine cannot mount one
// (mounting needs root or unprivileged user namespaces).
int withFullDisk(const fs::path& dir, std::size_t bytes, const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return 78;
  if (pid == 0) {
    const bool root = geteuid() == 0;
    if (unshare(root ? CLONE_NEWNS : (CLONE_NEWUSER | CLONE_NEWNS)) != 0) _exit(77);
    if (mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) _exit(77);
    const std::string options = "size=" + std::to_string(bytes);
    if (mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) != 0) _exit(77);
    _exit(body());
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return 79;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

// A disk that fills part-way through a file. VTK 9.1's own file writer crashed (a double free
// in vtkXMLUnstructuredDataWriter::DeletePositionArrays, SIGSEGV) when its stream hit ENOSPC in
// an inline-binary file, the series' default (measured at all three fill points; the appended
// encoding came through with an error), which is how a paper-resolution run died on a full disk;
// the writer now encodes in memory and writes with our own checked write. The good file written
// before must survive, no temporary file may remain, and the error must name the file.
TEST(VtpSeries, FullDiskPartWayThroughAFileIsAnErrorNotACrash) {
  for (const VtpEncoding encoding : {VtpEncoding::InlineBinary, VtpEncoding::Appended}) {
    const fs::path dir = freshDir("disk_full_part_way");
    writeVtp(largeCloud(30000, 0.0), dir / "size.vtp", encoding);
    const std::size_t file_bytes = fs::file_size(dir / "size.vtp");
    ASSERT_GT(file_bytes, 200000u);
    for (const double fraction : {0.2, 0.5, 0.8}) {
      // Room for one file and `fraction` of the next (tmpfs rounds up to 4 kB pages).
      const auto room =
          static_cast<std::size_t>((1.0 + fraction) * static_cast<double>(file_bytes));
      const int code = withFullDisk(dir, room, [&]() -> int {
        const fs::path path = dir / "p.vtp";
        try {
          writeVtp(largeCloud(30000, 0.0), path, encoding);
        } catch (const std::exception&) {
          return 3;  // the first file should have fitted
        }
        const std::string good = slurp(path);
        try {
          writeVtp(largeCloud(30000, 1.0), path, encoding);
          return 4;  // the second should not have
        } catch (const std::runtime_error& e) {
          const std::string m = e.what();
          if (m.find("cannot write " + path.string()) != 0) return 5;
          if (m.find("No space left on device") == std::string::npos) return 6;
        }
        if (slurp(path) != good) return 7;
        for (const auto& e : fs::directory_iterator(dir))
          if (e.path().filename().string().find(".tmp") != std::string::npos) return 8;
        return 0;
      });
      if (code == 77)
        GTEST_SKIP() << "cannot mount a small tmpfs here (needs root or user namespaces)";
      EXPECT_EQ(code, 0) << "encoding " << static_cast<int>(encoding) << ", room " << room
                         << " bytes (exit codes: 100 + signal; 3..8 the checks in order)";
    }
  }
}

// The PNG frames: VTK's PNG writer already turns a full disk into an error (the old code passes
// this test); kept so that it stays so.
TEST(VtpSeries, FullDiskWhileWritingAPngIsAnErrorNotACrash) {
  const fs::path dir = freshDir("disk_full_png");
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(400, 400, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixel = static_cast<unsigned char*>(image->GetScalarPointer());
  unsigned state = 12345;  // noise, so that the PNG does not compress to nothing
  for (int i = 0; i < 400 * 400 * 3; ++i) pixel[i] = (state = state * 1103515245u + 12345u) >> 24;
  writePng(image, dir / "size.png");
  const std::size_t file_bytes = fs::file_size(dir / "size.png");
  const int code = withFullDisk(dir, file_bytes + file_bytes / 2, [&]() -> int {
    const fs::path path = dir / "frame.png";
    try {
      writePng(image, path);
    } catch (const std::exception&) {
      return 3;
    }
    const std::string good = slurp(path);
    try {
      writePng(image, dir / "frame2.png");
      return 4;
    } catch (const std::runtime_error& e) {
      if (std::string(e.what()).find("cannot write " + (dir / "frame2.png").string()) != 0)
        return 5;
    }
    if (slurp(path) != good || fs::exists(dir / "frame2.png")) return 7;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().find(".tmp") != std::string::npos) return 8;
    return 0;
  });
  if (code == 77) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root or user namespaces)";
  EXPECT_EQ(code, 0) << "exit codes: 100 + signal; 3..8 the checks in order";
}

TEST(Pvd, ParsesParaViewStyleCollections) {
  const fs::path dir = freshDir("pvd");
  std::ofstream(dir / "other.pvd") << "<?xml version=\"1.0\"?>\n<VTKFile type='Collection'>\n"
                                      "<Collection>\n  <DataSet part=\"0\" timestep=\"1.5e-05\"\n"
                                      "    file='a&amp;b.vtp' />\n</Collection></VTKFile>\n";
  const auto entries = readPvd(dir / "other.pvd");
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].time_s, 1.5e-05);
  EXPECT_EQ(entries[0].file, "a&b.vtp");
  EXPECT_THROW(readPvd(dir / "missing.pvd"), std::runtime_error);
}
