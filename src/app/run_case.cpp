// Drivers for `undex run` and `undex check`.
#include "app/run_case.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

#include <vtkPolyData.h>
#include "analysis/damage_tracker.hpp"
#include "app/analysis_output.hpp"
#include "case/case_file.hpp"
#include "case/default_case.hpp"
#include "core/error.hpp"
#include "geometry/lattice.hpp"
#include "render/atomic_file.hpp"
#include "render/frame_renderer.hpp"
#include "render/line_plot.hpp"
#include "render/poly_data.hpp"
#include "render/render_series.hpp"
#include "render/vtp_series_writer.hpp"
#include "sph/simulation.hpp"

namespace undex::app {
namespace fs = std::filesystem;
namespace {

constexpr long long kParticleLimit = 5'000'000;  // refuse above this unless --force

InitialParticles<2> toInitial(const ParticleLattice& lat) {
  InitialParticles<2> init;
  init.x = lat.position_m;
  init.v = lat.velocity_m_s;
  init.volume = lat.area_m2;
  init.mat = lat.material;
  init.body = lat.body;
  return init;
}

DetonationSetup<2> toDetonation(const Detonation& d) {
  DetonationSetup<2> s;
  s.mode = d.mode;
  s.point = d.point_m;
  s.burn_width_h = d.burn_width_h;
  return s;
}

std::vector<std::string> bodyNames(const Scene& scene) {
  std::vector<std::string> names;
  for (const auto& b : scene.bodies) names.push_back(b.name);
  return names;
}

render::Region toRegion(const RenderRegion& r) {
  if (r.kind == RenderRegion::Kind::Circle)
    return render::Region::circle(r.center_m.x(), r.center_m.y(), r.radius_m);
  return render::Region::rectangle(r.min_m.x(), r.max_m.x(), r.min_m.y(), r.max_m.y());
}

render::RenderSettings renderSettingsFor(const Scene& scene) {
  render::RenderSettings rs;
  rs.width_px = scene.outputs.image_px;
  rs.height_px = scene.outputs.image_px;
  rs.title = scene.name;
  rs.montage_times_s = scene.outputs.montage_times_s;
  rs.field_frames = render::RenderSettings::defaultFieldFrames();
  rs.field_frames[0].region = toRegion(scene.outputs.pressure_region);
  rs.field_frames[0].style.min = scene.outputs.pressure_range_pa[0];
  rs.field_frames[0].style.max = scene.outputs.pressure_range_pa[1];
  rs.field_frames[1].region = toRegion(scene.outputs.strain_region);
  rs.field_frames[1].style.min = scene.outputs.strain_range[0];
  rs.field_frames[1].style.max = scene.outputs.strain_range[1];
  rs.material_region = toRegion(scene.outputs.strain_region);
  return rs;
}

// Probe histories: pressure (SPH interpolation at a fixed point) or displacement of the
// particle nearest the probe at t = 0.
struct ProbeTrack {
  std::string name, quantity;
  Vec2 point;
  int particle_id = -1;
  std::vector<double> t_s, value;
};

std::string fmtDuration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

Scene loadScene(const std::string& case_path, const RunOptions& options) {
  Scene scene =
      case_path.empty() ? parseCase(kDefaultCaseToml, "<built-in default>") : loadCase(case_path);
  if (options.resolution_factor != 1.0) scene.numerics.dx_m *= options.resolution_factor;
  if (options.threads > 0) scene.numerics.threads = options.threads;
  return scene;
}

int checkCase(const Scene& scene, const RunOptions& options) {
  const ParticleEstimate est = estimateParticleCount(scene);
  fmt::print("case '{}' ({}): dx = {:.4g} m, end time {:.4g} s\n", scene.name, scene.source_file,
             scene.numerics.dx_m, scene.numerics.end_time_s);
  fmt::print("estimated particles: {} (~{:.1f} MB at {:.0f} B/particle)\n", est.particles,
             est.bytes / 1e6, kBytesPerParticle);
  if (est.particles > kParticleLimit && !options.force) {
    fmt::print("refusing to build more than {} particles without --force\n", kParticleLimit);
    return 2;
  }
  const ParticleLattice lat = buildParticles(scene);
  std::vector<long> per_body(scene.bodies.size(), 0);
  for (int b : lat.body) ++per_body[b];
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    fmt::print("  body '{}' ({}): {} particles\n", scene.bodies[b].name,
               scene.materials[scene.bodies[b].material].name, per_body[b]);
  Simulation<2> sim(scene.materials, scene.numerics, toInitial(lat),
                    toDetonation(scene.detonation));
  const auto t0 = std::chrono::steady_clock::now();
  sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double steps = scene.numerics.end_time_s / std::max(sim.dt(), 1e-30);
  fmt::print("particles built: {}; first time step {:.3e} s; ~{:.0f} steps to end time\n",
             lat.size(), sim.dt(), steps);
  fmt::print(
      "one step took {:.3f} s here: estimated run time {} (dt grows or shrinks as waves "
      "develop)\n",
      wall, fmtDuration(wall * steps));
  return 0;
}

int runCase(const Scene& scene, const RunOptions& options) {
  const fs::path out = options.output_root / scene.name;
  if (fs::exists(out) && !fs::is_empty(out) && !options.overwrite)
    throw InputError(out.string(), 0, "",
                     "an earlier run is here; pass --overwrite to replace it (nothing was "
                     "changed)");
  const ParticleEstimate est = estimateParticleCount(scene);
  if (est.particles > kParticleLimit && !options.force)
    throw InputError(scene.source_file, 0, "numerics.dx",
                     fmt::format("about {} particles (~{:.1f} GB): above the limit of {}; pass "
                                 "--force to run anyway",
                                 est.particles, est.bytes / 1e9, kParticleLimit));
  if (scene.numerics.threads > 0) omp_set_num_threads(scene.numerics.threads);
  const ParticleLattice lat = buildParticles(scene);
  if (fs::exists(out) && options.overwrite) fs::remove_all(out);
  fs::create_directories(out);
  render::writeTextAtomically(out / "case.toml", scene.source_text);
  writeRunInfo(out, scene, options.resolution_factor, lat.size());
  fmt::print("undex: case '{}', {} particles, dx = {:.4g} m, end time {:.4g} s, output {}\n",
             scene.name, lat.size(), scene.numerics.dx_m, scene.numerics.end_time_s, out.string());

  Simulation<2> sim(scene.materials, scene.numerics, toInitial(lat),
                    toDetonation(scene.detonation));
  render::VtpSeriesWriter series(out, {.mirror_full_model = scene.outputs.mirror_full_model});
  const auto names = bodyNames(scene);
  analysis::DamageTracker damage(scene, sim.particles());  // K, N, H: README "Damage metrics"

  std::vector<ProbeTrack> probes;
  for (const Probe& p : scene.probes) {
    ProbeTrack t{p.name, p.quantity, p.position_m, -1, {}, {}};
    if (p.quantity == "displacement") {
      const auto& P = sim.particles();
      double best = INFINITY;
      for (std::size_t i = 0; i < P.n_real; ++i) {
        const double d = (P.x0[i] - p.position_m).norm();
        if (d < best) best = d, t.particle_id = P.id[i];
      }
    }
    probes.push_back(t);
  }
  std::ostringstream energy_csv;
  energy_csv << "time_s,step,kinetic_J_per_m,internal_J_per_m,total_J_per_m\n";
  const double E0 = sim.energy().total();

  const bool frames = options.frames && scene.outputs.frames;
  const render::RenderSettings render_settings = renderSettingsFor(scene);
  std::size_t frame_index = 0;
  auto observe = [&]() {
    const ParticleView view = sim.view(scene.name, names);
    if (scene.outputs.vtp || frames) {
      // One VTK pipeline per output: the view becomes vtkPolyData once, for the file and frames.
      auto poly = render::toPolyData(view, false);
      if (scene.outputs.vtp) series.write(poly);
      if (frames) render::renderFrame(poly, frame_index, out / "frames", render_settings);
      ++frame_index;
    }
    const auto& P = sim.particles();
    for (ProbeTrack& t : probes) {
      double v = NAN;
      if (t.quantity == "pressure") {
        v = sim.samplePressure(t.point);
      } else {
        for (std::size_t i = 0; i < P.n_real; ++i)
          if (P.id[i] == t.particle_id) v = (P.x[i] - P.x0[i]).norm();
      }
      t.t_s.push_back(sim.time());
      t.value.push_back(v);
    }
    damage.observe(sim.time(), sim.particles());
    const EnergyBudget e = sim.energy();
    energy_csv << fmt::format("{:.9e},{},{:.9e},{:.9e},{:.9e}\n", sim.time(), sim.stepCount(),
                              e.kinetic_J, e.internal_J, e.total());
  };

  const double t_end = scene.numerics.end_time_s, interval = scene.outputs.interval_s;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  observe();
  long next_output = 1;
  int code = 0;
  try {
    while (sim.time() < t_end * (1 - 1e-12) && sim.stepCount() < scene.numerics.max_steps) {
      sim.step();
      damage.afterStep(sim.particles());  // peak pressures for the σ_A/σ_B partition
      if (sim.time() >= next_output * interval * (1 - 1e-9) || sim.time() >= t_end) {
        observe();
        next_output = static_cast<long>(std::floor(sim.time() / interval + 1e-9)) + 1;
      }
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_print).count() > 2.0) {
        last_print = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        const double rate = double(sim.particles().n_real) * sim.stepCount() / wall;
        const double eta = wall * (t_end - sim.time()) / std::max(sim.time(), 1e-30);
        fmt::print(
            "  t = {:8.2f} us  step {:7d}  dt = {:.3e} s  {:.3g} particle-steps/s  "
            "ETA {}\n",
            sim.time() * 1e6, sim.stepCount(), sim.dt(), rate, fmtDuration(eta));
        std::fflush(stdout);
      }
    }
  } catch (const SolverError& e) {
    fmt::print(stderr, "undex: run stopped: {}\nthe output up to t = {:.4g} s is kept in {}\n",
               e.what(), sim.time(), out.string());
    code = 3;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double E1 = sim.energy().total();
  fmt::print(
      "undex: {} steps to t = {:.4g} s in {:.1f} s wall ({:.3g} particle-steps/s); energy "
      "drift {:.3e}\n",
      sim.stepCount(), sim.time(), wall,
      double(sim.particles().n_real) * sim.stepCount() / std::max(wall, 1e-9),
      (E1 - E0) / std::abs(E0));
  render::writeTextAtomically(out / "energy.csv", energy_csv.str());
  writeDamageOutputs(out, scene, damage, frames);

  // Probe CSV and plots.
  if (!probes.empty()) {
    std::ostringstream csv;
    csv << "probe,quantity,time_s,value_SI\n";
    for (const auto& t : probes)
      for (std::size_t k = 0; k < t.t_s.size(); ++k)
        csv << fmt::format("{},{},{:.9e},{:.9e}\n", t.name, t.quantity, t.t_s[k], t.value[k]);
    render::writeTextAtomically(out / "probes.csv", csv.str());
  }
  if (frames && scene.outputs.vtp) {
    for (const std::string q : {"pressure", "displacement"}) {
      const bool pressure = q == "pressure";
      render::LinePlot plot(
          {.title = scene.name + (pressure ? ": pressure at probes" : ": deflection at probes"),
           .x_title = "Time",
           .x_unit = "us",
           .y_title = pressure ? "Pressure" : "Deflection N = d/R",
           .y_unit = pressure ? "MPa" : "-"});
      int n = 0;
      for (const auto& t : probes) {
        if (t.quantity != q) continue;
        render::PlotSeries s{t.name, {}, {}};
        for (std::size_t k = 0; k < t.t_s.size(); ++k) {
          if (!std::isfinite(t.value[k])) continue;
          s.x.push_back(t.t_s[k] * 1e6);
          s.y.push_back(pressure ? t.value[k] * 1e-6 : t.value[k] / scene.charge_radius_m);
        }
        if (s.x.size() < 2) continue;
        plot.addSeries(s);
        if (pressure && !damage.active())  // free field: the paper's empirical curve (Fig. 3)
          addEmpiricalReference(plot, scene, t.point, t.t_s, t.value, n);
        ++n;
      }
      if (n > 0) plot.write(out / (q + "_probes.png"));
    }
    const auto result = render::renderSeries(out, render_settings, /*frames_exist=*/true);
    fmt::print("undex: {} frames and {} montages in {}\n", result.frames.size(),
               result.montages.size(), (out / "frames").string());
  }
  fmt::print("undex: open {} in ParaView\n", (out / "particles.pvd").string());
  return code;
}

}  // namespace undex::app
