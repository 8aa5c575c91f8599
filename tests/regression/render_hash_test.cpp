// Image-hash regression of deterministic synthetic figures, and unit tests of the hash itself.
//
// Stored hashes: tests/regression/hashes/render_hashes.txt. To accept intended changes of the
// figures, run with UNDEX_UPDATE_HASHES=1 (e.g. `UNDEX_UPDATE_HASHES=1 ctest -R RenderHashes`):
// the test then rewrites that file from the current images (and keeps them as reference PNGs in
// the build folder, for diff images on later mismatches); commit the new hash file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <vtkImageData.h>
#include <vtkPolyData.h>

#include "render/frame_renderer.hpp"
#include "render/image_hash.hpp"
#include "render/image_io.hpp"
#include "render/line_plot.hpp"
#include "render/montage.hpp"
#include "render/poly_data.hpp"
#include "synthetic_particles.hpp"

namespace fs = std::filesystem;
using namespace undex::render;
using undex::test::SyntheticState;

namespace {

const bool kDisplayUnset = [] {
  unsetenv("DISPLAY");
  return true;
}();

// Allowed Hamming distance between a fresh render and the stored hash. The images are
// deterministic on one machine (distance 0), but llvmpipe's rasterisation and FreeType's glyph
// rendering differ slightly between Mesa/LLVM/FreeType versions and SIMD widths: anti-aliased
// text and splat edges shift cell means by a fraction of a grey level, which can flip the few
// bits whose neighbouring cells are nearly equal. 6 of 64 bits tolerates that; a moved feature,
// a changed colour range or a missing colour bar flips far more (see VisiblyDifferentImageFails).
constexpr int kMaxDistance = 6;

fs::path outputDir(const std::string& name) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / name;
  fs::create_directories(dir);
  return dir;
}

// Synthetic image helpers for the dHash unit tests.
vtkSmartPointer<vtkImageData> makeImage(int w, int h, auto value) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      auto* p = static_cast<unsigned char*>(image->GetScalarPointer(x, y, 0));
      p[0] = p[1] = p[2] = static_cast<unsigned char>(value(x, y));
    }
  }
  return image;
}

// A non-trivial picture: two blobs and a stripe.
int pattern(int x, int y, int shift = 0) {
  const int xs = x - shift;
  const double a = std::exp(-((xs - 60) * (xs - 60) + (y - 50) * (y - 50)) / 300.0);
  const double b = std::exp(-((xs - 140) * (xs - 140) + (y - 110) * (y - 110)) / 600.0);
  const double stripe = (xs / 20) % 2 == 0 ? 0.2 : 0.0;
  return static_cast<int>(std::min(255.0, 255.0 * (0.6 * a + 0.8 * b + stripe)));
}

vtkSmartPointer<vtkPolyData> fullModel(int phase) {
  SyntheticState state(phase, 40e-6 * (phase + 1), 10 * phase);
  return toPolyData(state.view(), true);
}

FieldStyle strainStyle() {
  FieldStyle s;
  s.field = "plastic_strain";
  s.min = 0.0;
  s.max = 0.3;
  s.display_scale = 1.0;
  s.title = "Equivalent plastic strain";
  s.unit = "-";
  return s;
}

// The figures under regression: one of each kind the module makes.
std::map<std::string, vtkSmartPointer<vtkImageData>> renderFigures() {
  std::map<std::string, vtkSmartPointer<vtkImageData>> images;
  auto particles = fullModel(1);

  FrameOptions circle;
  circle.width_px = circle.height_px = 400;
  circle.region = Region::circle(0.0, 0.2, 0.45);
  circle.title = "Pressure, circle";
  images["pressure_circle"] = FrameRenderer(circle).renderField(particles, FieldStyle{});

  FrameOptions rect;
  rect.width_px = 480;
  rect.height_px = 360;
  rect.region = Region::rectangle(-0.5, 0.5, -0.2, 0.2);
  images["strain_rectangle"] = FrameRenderer(rect).renderField(particles, strainStyle());

  FrameOptions materials;
  materials.width_px = materials.height_px = 400;
  materials.region = Region::rectangle(-0.6, 0.6, -0.7, 0.7);
  images["material_map"] = FrameRenderer(materials).renderMaterials(particles);

  LinePlotOptions plot_options;
  plot_options.title = "Probe pressure";
  plot_options.x_title = "Time";
  plot_options.x_unit = "µs";
  plot_options.y_title = "Pressure";
  plot_options.y_unit = "MPa";
  plot_options.width_px = 480;
  plot_options.height_px = 360;
  LinePlot plot(plot_options);
  PlotSeries p1{"SPH, point 1", {}, {}}, p2{"SPH, point 2", {}, {}}, ref{"empirical", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    const double t = 10.0 * i;  // µs
    const double arrival1 = 300.0, arrival2 = 600.0;
    p1.x.push_back(t);
    p1.y.push_back(t < arrival1 ? 0.0 : 60.0 * std::exp(-(t - arrival1) / 150.0));
    p2.x.push_back(t);
    p2.y.push_back(t < arrival2 ? 0.0 : 40.0 * std::exp(-(t - arrival2) / 180.0));
    ref.x.push_back(t);
    ref.y.push_back(t < arrival1 ? 0.0 : 55.0 * std::exp(-(t - arrival1) / 120.0));
  }
  plot.addSeries(p1);
  plot.addSeries(p2);
  plot.setReference(ref);
  images["line_plot"] = plot.render();
  return images;
}

}  // namespace

// ---- dHash unit tests -------------------------------------------------------------------------

TEST(DHash, IdenticalImagesHaveDistanceZero) {
  auto a = makeImage(200, 160, [](int x, int y) { return pattern(x, y); });
  auto b = makeImage(200, 160, [](int x, int y) { return pattern(x, y); });
  EXPECT_EQ(hammingDistance(dHash(a), dHash(b)), 0);
  EXPECT_EQ(dHash(a), dHash(a));
}

TEST(DHash, InvertedImageIsFarAway) {
  auto a = makeImage(200, 160, [](int x, int y) { return pattern(x, y); });
  auto inverted = makeImage(200, 160, [](int x, int y) { return 255 - pattern(x, y); });
  EXPECT_GE(hammingDistance(dHash(a), dHash(inverted)), 40);
  // A horizontal ramp sets every bit; its mirror image none.
  auto ramp = makeImage(180, 80, [](int x, int) { return 255 - x; });
  auto reversed = makeImage(180, 80, [](int x, int) { return x + 40; });
  EXPECT_EQ(dHash(ramp), ~ImageHash{0});
  EXPECT_EQ(dHash(reversed), ImageHash{0});
  EXPECT_EQ(hammingDistance(dHash(ramp), dHash(reversed)), 64);
}

TEST(DHash, ShiftedImageIsFarAwayButNoiseIsNot) {
  auto a = makeImage(200, 160, [](int x, int y) { return pattern(x, y); });
  auto shifted = makeImage(200, 160, [](int x, int y) { return pattern(x, y, 30); });
  EXPECT_GT(hammingDistance(dHash(a), dHash(shifted)), kMaxDistance);
  // A few changed pixels (what a different rasteriser might do) leave the hash nearly alone.
  auto noisy = makeImage(200, 160, [](int x, int y) {
    return (x * 7 + y * 13) % 97 == 0 ? std::min(255, pattern(x, y) + 3) : pattern(x, y);
  });
  EXPECT_LE(hammingDistance(dHash(a), dHash(noisy)), 2);
}

TEST(DHash, HexAndHashFilesRoundTrip) {
  EXPECT_EQ(toHex(0x0123456789abcdefULL), "0123456789abcdef");
  EXPECT_EQ(hashFromHex("0123456789abcdef"), 0x0123456789abcdefULL);
  EXPECT_THROW(hashFromHex("xyz"), std::invalid_argument);
  const fs::path file = outputDir("hash_file") / "h.txt";
  writeHashFile(file, {{"b", 2}, {"a", ~ImageHash{0}}}, "test\nfile");
  const auto back = readHashFile(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.at("a"), ~ImageHash{0});
  EXPECT_EQ(back.at("b"), 2u);
  EXPECT_TRUE(readHashFile(file.string() + ".missing").empty());
}

// ---- The check can fail, and says where to look ----------------------------------------------

TEST(RenderHashCheck, VisiblyDifferentImageFails) {
  auto particles = fullModel(0);
  FrameOptions options;
  options.width_px = options.height_px = 300;
  options.region = Region::rectangle(-0.6, 0.6, -0.7, 0.7);
  FrameRenderer renderer(options);
  auto original = renderer.renderField(particles, FieldStyle{});
  const fs::path reference = outputDir("hash_fail") / "original.png";
  writePng(original, reference);

  // Same scene with the pressure bump moved 0.3 m: clearly a different figure.
  auto moved = toPolyData(SyntheticState(6, 40e-6, 0).view(), true);
  auto different = renderer.renderField(moved, FieldStyle{});
  const fs::path artifacts = outputDir("hash_fail") / "artifacts";
  fs::remove_all(artifacts);
  const HashCheck check =
      checkImageHash(different, dHash(original), kMaxDistance, artifacts, reference);
  EXPECT_FALSE(check.ok) << check.message;
  EXPECT_GT(check.distance, kMaxDistance);
  EXPECT_NE(check.message.find(artifacts.string()), std::string::npos) << check.message;
  EXPECT_TRUE(fs::exists(artifacts / "current.png"));
  EXPECT_TRUE(fs::exists(artifacts / "reference.png"));
  EXPECT_TRUE(fs::exists(artifacts / "diff.png"));

  // And the same render again passes with distance 0, writing nothing.
  const fs::path none = outputDir("hash_fail") / "none";
  fs::remove_all(none);
  const HashCheck same = checkImageHash(renderer.renderField(particles, FieldStyle{}),
                                        dHash(original), kMaxDistance, none, reference);
  EXPECT_TRUE(same.ok) << same.message;
  EXPECT_EQ(same.distance, 0);
  EXPECT_FALSE(fs::exists(none));
}

// ---- Regression against the stored hashes ----------------------------------------------------

TEST(RenderHashes, FramesMatchStoredHashes) {
  const fs::path hash_file = UNDEX_HASH_FILE;
  const fs::path reference_dir = UNDEX_REFERENCE_DIR;
  const char* update_env = std::getenv("UNDEX_UPDATE_HASHES");
  const bool update = update_env != nullptr && std::string(update_env) == "1";

  const auto images = renderFigures();
  fs::create_directories(UNDEX_SAMPLES_DIR);
  for (const auto& [name, image] : images) {
    writePng(image, fs::path(UNDEX_SAMPLES_DIR) / ("hash_" + name + ".png"));
  }

  if (update) {
    std::map<std::string, ImageHash> hashes;
    for (const auto& [name, image] : images) {
      hashes[name] = dHash(image);
      writePng(image, reference_dir / (name + ".png"));
    }
    writeHashFile(
        hash_file, hashes,
        "dHash (64-bit) of the synthetic figures of tests/regression/render_hash_test.cpp.\n"
        "Regenerate on purpose with UNDEX_UPDATE_HASHES=1 (see that file).");
    std::cout << "rewrote " << hash_file << std::endl;
    return;
  }

  const auto stored = readHashFile(hash_file);
  for (const auto& [name, image] : images) {
    SCOPED_TRACE(name);
    const auto it = stored.find(name);
    if (it == stored.end()) {
      ADD_FAILURE() << "no stored hash for \"" << name << "\" in " << hash_file
                    << "; run with UNDEX_UPDATE_HASHES=1 to create it";
      continue;
    }
    const fs::path artifacts = fs::path(UNDEX_TEST_OUTPUT_DIR) / "hash_mismatch" / name;
    fs::remove_all(artifacts);
    const HashCheck check =
        checkImageHash(image, it->second, kMaxDistance, artifacts, reference_dir / (name + ".png"));
    EXPECT_TRUE(check.ok) << name << ": " << check.message
                          << "\n(if the change is intended: UNDEX_UPDATE_HASHES=1)";
    std::cout << name << ": " << check.message << std::endl;
  }
}

// ---- Montage and plot CSV ----------------------------------------------------------------------

TEST(Montage, PanelsSideBySide) {
  const fs::path dir = outputDir("montage");
  auto red = makeImage(50, 40, [](int, int) { return 0; });
  std::vector<fs::path> files;
  for (int k = 0; k < 3; ++k) {
    auto image = makeImage(50, 40, [k](int, int) { return 60 * (k + 1); });
    files.push_back(dir / ("panel" + std::to_string(k) + ".png"));
    writePng(image, files.back());
  }
  const fs::path out = dir / "montage.png";
  montage(files, 2, out, 10);
  auto m = readPng(out);
  int d[3];
  m->GetDimensions(d);
  EXPECT_EQ(d[0], 2 * 50 + 3 * 10);
  EXPECT_EQ(d[1], 2 * 40 + 3 * 10);
  // Panel 0 top left, panel 1 top right, panel 2 bottom left, white elsewhere.
  auto rgb = toRgb(m);
  EXPECT_EQ(pixelAt(rgb, 35, d[1] - 30).r, 60);
  EXPECT_EQ(pixelAt(rgb, 95, d[1] - 30).r, 120);
  EXPECT_EQ(pixelAt(rgb, 35, 30).r, 180);
  EXPECT_EQ(pixelAt(rgb, 95, 30).r, 255);
  EXPECT_THROW(montage({}, 2, out), std::invalid_argument);
  EXPECT_THROW(montage({dir / "missing.png"}, 2, out), std::runtime_error);
}

TEST(LinePlot, WritesPngAndCsvWithUnits) {
  const fs::path dir = outputDir("line_plot");
  LinePlotOptions options;
  options.x_title = "Time";
  options.x_unit = "µs";
  options.y_title = "Pressure";
  options.y_unit = "MPa";
  LinePlot shared(options);
  shared.addSeries({"point 1", {0, 1, 2}, {0.5, 1.25, 0.1}});
  shared.addSeries({"point 2", {0, 1, 2}, {0, 2, 3}});
  EXPECT_EQ(shared.csvText(),
            "Time [µs],point 1: Pressure [MPa],point 2: Pressure [MPa]\n"
            "0,0.5,0\n1,1.25,2\n2,0.1,3\n");
  shared.write(dir / "probe.png");
  EXPECT_TRUE(fs::exists(dir / "probe.png"));
  EXPECT_TRUE(fs::exists(dir / "probe.csv"));

  LinePlot ragged(options);
  ragged.addSeries({"a", {0, 1}, {1, 2}});
  ragged.setReference({"ref, formula", {0, 0.5, 1}, {1, 1.5, 2}});
  EXPECT_EQ(ragged.csvText(),
            "a: Time [µs],a: Pressure [MPa],\"ref, formula: Time [µs]\",\"ref, formula: Pressure "
            "[MPa]\"\n0,1,0,1\n1,2,0.5,1.5\n,,1,2\n");
  EXPECT_THROW(ragged.addSeries({"bad", {0, 1}, {1}}), std::invalid_argument);
}
