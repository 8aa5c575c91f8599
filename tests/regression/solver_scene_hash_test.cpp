// Image-hash regression of a small deterministic solver scene (about a second): a TNT charge
// in water, half model, run for 8 µs through the real pipeline (case text → particles →
// Simulation → ParticleView → vtkPolyData → offscreen frame). Guards the solver and the renderer
// together. Refresh on purpose: UNDEX_UPDATE_HASHES=1 ctest --preset release -R SolverScene
// (rewrites tests/regression/hashes/solver_scene_hashes.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <vtkImageData.h>
#include <vtkPolyData.h>
#include "case/case_file.hpp"
#include "geometry/lattice.hpp"

#include "render/frame_renderer.hpp"
#include "render/image_hash.hpp"
#include "render/image_io.hpp"
#include "render/poly_data.hpp"
#include "sph/simulation.hpp"

using namespace undex;
namespace fs = std::filesystem;

namespace {

constexpr const char* kScene = R"toml(
[case]
name = "hash_scene"
end_time = "8 us"
charge_radius = "15 mm"
[numerics]
dx = "2.5 mm"
symmetry = ["x=0"]
[materials.tnt]
preset = "tnt"
[materials.water]
preset = "water"
[[bodies]]
name = "charge"
material = "tnt"
shape = "disk"
center = [0.0, 0.0]
radius = "15 mm"
[[bodies]]
name = "water"
material = "water"
shape = "disk"
center = [0.0, 0.0]
radius = "0.1 m"
subtract_bodies = ["charge"]
[detonation]
mode = "programmed"
point = [0.0, 0.0]
)toml";

// Same limit as render_hash_test.cpp (llvmpipe / FreeType version differences).
constexpr int kMaxDistance = 6;

}  // namespace

TEST(SolverScene, FramesMatchStoredHashesAndShowTheBlast) {
  unsetenv("DISPLAY");
  const Scene scene = parseCase(kScene, "<hash scene>");
  const ParticleLattice lat = buildParticles(scene);
  InitialParticles<2> init{
      lat.position_m, lat.velocity_m_s, lat.area_m2, lat.material, lat.body, {}, {}};
  DetonationSetup<2> det{scene.detonation.mode, xy(scene.detonation.point_m), 1.5};
  Simulation<2> sim(scene.materials, scene.numerics, init, det);
  sim.advanceTo(scene.numerics.end_time_s);
  auto poly = render::toPolyData(sim.view(scene.name, {"charge", "water"}), false);
  poly = render::mirrorAboutYAxis(poly);

  render::FrameOptions opts;
  opts.width_px = 400;
  opts.height_px = 400;
  opts.region = render::Region::circle(0.0, 0.0, 0.1);
  opts.particle_spacing_m = scene.numerics.dx_m;
  const render::FrameRenderer renderer(opts);
  render::FieldStyle style;  // pressure 0–2 GPa
  style.max = 3e9;
  auto pressure = renderer.renderField(poly, style);
  auto materials = renderer.renderMaterials(poly);

  // Physics sanity, independent of the stored hashes: the hottest colour in the water (least
  // blue on the rainbow map) sits on the shock ring. The charge edge lights at 15 mm / D =
  // 2.2 µs; a ~3 GPa water shock (Us ≈ 3 km/s on the water Hugoniot) then runs ~17 mm in the
  // remaining 5.8 µs, so the ring is near r = 32 mm: accept 24–40 mm (±3 smoothing lengths).
  // Far out (r = 90 mm) the water is undisturbed: pure blue.
  // The ring's centre: mean radius of the pixels with little blue (b < 64) along y = 0.
  double sum_r = 0.0;
  int count = 0, least_blue = 256;
  for (double r = 0.017; r < 0.095; r += 0.0005) {
    const auto px = renderer.pixelOf(-r, 0.0);
    const auto rgb = render::pixelAt(pressure, int(px[0]), int(px[1]));
    least_blue = std::min<int>(least_blue, rgb.b);
    if (rgb.b < 64) sum_r += r, ++count;
  }
  ASSERT_GT(count, 0) << "no hot pixel in the water";
  const double hottest_r = sum_r / count;
  const auto cold_px = renderer.pixelOf(-0.09, 0.0);
  const auto cold = render::pixelAt(pressure, int(cold_px[0]), int(cold_px[1]));
  std::cout << "hottest water pixel at r = " << hottest_r << " m (blue " << least_blue
            << "); r = 0.09 m RGB " << int(cold.r) << "," << int(cold.g) << "," << int(cold.b)
            << std::endl;
  EXPECT_GT(hottest_r, 0.024);
  EXPECT_LT(hottest_r, 0.040);
  EXPECT_LT(least_blue, 128);
  EXPECT_EQ(cold.r, 0);
  EXPECT_GT(cold.b, 200);

  const fs::path hash_file = fs::path(UNDEX_HASH_FILE).parent_path() / "solver_scene_hashes.txt";
  const std::map<std::string, vtkSmartPointer<vtkImageData>> images = {
      {"solver_pressure", pressure}, {"solver_material", materials}};
  fs::create_directories(UNDEX_SAMPLES_DIR);
  for (const auto& [name, image] : images)
    render::writePng(image, fs::path(UNDEX_SAMPLES_DIR) / (name + ".png"));
  const char* update = std::getenv("UNDEX_UPDATE_HASHES");
  if (update && std::string(update) == "1") {
    std::map<std::string, render::ImageHash> hashes;
    for (const auto& [name, image] : images) hashes[name] = render::dHash(image);
    render::writeHashFile(hash_file, hashes,
                          "dHash of the solver scene of tests/regression/"
                          "solver_scene_hash_test.cpp.\nRegenerate on purpose with "
                          "UNDEX_UPDATE_HASHES=1.");
    return;
  }
  const auto stored = render::readHashFile(hash_file);
  for (const auto& [name, image] : images) {
    const auto it = stored.find(name);
    ASSERT_NE(it, stored.end()) << "no stored hash for " << name << " in " << hash_file;
    const fs::path artifacts = fs::path(UNDEX_TEST_OUTPUT_DIR) / "hash_mismatch" / name;
    fs::remove_all(artifacts);
    const auto check = render::checkImageHash(image, it->second, kMaxDistance, artifacts);
    EXPECT_TRUE(check.ok) << name << ": " << check.message;
  }
}
