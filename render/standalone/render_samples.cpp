// Development tool (not part of undex): renders sample figures of a synthetic single-hull-like
// scene with the paper's regions, to look at: render_samples <output folder>.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "render/frame_renderer.hpp"
#include "render/line_plot.hpp"
#include "render/montage.hpp"
#include "render/offscreen_context.hpp"
#include "render/poly_data.hpp"
#include "render/render_series.hpp"
#include "render/vtp_series_writer.hpp"

using namespace undex;
using namespace undex::render;
namespace fs = std::filesystem;

// Timing of the steps an output costs for a paper-sized half model (~700 000 particles).
void bench(const fs::path& out) {
  using clock = std::chrono::steady_clock;
  auto seconds = [](clock::time_point a) {
    return std::chrono::duration<double>(clock::now() - a).count();
  };
  const double dx = 0.005;
  std::vector<double> pos, p, vec, tensor;
  std::vector<int> mat;
  for (double x = -2.2 + dx / 2; x < 0; x += dx) {
    for (double y = -4.0 + dx / 2; y < 4.0; y += dx) {
      pos.insert(pos.end(), {x, y, 0.0});
      p.push_back(1e9 * std::exp(-(x * x + (y + 3.5) * (y + 3.5)) / 0.05));
      vec.insert(vec.end(), {x, y, 0.0});
      tensor.insert(tensor.end(), {x, y, 0.0, x * y, 0.0, 0.0});
      mat.push_back(1);
    }
  }
  ParticleView v;
  v.count = mat.size();
  v.position_m = pos.data();
  v.fields = {{"pressure_Pa", 1, p.data()},
              {"velocity_m_s", 3, vec.data()},
              {"stress_Pa", 6, tensor.data()}};
  v.int_fields = {{"material_id", mat.data()}};
  v.material_names = {"TNT", "water"};
  v.particle_spacing_m = dx;
  auto t0 = clock::now();
  auto half = toPolyData(v, false);
  std::printf("bench: %zu particles; toPolyData %.2f s", v.count, seconds(t0));
  t0 = clock::now();
  auto full = mirrorAboutYAxis(half);
  std::printf(", mirror %.2f s", seconds(t0));
  t0 = clock::now();
  writeVtp(half, out / "bench.vtp");
  std::printf(", writeVtp (half, 3 fields) %.2f s", seconds(t0));
  FrameOptions o;
  o.region = Region::circle(0.0, -3.528, 0.5);
  t0 = clock::now();
  FrameRenderer(o).writeField(full, FieldStyle{}, out / "bench_circle.png");
  std::printf(", circle frame %.2f s", seconds(t0));
  o.region = Region::rectangle(-2.2, 2.2, -4.0, 4.0);
  t0 = clock::now();
  FrameRenderer(o).writeField(full, FieldStyle{}, out / "bench_whole.png");
  std::printf(", whole-model frame %.2f s\n", seconds(t0));
}

int main(int argc, char** argv) {
  const fs::path out = argc > 1 ? argv[1] : "samples";
  if (argc > 2 && std::string(argv[2]) == "--bench") {
    fs::create_directories(out);
    bench(out);
    return 0;
  }
  fs::create_directories(out);
  std::printf("GL_RENDERER %s\n", OffscreenContext::instance().rendererString().c_str());
  const double dx = 0.005, r_out = 3.528, t_shell = 0.028, r_tnt = 0.1;
  const double cy = -(r_out + r_tnt);  // charge centre below the shell
  VtpSeriesWriter series(out / "case");
  for (int k = 0; k < 4; ++k) {
    const double time = 40e-6 + 120e-6 * k;
    std::vector<double> pos, p, eps;
    std::vector<int> mat, failed;
    for (double x = -1.0 + dx / 2; x < 0; x += dx) {
      for (double y = -4.3 + dx / 2; y < -2.9; y += dx) {
        const double r = std::hypot(x, y);
        const double rc = std::hypot(x, y - cy);
        int m;
        if (r <= r_out && r >= r_out - t_shell)
          m = 2;
        else if (rc <= r_tnt * (1 + 2.0 * k))
          m = 0;
        else if (r < r_out - t_shell)
          continue;  // void inside the hull
        else
          m = 1;
        const double front = 1500.0 * time + r_tnt;  // shock radius in water
        const double shock = 2e9 * std::exp(-std::pow((rc - front) / 0.03, 2)) * (0.2 / (0.2 + rc));
        const double products = m == 0 ? 1.5e9 / (1 + 3 * k) : 0.0;
        pos.insert(pos.end(), {x, y, 0.0});
        p.push_back(shock + products);
        const double e = m == 2 ? 0.4 * std::exp(-x * x / (0.02 * (1 + k))) * (k + 1) / 4.0 : 0.0;
        eps.push_back(e);
        mat.push_back(m);
        failed.push_back(m == 2 && e > 0.3 ? 1 : 0);
      }
    }
    ParticleView v;
    v.count = mat.size();
    v.time_s = time;
    v.step = 1000 * k;
    v.position_m = pos.data();
    v.fields = {{"pressure_Pa", 1, p.data()}, {"plastic_strain", 1, eps.data()}};
    v.int_fields = {{"material_id", mat.data()}, {"failed", failed.data()}};
    v.material_names = {"TNT", "water", "steel"};
    v.particle_spacing_m = dx;
    series.write(v);
    std::printf("step %d: %zu particles\n", k, v.count);
  }
  RenderSettings settings;
  settings.title = "single hull (synthetic)";
  const auto result = renderSeries(out / "case", settings);
  for (const auto& f : result.montages) std::printf("%s\n", f.c_str());

  // One large frame, to check text and splats at print resolution.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((out / "case" / series.entries().back().file).c_str());
  reader->Update();
  FrameOptions big;
  big.width_px = big.height_px = 1600;
  big.region = Region::circle(0.0, -3.528, 0.5);
  big.title = "single hull (synthetic), 1600 px";
  FrameRenderer(big).writeField(mirrorAboutYAxis(reader->GetOutput()), FieldStyle{},
                                out / "pressure_1600px.png");
  return 0;
}
