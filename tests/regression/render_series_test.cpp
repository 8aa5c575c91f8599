// renderSeries: frames and montages rendered again from a written .vtp series.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <vtkImageData.h>

#include "render/image_io.hpp"
#include "render/render_series.hpp"
#include "render/vtp_series_writer.hpp"
#include "synthetic_particles.hpp"

namespace fs = std::filesystem;
using namespace undex::render;
using undex::test::SyntheticState;

namespace {
const bool kDisplayUnset = [] {
  unsetenv("DISPLAY");
  return true;
}();

RenderSettings syntheticSettings() {
  RenderSettings s;
  s.width_px = 400;
  s.height_px = 400;
  s.field_frames = RenderSettings::defaultFieldFrames();
  s.field_frames[0].region = Region::circle(0.0, 0.2, 0.5);
  s.field_frames[1].region = Region::rectangle(-0.5, 0.5, -0.2, 0.2);
  s.field_frames[1].style.max = 0.3;
  s.material_region = Region::rectangle(-0.6, 0.6, -0.7, 0.7);
  s.title = "synthetic";
  s.montage_times_s = {0.0, 45e-6, 1.0};  // nearest: 0, 50 µs, and the last frame
  s.montage_columns = 3;
  return s;
}
}  // namespace

TEST(RenderSeries, PickFrames) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(pickFrames(t, {}), (std::vector<std::size_t>{0, 2, 4, 6}));
  EXPECT_EQ(pickFrames(t, {2.4, 2.6, 100}), (std::vector<std::size_t>{2, 3, 6}));
  EXPECT_EQ(pickFrames({0, 1}, {}), (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(pickFrames({}, {1.0}).empty());
}

TEST(RenderSeries, FramesAndMontagesFromPvd) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / "render_series";
  fs::remove_all(dir);
  {
    VtpSeriesWriter writer(dir);
    for (int k = 0; k < 3; ++k) writer.write(SyntheticState(k, 50e-6 * k, 10 * k).view());
  }
  const RenderSeriesResult result = renderSeries(dir, syntheticSettings());
  ASSERT_EQ(result.frames.size(), 9u);  // 3 times × (pressure, plastic strain, material)
  ASSERT_EQ(result.montages.size(), 3u);
  EXPECT_EQ(result.frames[0], dir / "frames/pressure_00000.png");
  EXPECT_EQ(result.frames[8], dir / "frames/material_00002.png");
  for (const auto& f : result.frames) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_EQ(result.montages[0], dir / "frames/montage_pressure.png");
  int d[3];
  readPng(result.montages[0])->GetDimensions(d);
  EXPECT_EQ(d[0], 3 * 400 + 4 * 10);
  EXPECT_EQ(d[1], 400 + 2 * 10);

  // Keep a few for people to look at.
  fs::create_directories(UNDEX_SAMPLES_DIR);
  for (const char* name : {"montage_pressure.png", "montage_plastic_strain.png",
                           "montage_material.png", "pressure_00001.png"}) {
    fs::copy_file(dir / "frames" / name,
                  fs::path(UNDEX_SAMPLES_DIR) / ("series_" + std::string(name)),
                  fs::copy_options::overwrite_existing);
  }
}

TEST(RenderSeries, GlobsVtpWithoutPvdAndFailsWithoutSeries) {
  const fs::path dir = fs::path(UNDEX_TEST_OUTPUT_DIR) / "render_series_glob";
  fs::remove_all(dir);
  {
    VtpSeriesWriter writer(dir);
    for (int k = 0; k < 2; ++k) writer.write(SyntheticState(k, 50e-6 * k, 10 * k).view());
  }
  fs::remove(dir / "particles.pvd");
  RenderSettings s = syntheticSettings();
  s.field_frames.resize(1);
  s.material_map = false;
  s.montage_times_s.clear();
  const auto result = renderSeries(dir, s);
  EXPECT_EQ(result.frames.size(), 2u);
  EXPECT_EQ(result.montages.size(), 1u);
  EXPECT_THROW(renderSeries(dir / "nothing_here", s), std::runtime_error);
}
