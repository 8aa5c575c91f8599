// Drivers for `undex run` and `undex check`.
#include "app/run_case.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/core.h>

#include <vtkPolyData.h>
#include "analysis/damage3d.hpp"
#include "analysis/damage_tracker.hpp"
#include "app/analysis_output.hpp"
#include "case/case_file.hpp"
#include "case/default_case.hpp"
#include "case/units.hpp"
#include "core/error.hpp"
#include "core/human_units.hpp"
#include "geometry/lattice.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "parallel/communicator.hpp"
#include "render/atomic_file.hpp"
#include "render/frame_renderer.hpp"
#include "render/line_plot.hpp"
#include "render/poly_data.hpp"
#include "render/render_series.hpp"
#include "render/vtp_series_writer.hpp"
#include "sph/blowup.hpp"
#include "sph/scene_setup.hpp"
#include "sph/simulation.hpp"

namespace undex::app {
namespace fs = std::filesystem;
namespace {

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
  if (scene.numerics.geometry == GeometryKind::ThreeD) {
    // The particles whose centres lie within one spacing of the plane: on a mirror plane the
    // layer next to it, between two layers both.
    rs.cut_axis = scene.outputs.cut.axis;
    rs.cut_offset_m = scene.outputs.cut.offset_m;
    rs.cut_half_width_m = scene.numerics.dx_m;
    // A half model about x = 0 is drawn whole when x is one of the cut's axes (the first).
    bool half_x = false;
    for (const SymmetryPlane& pl : scene.numerics.symmetry)
      half_x = half_x || (pl.axis == 0 && pl.offset_m == 0.0 && !pl.keep_upper);
    rs.mirror_full_model = half_x && rs.cut_axis != 0;
    // The structure in 3D, coloured by plastic strain: the particles of the materials with
    // strength, completed by the mirror planes' images, seen from the charge's side.
    std::vector<std::string> solids;
    for (const Material& m : scene.materials)
      if (m.hasStrength()) solids.push_back(m.name);
    if (!solids.empty()) {
      render::SolidView view;
      const Vec3& d = scene.detonation.point_m;
      view.toward_m = {d.x(), d.y(), d.z()};
      for (const SymmetryPlane& pl : scene.numerics.symmetry)
        view.mirrors.emplace_back(pl.axis, pl.offset_m);
      rs.solid_view = view;
      rs.solid_style = rs.field_frames[1].style;
      rs.solid_style.only_materials = solids;
    }
  }
  return rs;
}

// Probe histories: pressure (SPH interpolation at a fixed point) or displacement of the
// particle nearest the probe at t = 0, sampled every output.probe_interval (default: every step).
template <int Dim>
struct ProbeTrack {
  std::string name, quantity;
  Vec<Dim> point;
  int particle_id = -1;
  // Where the tracked particle was last found in the particle arrays. The solver re-sorts them
  // by cell every numerics.sort_interval steps; between sorts this index stays valid, so a
  // sample is O(1) and the particle is searched for again only after a sort moved it. Not part
  // of the state (a resumed run finds it again).
  std::size_t index = 0;
  std::vector<double> t_s, value;
};

// The tracked particle's displacement |x − x0|; NaN if it is gone (it cannot be: particles are
// kept).
template <int Dim>
double trackedDisplacement(ProbeTrack<Dim>& t, const Particles<Dim>& P) {
  if (t.index >= P.n_real || P.id[t.index] != t.particle_id) {
    t.index = P.n_real;
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (P.id[i] == t.particle_id) {
        t.index = i;
        break;
      }
    if (t.index >= P.n_real) return NAN;
  }
  return (P.x[t.index] - P.x0[t.index]).norm();
}

std::string fmtDuration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

// Under MPI the ranks leave the time loop together: `f` runs on every rank (collectives inside it
// must not be skipped by a throw on one rank only), and if it threw on any rank, every rank
// throws: its own error where it failed, elsewhere an error of the same kind that points at it,
// so that every rank ends with the exit code one process would give.
template <class F>
void allOrNone(const parallel::Communicator& comm, F&& f) {
  if (!comm.distributed()) {
    f();
    return;
  }
  std::exception_ptr mine;
  int kind = 0;  // 1 solver, 2 output, 3 input, 4 anything else
  try {
    f();
  } catch (const SolverError&) {
    mine = std::current_exception(), kind = 1;
  } catch (const OutputError&) {
    mine = std::current_exception(), kind = 2;
  } catch (const InputError&) {
    mine = std::current_exception(), kind = 3;
  } catch (const std::exception&) {
    mine = std::current_exception(), kind = 4;
  }
  const int worst = static_cast<int>(comm.max(kind));
  if (mine) std::rethrow_exception(mine);
  const std::string note = "stopped with another rank (its message says why)";
  switch (worst) {
    case 1:
      throw SolverError(note);
    case 2:
      throw OutputError(note);
    case 3:
      throw InputError("", 0, "", note);
    case 4:
      throw std::runtime_error(note);
    default:
      return;
  }
}

// The tracked particle's displacement over all ranks (the one that holds it answers).
template <int Dim>
double trackedDisplacementAll(ProbeTrack<Dim>& t, const Simulation<Dim>& sim) {
  const auto& comm = sim.communicator();
  if (!comm.distributed()) return trackedDisplacement(t, sim.particles());
  const double here = trackedDisplacement(t, sim.particles());  // NaN where it is not held
  const double d = comm.max(std::isnan(here) ? -1.0 : here);
  return d < 0.0 ? NAN : d;
}

}  // namespace

Scene loadScene(const std::string& case_path, const RunOptions& options) {
  Scene scene =
      case_path.empty() ? parseCase(kDefaultCaseToml, "<built-in default>") : loadCase(case_path);
  if (options.resolution_factor != 1.0) scene.numerics.dx_m *= options.resolution_factor;
  if (options.threads > 0) scene.numerics.threads = options.threads;
  if (!options.end_time.empty()) {
    // A shorter (or longer) run of the same scene: smoke tests, a first look.
    const double t = units::parseQuantity(options.end_time, units::Dimension::Time, "command line",
                                          0, "--end-time");
    if (!(t > 0.0)) throw InputError("command line", 0, "--end-time", "must be a positive time");
    scene.numerics.end_time_s = t;
  }
  return scene;
}

namespace {
template <class Lattice>
int checkBuilt(const Scene& scene, const Lattice& lat);
}  // namespace

int checkCase(const Scene& scene, const RunOptions& options) {
  const ParticleEstimate est = estimateParticleCount(scene);
  fmt::print("case '{}' ({}): dx = {:.4g} m, end time {:.4g} s\n", scene.name, scene.source_file,
             scene.numerics.dx_m, scene.numerics.end_time_s);
  fmt::print("estimated particles: {} (~{} at {:.0f} B/particle)\n", humanCount(est.total),
             humanBytes(est.bytes), est.total > 0.0 ? est.bytes / est.total : kBytesPerParticle);
  if (est.particles > kParticleLimit && !options.force) {
    fmt::print("refusing to build more than {} particles without --force\n", kParticleLimit);
    return 2;
  }
  if (scene.numerics.geometry == GeometryKind::ThreeD)
    return checkBuilt(scene, buildParticles3d(scene));
  return checkBuilt(scene, buildParticles(scene));
}

namespace {
// What `undex check` says once the particles are built: per body, the first step and the run time
// it extrapolates to.
template <class Lattice>
int checkBuilt(const Scene& scene, const Lattice& lat) {
  std::vector<long> per_body(scene.bodies.size(), 0);
  for (int b : lat.body) ++per_body[b];
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    fmt::print("  body '{}' ({}): {} particles\n", scene.bodies[b].name,
               scene.materials[scene.bodies[b].material].name, per_body[b]);
  auto sim = makeSimulation(scene, lat);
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
  fmt::print("solver memory after one step: {}; pair loop {}; solid stress {}\n",
             humanBytes(double(sim.memoryBytes())), pairLoopName(scene.numerics),
             solidStressName(scene.numerics));
  return 0;
}
}  // namespace

namespace {

// --- signals ----------------------------------------------------------------------------------
// SIGINT/SIGTERM only set a flag; the loop finishes the step in progress, writes a checkpoint and
// exits. SA_RESETHAND: a second signal kills at once (the atomic writes keep the previous
// checkpoint whole even then).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onStopSignal(int signo) {
  g_signal = signo;
}
class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// --- driver state -----------------------------------------------------------------------------
// Everything besides the solver that a resumed run needs to write the same files as an
// uninterrupted one.
template <int Dim>
struct DriverState {
  std::vector<ProbeTrack<Dim>> probes;
  std::string energy_csv;
  long next_output = 1;  // index of the next output time (interval multiples)
  long next_probe = 1;   // with output.probe_interval: index of the next probe sample time
  long frame_index = 0;
  EnergyGuard energy;                // initial total energy and the drift's scale
  double next_checkpoint_sim = 0.0;  // simulated time of the next every_sim checkpoint
};

template <int Dim>
std::vector<ProbeTrack<Dim>> makeProbes(const Scene& scene, const Simulation<Dim>& sim) {
  std::vector<ProbeTrack<Dim>> probes;
  for (const Probe& p : scene.probes) {
    const Vec<Dim> point = p.position_m.head<Dim>();  // z = 0 in the plane scenes
    ProbeTrack<Dim> t{p.name, p.quantity, point, -1, 0, {}, {}};
    if (p.quantity == "displacement") {
      // From x0, which a checkpoint keeps: a resumed run finds the same particle.
      const auto& P = sim.particles();
      double best = INFINITY;
      for (std::size_t i = 0; i < P.n_real; ++i) {
        const double d = (P.x0[i] - point).norm();
        if (d < best) best = d, t.particle_id = P.id[i];
      }
      const auto& comm = sim.communicator();
      if (comm.distributed()) {  // the nearest over all ranks; a tie goes to the lower id
        const double mine[2] = {best, double(t.particle_id)};
        const std::vector<double> all = comm.allGather(mine, 2);
        for (std::size_t r = 0; r < all.size(); r += 2)
          if (all[r] < best || (all[r] == best && all[r + 1] < t.particle_id))
            best = all[r], t.particle_id = int(all[r + 1]);
      }
    }
    probes.push_back(t);
  }
  return probes;
}

// The damage metrics of each geometry: K, N, H in the plane and r–z, the shells' dish, areas and
// tear extents in 3D.
template <int Dim>
using DamageOf = std::conditional_t<Dim == 2, analysis::DamageTracker, analysis::DamageTracker3d>;

template <int Dim>
void storeDriver(const DriverState<Dim>& d, const DamageOf<Dim>& damage, io::Checkpoint& c) {
  for (const auto& [name, values] : damage.state()) c.series["damage." + name] = values;
  c.integers["next_output"] = d.next_output;
  c.integers["next_probe"] = d.next_probe;
  c.integers["frame_index"] = d.frame_index;
  c.integers["probe_count"] = static_cast<std::int64_t>(d.probes.size());
  c.reals["E0"] = d.energy.initialTotal();
  c.reals["energy_scale"] = d.energy.scale();
  c.reals["next_checkpoint_sim"] = d.next_checkpoint_sim;
  c.texts["energy.csv"] = d.energy_csv;
  for (std::size_t k = 0; k < d.probes.size(); ++k) {
    c.series["probe" + std::to_string(k) + ".t_s"] = d.probes[k].t_s;
    c.series["probe" + std::to_string(k) + ".value"] = d.probes[k].value;
  }
}

template <int Dim>
void loadDriver(const io::Checkpoint& c, const fs::path& path, double time, double probe_interval,
                DriverState<Dim>& d, DamageOf<Dim>& damage) {
  auto need = [&](const auto& map, const std::string& key) -> const auto& {
    const auto it = map.find(key);
    if (it == map.end())
      throw InputError(path.string(), 0, "driver/" + key, "missing from the checkpoint");
    return it->second;
  };
  if (need(c.integers, "probe_count") != static_cast<std::int64_t>(d.probes.size()))
    throw InputError(path.string(), 0, "driver/probe_count", "does not match the case's probes");
  d.next_output = static_cast<long>(need(c.integers, "next_output"));
  // Newer than the first format-2 checkpoints; only used with output.probe_interval.
  if (const auto np = c.integers.find("next_probe"); np != c.integers.end())
    d.next_probe = static_cast<long>(np->second);
  else if (probe_interval > 0.0)
    d.next_probe = static_cast<long>(std::floor(time / probe_interval + 1e-9)) + 1;
  d.frame_index = static_cast<long>(need(c.integers, "frame_index"));
  // energy_scale is newer than format 2's first checkpoints: without it, |E0| (the old scale).
  const double E0 = need(c.reals, "E0");
  const auto scale = c.reals.find("energy_scale");
  d.energy = EnergyGuard::restored(E0, scale != c.reals.end() ? scale->second : std::abs(E0));
  d.next_checkpoint_sim = need(c.reals, "next_checkpoint_sim");
  d.energy_csv = need(c.texts, "energy.csv");
  for (std::size_t k = 0; k < d.probes.size(); ++k) {
    d.probes[k].t_s = need(c.series, "probe" + std::to_string(k) + ".t_s");
    d.probes[k].value = need(c.series, "probe" + std::to_string(k) + ".value");
  }
  std::map<std::string, std::vector<double>> damage_state;
  for (const auto& [name, values] : c.series)
    if (name.rfind("damage.", 0) == 0) damage_state[name.substr(7)] = values;
  try {
    damage.restore(damage_state);
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string(), 0, "driver/series/damage", e.what());
  }
}

template <int Dim>
void writeSeriesCsv(const fs::path& out, const DriverState<Dim>& d) {
  io::writeTextAtomically(out / "energy.csv", d.energy_csv);
  if (d.probes.empty()) return;
  std::string csv = "probe,quantity,time_s,value_SI\n";
  for (const auto& t : d.probes)
    for (std::size_t k = 0; k < t.t_s.size(); ++k)
      csv += fmt::format("{},{},{:.9e},{:.9e}\n", t.name, t.quantity, t.t_s[k], t.value[k]);
  io::writeTextAtomically(out / "probes.csv", csv);
}

// Where the run is and what was last saved, for the messages when it stops.
struct Progress {
  fs::path out;
  bool have_checkpoint = false;
  double checkpoint_time = 0.0;
  long checkpoint_step = 0;
  std::string lastGood() const {
    if (!have_checkpoint) return "no checkpoint was written yet";
    return fmt::format("the last good checkpoint is {} (t = {:.6g} s, step {})",
                       (out / "checkpoint.h5").string(), checkpoint_time, checkpoint_step);
  }
  std::string resumeHint() const {
    return have_checkpoint ? "resume with: undex run --resume " + out.string()
                           : "start again with: undex run <case> --overwrite";
  }
};

// A checkpoint of the run's identity (case, settings) and this process's solver state.
template <int Dim>
io::Checkpoint checkpointOf(const Scene& scene, const RunOptions& options,
                            const Simulation<Dim>& sim) {
  io::Checkpoint c;
  c.case_file = scene.source_file;
  c.case_text = scene.source_text;
  c.case_hash = io::caseHash(c.case_text);
  c.resolution_factor = options.resolution_factor;
  c.threads = omp_get_max_threads();
  io::captureState(sim, c);
  return c;
}

template <int Dim>
void markSaved(Progress& progress, const Simulation<Dim>& sim) {
  progress.have_checkpoint = true;
  progress.checkpoint_time = sim.time();
  progress.checkpoint_step = sim.stepCount();
}

// Writes checkpoint.h5 and the CSV series (all atomically). Failures become OutputError.
template <int Dim>
void saveCheckpoint(const Scene& scene, const RunOptions& options, const Simulation<Dim>& sim,
                    const DriverState<Dim>& d, const DamageOf<Dim>& damage, Progress& progress) {
  io::Checkpoint c = checkpointOf(scene, options, sim);
  storeDriver(d, damage, c);
  try {
    io::writeCheckpoint(progress.out / "checkpoint.h5", c);
    writeSeriesCsv(progress.out, d);
  } catch (const std::exception& e) {
    throw OutputError(e.what());
  }
  markSaved(progress, sim);
}

// Under MPI: every rank writes its particles to
//   <out>/checkpoint_ranks/step_SSSSSSSSS/rank_RRRR.h5 (the checkpoint format, driver state empty),
// then rank 0 writes checkpoint.h5 with the clock, the driver state and the index of those files
// (integers mpi.ranks and mpi.step, series mpi.counts), without particles, and removes the older
// step folders. Every file is written atomically and the index names the new folder only once
// all of it is complete, so a failure at any point leaves the previous checkpoint whole. The index
// also keeps the ranks' regions (series mpi.regions): a resume on as many ranks continues with
// them, bit for bit.
template <int Dim>
void saveCheckpointDistributed(const Scene& scene, const RunOptions& options, Simulation<Dim>& sim,
                               const DriverState<Dim>& d, DamageOf<Dim>& damage,
                               Progress& progress) {
  const auto& comm = sim.communicator();
  // The shell particles' peak pressures so far, from every rank (rank 0 saves them; a maximum
  // taken early changes nothing later).
  if constexpr (Dim == 2) comm.maxInPlace(damage.peakPressures());
  const fs::path folder = progress.out / "checkpoint_ranks";
  const std::string step_dir = fmt::format("step_{:09d}", sim.stepCount());
  allOrNone(comm, [&] {
    const io::Checkpoint c = checkpointOf(scene, options, sim);
    try {
      fs::create_directories(folder / step_dir);
      io::writeCheckpoint(folder / step_dir / fmt::format("rank_{:04d}.h5", comm.rank()), c);
    } catch (const std::exception& e) {
      throw OutputError(e.what());
    }
  });
  const std::vector<long> counts = comm.allGather(long(sim.particles().n_real));
  allOrNone(comm, [&] {
    if (comm.rank() != 0) return;
    io::Checkpoint c = checkpointOf(scene, options, sim);
    if constexpr (Dim == 2)
      c.particles = {};
    else
      c.particles3d = {};
    storeDriver(d, damage, c);
    c.integers["mpi.ranks"] = comm.size();
    c.integers["mpi.step"] = sim.stepCount();
    c.series["mpi.counts"] = std::vector<double>(counts.begin(), counts.end());
    c.series["mpi.regions"] = sim.regions();
    try {
      io::writeCheckpoint(progress.out / "checkpoint.h5", c);
      writeSeriesCsv(progress.out, d);
      for (const auto& entry : fs::directory_iterator(folder))
        if (entry.path().filename() != step_dir) fs::remove_all(entry.path());
    } catch (const std::exception& e) {
      throw OutputError(e.what());
    }
  });
  markSaved(progress, sim);
}

// The particles of a checkpoint into `sim` (every rank; collective under MPI): a one-process
// checkpoint's particles, each rank an equal slice of them; an MPI checkpoint's rank files
// (saveCheckpointDistributed), rank r of M reading the files r, r + M, ...; on as many ranks as
// wrote it each rank reads its own file and takes back the regions it was written with; on another
// number of ranks the regions are cut afresh. Either way every particle's state continues bit for
// bit (the decomposition does not change a particle's pair order; README).
template <int Dim>
void restoreParticles(const io::Checkpoint& c, const fs::path& path, Simulation<Dim>& sim,
                      std::size_t scene_count) {
  const auto& comm = sim.communicator();
  const auto ranks = c.integers.find("mpi.ranks");
  if (ranks == c.integers.end() && !comm.distributed()) {
    io::restoreState(c, path, sim);
    return;
  }
  Particles<Dim> mine;
  // Particles [first, first + count) of `from` after those already in `mine`, field by field
  // (both sets list their fields in the same order).
  auto append = [&](const Particles<Dim>& from, std::size_t first, std::size_t count) {
    const std::size_t at = mine.n_real;
    mine.resize(at + count);
    std::vector<const void*> sources;
    from.forEachField([&](const auto& b, const FieldInfo&) { sources.push_back(&b); });
    std::size_t field = 0;
    mine.forEachField([&](auto& a, const FieldInfo&) {
      using A = std::decay_t<decltype(a)>;
      const A& b = *static_cast<const A*>(sources[field++]);
      std::copy(b.begin() + long(first), b.begin() + long(first + count), a.begin() + long(at));
    });
    mine.n_real = at + count;
  };
  typename Simulation<Dim>::ClockState clock{c.clock.time, c.clock.dt, c.clock.step,
                                             c.clock.have_rates};
  if (ranks == c.integers.end()) {  // a one-process checkpoint: an equal slice each
    if (c.dimension != Dim)
      throw InputError(path.string(), 0, "particles/dimension", "another dimension than the case");
    const Particles<Dim>& all = [&]() -> const Particles<Dim>& {
      if constexpr (Dim == 2)
        return c.particles;
      else
        return c.particles3d;
    }();
    const std::size_t n = all.n_real, r = std::size_t(comm.rank()), m = std::size_t(comm.size());
    append(all, n * r / m, n * (r + 1) / m - n * r / m);
  } else {
    const long written_by = ranks->second;
    const auto step = c.integers.find("mpi.step");
    if (step == c.integers.end())
      throw InputError(path.string(), 0, "driver/integers/mpi.step", "missing from the checkpoint");
    const fs::path folder =
        path.parent_path() / "checkpoint_ranks" / fmt::format("step_{:09d}", step->second);
    for (long r = comm.rank(); r < written_by; r += comm.size()) {
      const fs::path file = folder / fmt::format("rank_{:04d}.h5", r);
      const io::Checkpoint part = io::readCheckpoint(file);
      if (part.dimension != Dim)
        throw InputError(file.string(), 0, "particles/dimension",
                         "another dimension than the case");
      if constexpr (Dim == 2)
        append(part.particles, 0, part.particles.n_real);
      else
        append(part.particles3d, 0, part.particles3d.n_real);
    }
  }
  long total = 0;
  for (long k : comm.allGather(long(mine.n_real))) total += k;
  if (std::size_t(total) != scene_count)
    throw InputError(path.string(), 0, "particles/n_real",
                     fmt::format("holds {} particles but the case builds {} (another resolution "
                                 "or case?)",
                                 total, scene_count));
  const int nmat = static_cast<int>(sim.materials().size());
  for (std::size_t i = 0; i < mine.n_real; ++i)
    if (mine.mat[i] < 0 || mine.mat[i] >= nmat)
      throw InputError(path.string(), 0, "particles/mat", "material index out of range");
  sim.mutableParticles() = std::move(mine);
  sim.restoreClock(clock);
  const auto regions = c.series.find("mpi.regions");
  if (ranks != c.integers.end() && ranks->second == comm.size() && regions != c.series.end()) {
    try {
      sim.restoreRegions(regions->second);
    } catch (const std::invalid_argument& e) {
      throw InputError(path.string(), 0, "driver/series/mpi.regions", e.what());
    }
  } else {
    sim.rebalanceNow();
  }
}

// After the time loop: the CSV series, the damage figures, the probe plots and the montages
// (rank 0 under MPI). Returns `code`, or 4 when the series cannot be written.
template <int Dim>
int writeFinalOutputs(const Scene& scene, const fs::path& out, DriverState<Dim>& st,
                      const DamageOf<Dim>& damage, bool frames,
                      const render::RenderSettings& render_settings, int code,
                      const Progress& progress) {
  constexpr bool kPlane = Dim == 2;
  const std::vector<ProbeTrack<Dim>>& probes = st.probes;
  try {
    writeSeriesCsv(out, st);
    writeDamageOutputs(out, scene, damage, frames);
  } catch (const std::exception& e) {
    fmt::print(stderr, "undex: cannot write the CSV series: {}\nundex: {}\n", e.what(),
               progress.lastGood());
    return 4;
  }

  // Probe plots.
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
        if (t.quantity != q) continue;  // (3D: no empirical reference yet)
        render::PlotSeries s{t.name, {}, {}};
        for (std::size_t k = 0; k < t.t_s.size(); ++k) {
          if (!std::isfinite(t.value[k])) continue;
          s.x.push_back(t.t_s[k] * 1e6);
          s.y.push_back(pressure ? t.value[k] * 1e-6 : t.value[k] / scene.charge_radius_m);
        }
        if (s.x.size() < 2) continue;
        plot.addSeries(s);
        if constexpr (kPlane)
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

// The time loop and the outputs, for a fresh run (`resume` null) or from a checkpoint.
// Plane strain and r–z (Dim 2) have damage metrics; 3D (Dim 3) records the series, frames of the
// cut plane and of the structure, probes and energy (README, 3D). Both checkpoint and resume.
template <int Dim>
int execute(const Scene& scene, const RunOptions& options, const fs::path& out,
            Simulation<Dim>& sim, const DomainBox<Dim>& domain, const io::Checkpoint* resume) {
  constexpr bool kPlane = Dim == 2;
  // MPI (README, "Running on several processes"): every rank writes its piece of each output,
  // rank 0 the .pvtp, the .pvd, the frames (from every rank's particles, gathered), the damage
  // metrics, the CSV series and the messages.
  const parallel::Communicator& comm = sim.communicator();
  const bool distributed = comm.distributed(), root = comm.rank() == 0;
  const render::VtpCompression compression =
      scene.outputs.vtp_compression == Outputs::Compression::LZ4 ? render::VtpCompression::LZ4
                                                                 : render::VtpCompression::ZLib;
  render::VtpSeriesWriter series(out, {.mirror_full_model = scene.outputs.mirror_full_model,
                                       .resume = resume != nullptr,
                                       .compression = compression});
  // r–z with output.revolve_sectors: a second series of the scene revolved into 3D,
  // <out>/revolved/particles.pvd and revolved/vtp/particles_NNNNN.vtp (README, ParaView).
  std::optional<render::VtpSeriesWriter> revolved;
  if (scene.outputs.vtp && scene.outputs.revolve_sectors > 0)
    revolved.emplace(
        out / "revolved",
        render::VtpSeriesWriter::Options{
            .mirror_full_model = false, .resume = resume != nullptr, .compression = compression});
  const auto names = bodyNames(scene);
  DriverState<Dim> st;
  st.probes = makeProbes(scene, sim);
  // K, N, H (README "Damage metrics"): plane strain and r–z.
  DamageOf<Dim> damage(scene, sim.gathered(/*to_all=*/true));  // every rank follows its peaks
  Progress progress{out};
  const CheckpointSettings& ck = scene.checkpoint;
  const char* energy_unit = scene.numerics.geometry == GeometryKind::PlaneStrain ? "J/m" : "J";
  if (resume) {
    loadDriver(*resume, out / "checkpoint.h5", sim.time(), scene.outputs.probe_interval_s, st,
               damage);
    // Outputs written after the checkpoint (before the interruption) are written again.
    series.dropEntriesAfter(sim.time(), root);
    if (revolved) revolved->dropEntriesAfter(sim.time(), root);
    markSaved(progress, sim);
  } else {
    // Plane strain: J per metre of depth; r–z (the rings' energy) and 3D: J.
    st.energy_csv = scene.numerics.geometry == GeometryKind::PlaneStrain
                        ? "time_s,step,kinetic_J_per_m,internal_J_per_m,total_J_per_m\n"
                        : "time_s,step,kinetic_J,internal_J,total_J\n";
    st.energy = EnergyGuard(sim.energy(),
                            energyScaleFloor(sim.particles(), sim.materials(), sim.reduction()));
    st.next_checkpoint_sim = ck.every_sim_s > 0.0 ? ck.every_sim_s : INFINITY;
  }
  std::vector<ProbeTrack<Dim>>& probes = st.probes;
  std::string& energy_csv = st.energy_csv;

  const bool frames = options.frames && scene.outputs.frames;
  const render::RenderSettings render_settings = renderSettingsFor(scene);
  std::size_t frame_index = static_cast<std::size_t>(st.frame_index);
  auto observe = [&]() {
    if (!distributed) {
      const ParticleView view = sim.view(scene.name, names);
      if (scene.outputs.vtp || frames) {
        // One VTK pipeline per output: the view becomes vtkPolyData once, for the file and frames.
        auto poly =
            render::toPolyData(view, false, render::ViewData::Borrow);  // used in this block only
        if (scene.outputs.vtp) series.write(poly);
        if (revolved)  // particles within dx/2 of the axis: one copy
          revolved->write(render::revolveAboutAxis(poly, scene.outputs.revolve_sectors,
                                                   0.5 * scene.numerics.dx_m));
        if (frames) render::renderFrame(poly, frame_index, out / "frames", render_settings);
        ++frame_index;
      }
      damage.observe(sim.time(), sim.particles());
    } else {
      if (scene.outputs.vtp) {  // each rank its piece, then rank 0 the .pvtp and the .pvd
        const ParticleView piece_view = sim.view(scene.name, names, Simulation<Dim>::Scope::Local);
        auto piece = render::toPolyData(piece_view, false, render::ViewData::Borrow);
        vtkSmartPointer<vtkPolyData> revolved_piece;
        allOrNone(comm, [&] {
          series.writePiece(piece, comm.rank());
          if (revolved) {
            revolved_piece = render::revolveAboutAxis(piece, scene.outputs.revolve_sectors,
                                                      0.5 * scene.numerics.dx_m);
            revolved->writePiece(revolved_piece, comm.rank());
          }
        });
        allOrNone(comm, [&] {
          series.commitPieces(piece, comm.size(), sim.time(), root);
          if (revolved) revolved->commitPieces(revolved_piece, comm.size(), sim.time(), root);
        });
      }
      // Every rank's particles on rank 0: the frames and the damage metrics.
      const ParticleView all = sim.view(scene.name, names, Simulation<Dim>::Scope::Gathered);
      if constexpr (kPlane) comm.maxInPlace(damage.peakPressures());
      allOrNone(comm, [&] {
        if (!root) return;
        if (frames)
          render::renderFrame(render::toPolyData(all, false, render::ViewData::Borrow), frame_index,
                              out / "frames", render_settings);
        damage.observe(sim.time(), sim.lastGathered());
      });
      if (scene.outputs.vtp || frames) ++frame_index;
    }
    const EnergyBudget e = sim.energy();
    energy_csv += fmt::format("{:.9e},{},{:.9e},{:.9e},{:.9e}\n", sim.time(), sim.stepCount(),
                              e.kinetic_J, e.internal_J, e.total());
    // An unstable run can stay finite: its energy tells (numerics.energy_drift_limit).
    st.energy.observe(e);
    const double drift = st.energy.drift(e);
    if (!(std::abs(drift) <= scene.numerics.energy_drift_limit))
      throw SolverError(fmt::format(
          "total energy drifted by {:.3g} of its scale {:.4g} {} (README, energy guard) at step "
          "{}, t = {:.6g} s (limit {:.3g}, numerics.energy_drift_limit): the run is unstable; "
          "reduce numerics.cfl or dx",
          drift, st.energy.scale(), energy_unit, sim.stepCount(), sim.time(),
          scene.numerics.energy_drift_limit));
  };
  // Output failures (disk full, unwritable folder) stop the run as OutputError.
  auto observeOrFail = [&]() {
    try {
      observe();
    } catch (const SolverError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw OutputError(e.what());
    }
  };
  // Probes: one samplePressure or one tracked particle each; after every step by default.
  auto sampleProbes = [&]() {
    for (ProbeTrack<Dim>& t : probes) {
      t.t_s.push_back(sim.time());
      t.value.push_back(t.quantity == "pressure" ? sim.samplePressure(t.point)
                                                 : trackedDisplacementAll(t, sim));
    }
  };
  const double probe_interval = scene.outputs.probe_interval_s;
  auto probesDue = [&]() {
    return probe_interval <= 0.0 || sim.time() >= st.next_probe * probe_interval * (1 - 1e-9) ||
           sim.time() >= scene.numerics.end_time_s;
  };
  auto checkpoint = [&]() {
    st.frame_index = static_cast<long>(frame_index);
    sim.releaseScratch();  // the file is built in memory (~350 B/particle): make room first
    if (distributed)
      saveCheckpointDistributed(scene, options, sim, st, damage, progress);
    else
      saveCheckpoint(scene, options, sim, st, damage, progress);
  };

  const double t_end = scene.numerics.end_time_s, interval = scene.outputs.interval_s;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0, last_checkpoint = wall0;
  const double t_start = sim.time();
  const long step_start = sim.stepCount();
  int code = 0;
  long n_total = 0;  // particles over all ranks
  for (long n : comm.allGather(long(sim.particles().n_real))) n_total += n;
  StopSignals stop_signals;
  try {
    if (!resume) {
      sampleProbes();
      observeOrFail();
    }
    while (sim.time() < t_end * (1 - 1e-12) && sim.stepCount() < scene.numerics.max_steps) {
      sim.step();
      damage.afterStep(sim.particles());  // peak pressures for the σ_A/σ_B partition
      allOrNone(comm, [&] { checkInsideDomain(sim, domain); });
      if (probesDue()) {
        sampleProbes();
        if (probe_interval > 0.0)
          st.next_probe = static_cast<long>(std::floor(sim.time() / probe_interval + 1e-9)) + 1;
      }
      if (sim.time() >= st.next_output * interval * (1 - 1e-9) || sim.time() >= t_end) {
        observeOrFail();
        st.next_output = static_cast<long>(std::floor(sim.time() / interval + 1e-9)) + 1;
      }
      const auto now = std::chrono::steady_clock::now();
      // Under MPI the launcher forwards the signal to every rank, not necessarily within one step.
      const int signo = distributed ? static_cast<int>(comm.max(double(g_signal))) : int(g_signal);
      if (signo != 0) {
        checkpoint();
        if (root)
          fmt::print(stderr,
                     "undex: stopped by {} at t = {:.6g} s (step {}); checkpoint written to {}\n"
                     "undex: continue with: {}undex run --resume {}\n",
                     signo == SIGINT ? "SIGINT" : "SIGTERM", sim.time(), sim.stepCount(),
                     (out / "checkpoint.h5").string(), distributed ? "mpirun -np N " : "",
                     out.string());
        return 128 + signo;
      }
      bool wall_due =
          ck.every_wall_s > 0.0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= ck.every_wall_s;
      if (distributed) wall_due = comm.max(wall_due ? 1.0 : 0.0) > 0.0;  // the ranks' clocks differ
      const bool sim_due = sim.time() >= st.next_checkpoint_sim * (1 - 1e-9);
      if (sim_due)
        st.next_checkpoint_sim =
            (std::floor(sim.time() / ck.every_sim_s + 1e-9) + 1) * ck.every_sim_s;
      if (wall_due || sim_due) {
        checkpoint();
        last_checkpoint = std::chrono::steady_clock::now();
      }
      if (root && std::chrono::duration<double>(now - last_print).count() > 2.0) {
        last_print = now;
        const double wall = std::chrono::duration<double>(now - wall0).count();
        const double rate = double(n_total) * double(sim.stepCount() - step_start) / wall;
        const double eta = wall * (t_end - sim.time()) / std::max(sim.time() - t_start, 1e-30);
        fmt::print(
            "  t = {:8.2f} us  step {:7d}  dt = {:.3e} s  {:.3g} particle-steps/s  "
            "ETA {}\n",
            sim.time() * 1e6, sim.stepCount(), sim.dt(), rate, fmtDuration(eta));
        std::fflush(stdout);
      }
    }
  } catch (const SolverError& e) {
    // Dump the neighbourhood of the particle the blow-up is blamed on, then keep what was written.
    // Under MPI every rank that holds particles dumps its own worst one
    // (blowup_neighbourhood_rank<R>.csv); rank 0 says so.
    const bool dumps = !distributed || sim.particles().n_real > 0;
    const std::size_t i = dumps ? offendingParticle(sim, domain) : 0;
    const fs::path dump =
        out / (distributed ? fmt::format("blowup_neighbourhood_rank{}.csv", comm.rank())
                           : std::string("blowup_neighbourhood.csv"));
    std::string dumped = "written to " + dump.string();
    if (dumps) {
      try {
        io::writeTextAtomically(dump, neighbourhoodCsv(sim, i, 4.0 * sim.particles().h[i]));
      } catch (const std::exception& w) {
        dumped = std::string("could not be written: ") + w.what();
      }
    }
    if (!distributed)
      fmt::print(stderr,
                 "undex: run stopped: {}\nundex: the neighbourhood (4h) of particle {} is {}\n"
                 "undex: the output up to t = {:.4g} s is kept in {}; {}\n",
                 e.what(), sim.particles().id[i], dumped, sim.time(), out.string(),
                 progress.lastGood());
    else if (dumps)
      fmt::print(stderr,
                 "undex [rank {}]: run stopped: {}\nundex [rank {}]: the neighbourhood (4h) of "
                 "its particle {} is {}\n",
                 comm.rank(), e.what(), comm.rank(), sim.particles().id[i], dumped);
    if (distributed && root)
      fmt::print(stderr, "undex: the output up to t = {:.4g} s is kept in {}; {}\n", sim.time(),
                 out.string(), progress.lastGood());
    code = 3;
  } catch (const OutputError& e) {
    if (root || std::string(e.what()).find("another rank") == std::string::npos)
      fmt::print(stderr,
                 "undex: cannot write output, run stopped at t = {:.6g} s (step {}): {}\n"
                 "undex: {}; free some space (or fix the folder) and {}\n",
                 sim.time(), sim.stepCount(), e.what(), progress.lastGood(), progress.resumeHint());
    return 4;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const EnergyBudget E1 = sim.energy();
  if (root)
    fmt::print(
        "undex: {} steps to t = {:.4g} s in {:.1f} s wall ({:.3g} particle-steps/s); energy "
        "drift {:.3e}\n",
        sim.stepCount(), sim.time(), wall,
        double(n_total) * double(sim.stepCount() - step_start) / std::max(wall, 1e-9),
        st.energy.drift(E1));
  if (distributed && root)
    fmt::print("undex: {} ranks; {} rebalances, {} halo copies on rank 0 at the last step\n",
               comm.size(), sim.rebalanceCount(), sim.haloCount());
  // What only rank 0 writes (the series, damage figures, plots, montages); its exit code is
  // every rank's.
  int final_code = code;
  if (root)
    final_code = writeFinalOutputs(scene, out, st, damage, frames, render_settings, code, progress);
  if (distributed) final_code = static_cast<int>(comm.max(double(final_code)));
  return final_code;
}

}  // namespace

namespace {
template <class Lattice>
int startRun(const Scene& scene, const RunOptions& options, const fs::path& out,
             const Lattice& lat);
}  // namespace

int runCase(const Scene& scene, const RunOptions& options) {
  // Under MPI rank 0 checks (and later replaces) the output folder and tells the others where it
  // is; an error there stops every rank.
  const auto comm = parallel::Communicator::world();
  std::vector<char> folder;
  allOrNone(comm, [&] {
    if (comm.rank() != 0) return;
    const std::string dir =
        io::checkNewRunFolder(options.output_root, scene.name, options.overwrite).string();
    folder.assign(dir.begin(), dir.end());
  });
  comm.broadcast(folder);
  const fs::path out(std::string(folder.begin(), folder.end()));
  checkParticleBudget(scene, options.force);
  if (scene.numerics.threads > 0) omp_set_num_threads(scene.numerics.threads);
  if (scene.numerics.geometry == GeometryKind::ThreeD)
    return startRun(scene, options, out, buildParticles3d(scene));
  return startRun(scene, options, out, buildParticles(scene));
}

namespace {
template <class Lattice>
int startRun(const Scene& scene, const RunOptions& options, const fs::path& out,
             const Lattice& lat) {
  const auto comm = parallel::Communicator::world();
  allOrNone(comm, [&] {
    if (comm.rank() != 0) return;
    io::replaceRunFolder(out, options.overwrite);
    render::writeTextAtomically(out / "case.toml", scene.source_text);
    writeRunInfo(out, scene, options.resolution_factor, lat.size());
    fmt::print(
        "undex: case '{}', {} particles, dx = {:.4g} m, end time {:.4g} s, {} threads{}, pair "
        "loop {}, solid stress {}, output {}\n",
        scene.name, lat.size(), scene.numerics.dx_m, scene.numerics.end_time_s,
        omp_get_max_threads(),
        comm.distributed() ? fmt::format(" on each of {} ranks", comm.size()) : std::string(),
        pairLoopName(scene.numerics), solidStressName(scene.numerics), out.string());
  });
  auto sim = makeSimulation(scene, lat, comm);
  return execute(scene, options, out, sim, domainBox(scene.domain, lat.position_m), nullptr);
}
}  // namespace

int renderRun(const fs::path& run_dir) {
  // The run's own case file gives the frames' regions, ranges, size and title: the defaults
  // frame the paper's hull, not whatever scene this folder holds.
  const fs::path case_file = run_dir / "case.toml";
  if (!fs::is_regular_file(case_file))
    throw InputError(case_file.string(), 0, "",
                     "not found: is this the output folder of an undex run?");
  const Scene scene = loadCase(case_file.string());
  const auto r = render::renderSeries(run_dir, renderSettingsFor(scene));
  fmt::print("undex: {} frames, {} montages in {}\n", r.frames.size(), r.montages.size(),
             (run_dir / "frames").string());
  return 0;
}

namespace {
template <class Lattice>
int resumeBuilt(const Scene& scene, const RunOptions& opts, const fs::path& out,
                const io::Checkpoint& c, const fs::path& path, const Lattice& lat) {
  const auto comm = parallel::Communicator::world();
  auto sim = makeSimulation(scene, lat, comm);
  restoreParticles(c, path, sim, lat.size());
  if (comm.rank() == 0)
    fmt::print(
        "undex: resuming case '{}' at t = {:.6g} s (step {}), {} particles, {} threads{}, in {}\n",
        scene.name, sim.time(), sim.stepCount(), lat.size(), omp_get_max_threads(),
        comm.distributed() ? fmt::format(" on each of {} ranks", comm.size()) : std::string(),
        out.string());
  return execute(scene, opts, out, sim, domainBox(scene.domain, lat.position_m), &c);
}
}  // namespace

int resumeCase(const std::string& case_path, const RunOptions& options) {
  const fs::path out = options.resume_dir;
  const fs::path path = out / "checkpoint.h5";
  const io::Checkpoint c = io::readCheckpoint(path);
  if (!case_path.empty()) io::requireSameCase(c, path, case_path, loadCase(case_path).source_text);
  if (options.resolution_factor != 1.0 && options.resolution_factor != c.resolution_factor)
    throw InputError(path.string(), 0, "run/resolution_factor",
                     fmt::format("the run used --resolution {}; resume it without --resolution "
                                 "(or with the same value), not {}",
                                 c.resolution_factor, options.resolution_factor));
  Scene scene = parseCase(c.case_text, c.case_file);
  scene.numerics.dx_m *= c.resolution_factor;
  const auto comm = parallel::Communicator::world();
  if (comm.rank() == 0 && options.threads > 0 && options.threads != c.threads)
    fmt::print(
        "undex: note: the run used {} threads, this continues with {}: the results may not be "
        "bit-identical to an uninterrupted run (README, Determinism)\n",
        c.threads, options.threads);
  const auto written_by = c.integers.find("mpi.ranks");
  const long ranks_before = written_by == c.integers.end() ? 1 : long(written_by->second);
  if (comm.rank() == 0 && ranks_before != comm.size())
    fmt::print(
        "undex: note: the run used {} process(es), this continues on {}: the same particles in "
        "another decomposition; their states continue bit for bit, sums such as the energy "
        "may differ in the last bits (README, Running on several processes)\n",
        ranks_before, comm.size());
  omp_set_num_threads(options.threads > 0 ? options.threads : c.threads);
  RunOptions opts = options;
  opts.resolution_factor = c.resolution_factor;
  if (scene.numerics.geometry == GeometryKind::ThreeD)
    return resumeBuilt(scene, opts, out, c, path, buildParticles3d(scene));
  return resumeBuilt(scene, opts, out, c, path, buildParticles(scene));
}

}  // namespace undex::app
