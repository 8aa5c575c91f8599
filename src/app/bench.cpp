// `undex bench`, see bench.hpp. The case's water is scaled by its `within` trim radius (dx stays,
// so the shell keeps its particles across); each size runs `steps` steps from t = 0 for every
// thread count, once with every pair evaluated (the kernel's full cost) and once with quiescent
// cell pairs skipped (the default: what a run of the scene costs in its first steps).
#include "app/bench.hpp"

#include <malloc.h>
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <vtkPolyData.h>

#include "case/case_file.hpp"
#include "core/error.hpp"
#include "geometry/lattice.hpp"
#include "parallel/communicator.hpp"
#include "render/atomic_file.hpp"
#include "render/poly_data.hpp"
#include "render/vtp_series_writer.hpp"
#include "sph/pair_batch.hpp"
#include "sph/scene_setup.hpp"
#include "sph/simulation.hpp"

namespace undex::app {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Resident set (VmRSS) or its peak (VmHWM) of this process [bytes], from /proc/self/status.
double procStatusBytes(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size())) * 1024.0;
  return NAN;
}
// Resets VmHWM to the current RSS (Linux ≥ 4.0, proc(5) clear_refs "5").
void resetPeakRss() {
  std::ofstream("/proc/self/clear_refs") << "5";
}

// Sets the trim radius of every body with a `within` disk to R; returns the estimated count.
long long scaleTrim(Scene& scene, double R) {
  for (Body& b : scene.bodies)
    for (Shape& s : b.within)
      if (s.kind == Shape::Kind::Disk) s.radius_m = R;
  return estimateParticleCount(scene).particles;
}

// Trim radius giving about `target` particles (bisection; the count grows with R).
double trimRadiusFor(Scene scene, long target) {
  double lo = 0.3, hi = 12.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (scaleTrim(scene, mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The case with the bench's shell form (BenchOptions::solid_gradient).
Scene withSolidGradient(Scene scene, const BenchOptions& options) {
  if (options.solid_gradient == "kernel") {
    scene.numerics.solid_gradient = SolidGradient::Kernel;
    scene.numerics.solid_kernel.reset();
  }
  return scene;
}

// The same scene as an axisymmetric one on the same particles: mirrored about x = 0 (the
// half models keep x < 0, r–z keeps r = x ≥ 0), the plane x = 0 becoming the axis. The particle
// set and its pairs are the mirror image, so the two geometries' costs compare like for like.
Scene asAxisymmetric(Scene scene) {
  auto flip = [](Vec3& p) { p.x() = -p.x(); };
  auto flipShape = [&](Shape& s) {
    flip(s.center_m);
    const double lo = -s.max_m.x(), hi = -s.min_m.x();
    s.min_m.x() = lo, s.max_m.x() = hi;
  };
  for (Body& b : scene.bodies) {
    for (auto* list : {&b.add, &b.subtract, &b.within})
      for (Shape& s : *list) flipShape(s);
    flip(b.initial_velocity_m_s);
  }
  flip(scene.detonation.point_m);
  for (Probe& p : scene.probes) flip(p.position_m);
  std::vector<SymmetryPlane> planes = {SymmetryPlane{0, 0.0, true}};
  for (const SymmetryPlane& pl : scene.numerics.symmetry)
    if (pl.axis != 0) planes.push_back(pl);
  scene.numerics.symmetry = planes;
  scene.numerics.geometry = GeometryKind::Axisymmetric;
  scene.numerics.solid_gradient = SolidGradient::Kernel;  // r–z has the kernel form only
  scene.numerics.solid_kernel.reset();
  scene.domain.given = false;
  return scene;
}

// The 3D bench scene: the scaled plane-strain case extruded over kSlabLayers particle layers
// along z, between the mirror planes z = 0 and z = kSlabLayers dx (a hull section of that
// length with symmetry at both ends: the paper's scene as a slab). The pair count per particle
// is the 3D one (about 37 at h/dx 1.3 against 10 in 2D); the scene's physics is the 2D scene's,
// which keeps the quiescent share comparable with the plane-strain rows.
constexpr int kSlabLayers = 10;
std::unique_ptr<Simulation<3>> makeSlab(const Scene& scene, parallel::Communicator comm = {}) {
  const InitialParticles<2> plane = initialParticles(buildParticles(scene));
  const double dx = scene.numerics.dx_m;
  InitialParticles<3> init;
  init.x.reserve(plane.x.size() * kSlabLayers);
  for (std::size_t i = 0; i < plane.x.size(); ++i)
    for (int k = 0; k < kSlabLayers; ++k) {
      init.x.push_back(Vec<3>(plane.x[i].x(), plane.x[i].y(), (k + 0.5) * dx));
      init.v.push_back(Vec<3>(plane.v[i].x(), plane.v[i].y(), 0.0));
      init.volume.push_back(plane.volume[i] * dx);
      init.mat.push_back(plane.mat[i]);
      init.body.push_back(plane.body[i]);
    }
  Numerics num = scene.numerics;
  num.symmetry.push_back(SymmetryPlane{2, 0.0, true});
  num.symmetry.push_back(SymmetryPlane{2, kSlabLayers * dx, false});
  const DetonationSetup<2> plane_det = detonationSetup<2>(scene.detonation);
  DetonationSetup<3> det;
  det.mode = plane_det.mode;
  det.point = Vec<3>(plane_det.point.x(), plane_det.point.y(), 0.0);
  det.burn_width_h = plane_det.burn_width_h;
  return std::make_unique<Simulation<3>>(scene.materials, num, init, det, comm);
}

// Machine floor: STREAM-like triad bandwidth [B/s] and a scalar multiply–add rate [flop/s].
double measureBandwidth() {
  const std::size_t n = std::size_t(1) << 24;  // 3 × 128 MiB: well beyond the caches
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
  double best = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 1.0000001 * c[i];
    best = std::max(best, 3.0 * 8.0 * double(n) / since(t0));
  }
  if (a[n / 2] < 0) fmt::print("");  // keep the loop
  return best;
}
// The same chains in the vector units (sph/pair_batch.hpp), the batched pair loop's floor.
double measureVectorFlops() {
  double s[32];
  for (int j = 0; j < 32; ++j) s[j] = 1.0 + j;
  const long n = 20'000'000;
  const auto t0 = Clock::now();
  batch::multiplyAddChains(s, n);
  const double rate = 64.0 * double(n) / since(t0);
  if (s[0] + s[31] < 0) fmt::print("");
  return rate;
}
double measureFlops() {
  // 8 independent multiply–add chains (what the scalar pair arithmetic can at best overlap).
  double s[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  const long n = 50'000'000;
  const auto t0 = Clock::now();
  for (long i = 0; i < n; ++i)
    for (double& x : s) x = x * 0.999999999 + 1e-9;
  const double rate = 2.0 * 8.0 * double(n) / since(t0);
  if (s[0] + s[7] < 0) fmt::print("");
  return rate;
}

struct Row {
  long target = 0;
  std::size_t particles = 0;
  int threads = 1;
  bool skip = true;
  std::string precision = "float64";
  std::string geometry = "plane_strain";
  std::string kernel = "scalar";
  double wall_s = 0, steps_per_s = 0, particle_steps_per_s = 0, pairs_per_s = 0;
  double pairs_per_particle = 0, bytes_per_particle = 0, output_s = 0;
  // Peak resident bytes per particle above the empty process, by stage: building the solver (the
  // lattice and the initial copy live then), stepping, and writing one .vtp frame.
  double bytes_setup = 0, bytes_steps = 0, bytes_output = 0;
  double bytes_arrays = 0;  // what the solver's arrays hold (capacities) after the steps
  StepTimings per_step;
  // The probe frame in each .vtp encoding: file bytes per particle and median write time.
  struct VtpCost {
    double bytes_per_particle = 0, ms_per_frame = 0;
  };
  VtpCost vtp_inline, vtp_appended;
};

// Writes `frame` in both encodings, alternating, `repeats` times each (first write of each
// untimed); file size per particle and median write time of each.
void measureVtpEncodings(vtkPolyData* frame, const fs::path& dir, std::size_t particles, Row& row) {
  constexpr int repeats = 5;
  fs::create_directories(dir);
  std::vector<double> ms[2];
  const render::VtpEncoding enc[2] = {render::VtpEncoding::InlineBinary,
                                      render::VtpEncoding::Appended};
  Row::VtpCost* cost[2] = {&row.vtp_inline, &row.vtp_appended};
  for (int rep = 0; rep <= repeats; ++rep)
    for (int e = 0; e < 2; ++e) {
      const fs::path file = dir / fmt::format("probe_{}.vtp", e);
      const auto t0 = Clock::now();
      render::writeVtp(frame, file, enc[e]);
      if (rep > 0) ms[e].push_back(1e3 * since(t0));
      cost[e]->bytes_per_particle = double(fs::file_size(file)) / double(particles);
    }
  for (int e = 0; e < 2; ++e) {
    std::sort(ms[e].begin(), ms[e].end());
    cost[e]->ms_per_frame = ms[e][ms[e].size() / 2];
  }
  fs::remove_all(dir);
}

// One bench configuration: build the scaled scene, time `options.steps` steps, write one frame,
// and account for the memory of each stage.
template <int Dim>
Row measure(const Scene& scaled, long target, int threads, const std::string& precision,
            const std::string& kernel, bool skip, const BenchOptions& options) {
  omp_set_num_threads(threads);
  Scene scene = scaled;
  scene.numerics.pair_kernel = kernel == "vector" ? PairKernel::Vector : PairKernel::Scalar;
  scene.numerics.skip_quiescent = skip;
  scene.numerics.pair_precision =
      precision == "float32" ? PairPrecision::Float32 : PairPrecision::Float64;
  // Give the previous run's freed heap back first, or this run would reuse it unseen.
  malloc_trim(0);
  const double rss0 = procStatusBytes("VmRSS:");
  resetPeakRss();
  std::unique_ptr<Simulation<Dim>> sim;
  // The lattice lives only while the solver is built.
  if constexpr (Dim == 3)
    sim = makeSlab(scene);
  else
    sim = std::make_unique<Simulation<2>>(makeSimulation(scene, buildParticles(scene)));
  sim->step();  // first evaluation (set-up) outside the timing
  const double hwm_setup = procStatusBytes("VmHWM:") - rss0;
  resetPeakRss();
  const StepTimings t_before = sim->timings();
  std::size_t pair_sum = 0;
  const auto t0 = Clock::now();
  for (int s = 0; s < options.steps; ++s) {
    sim->step();
    pair_sum += sim->pairCount();
  }
  Row row;
  row.wall_s = since(t0);
  row.target = target;
  row.particles = sim->particles().n_real;
  row.threads = threads;
  row.skip = skip;
  row.precision = precision;
  row.kernel = kernel;
  row.geometry = Dim == 3                                                ? "3d"
                 : scene.numerics.geometry == GeometryKind::Axisymmetric ? "axisymmetric"
                                                                         : "plane_strain";
  row.steps_per_s = options.steps / row.wall_s;
  row.particle_steps_per_s = double(row.particles) * options.steps / row.wall_s;
  row.pairs_per_s = double(pair_sum) / row.wall_s;
  row.pairs_per_particle = double(pair_sum) / options.steps / double(row.particles);
  const StepTimings& ta = sim->timings();
  const double k = 1.0 / options.steps;
  row.per_step = {(ta.eos - t_before.eos) * k,
                  (ta.ghosts - t_before.ghosts) * k,
                  (ta.grid - t_before.grid) * k,
                  (ta.pairs - t_before.pairs) * k,
                  (ta.integrate - t_before.integrate) * k,
                  (ta.sort - t_before.sort) * k};
  const double hwm_steps = procStatusBytes("VmHWM:") - rss0;
  row.bytes_arrays = double(sim->memoryBytes()) / double(row.particles);
  resetPeakRss();
  // Output: one .vtp frame of this state through the VTK pipeline.
  const auto t1 = Clock::now();
  {
    const fs::path tmp = options.output / "vtp_probe";
    fs::remove_all(tmp);
    render::VtpSeriesWriter writer(tmp, {});
    const ParticleView view = sim->view(scene.name, {});
    writer.write(render::toPolyData(view, false, render::ViewData::Borrow));
  }
  row.output_s = since(t1);
  fs::remove_all(options.output / "vtp_probe");
  const double hwm_output = procStatusBytes("VmHWM:") - rss0;
  {
    const ParticleView view = sim->view(scene.name, {});
    measureVtpEncodings(render::toPolyData(view, false, render::ViewData::Borrow),
                        options.output / "vtp_encodings", sim->particles().n_real, row);
  }
  const double np = double(row.particles);
  row.bytes_setup = hwm_setup / np, row.bytes_steps = hwm_steps / np;
  row.bytes_output = hwm_output / np;
  row.bytes_per_particle = std::max({row.bytes_setup, row.bytes_steps, row.bytes_output});
  fmt::print(
      "{:>8} particles  {} thread(s)  {} {} {} {:<14} {:6.3f} s/step  {:6.3g} particle-steps/s  "
      "{:6.3g} pairs/s  {:5.1f} pairs/particle  {:4.0f} B/particle (set-up {:.0f}, steps "
      "{:.0f} of which arrays {:.0f}, output {:.0f})  (pairs {:.0f} %)\n",
      row.particles, threads, row.geometry, precision, kernel,
      skip ? "skip quiescent" : "all pairs", 1.0 / row.steps_per_s, row.particle_steps_per_s,
      row.pairs_per_s, row.pairs_per_particle, row.bytes_per_particle, row.bytes_setup,
      row.bytes_steps, row.bytes_arrays, row.bytes_output,
      100.0 * row.per_step.pairs * row.steps_per_s);
  fmt::print(
      "{:>8} particles  .vtp frame: inline binary {:.1f} B/particle {:.1f} ms, appended {:.1f} "
      "B/particle {:.1f} ms\n",
      row.particles, row.vtp_inline.bytes_per_particle, row.vtp_inline.ms_per_frame,
      row.vtp_appended.bytes_per_particle, row.vtp_appended.ms_per_frame);
  std::fflush(stdout);
  return row;
}

// Under mpirun (`undex bench --ranks` starts it): one configuration on every rank of the launch.
// Rank 0 prints and returns the JSON object of the row. Communication time: halo exchange and
// migration (with rebalancing) of each rank, the largest rank's share of the wall time; the
// waits inside the reductions (dt, h_max, energy) are the load imbalance and count with the
// pairs.
template <int Dim>
std::string measureRanks(const Scene& scene, long target, int threads, const std::string& kernel,
                         bool skip, const BenchOptions& options) {
  const auto comm = parallel::Communicator::world();
  omp_set_num_threads(threads);
  Scene g = scene;
  g.numerics.pair_kernel = kernel == "vector" ? PairKernel::Vector : PairKernel::Scalar;
  g.numerics.skip_quiescent = skip;
  std::unique_ptr<Simulation<Dim>> sim;
  if constexpr (Dim == 3)
    sim = makeSlab(g, comm);
  else
    sim = std::make_unique<Simulation<2>>(makeSimulation(g, buildParticles(g), comm));
  sim->step();  // set-up outside the timing
  const StepTimings t_before = sim->timings();
  double halo_bytes = 0.0;
  comm.barrier();
  const auto t0 = Clock::now();
  for (int s = 0; s < options.steps; ++s) {
    sim->step();
    halo_bytes += double(sim->haloBytesSent());
  }
  comm.barrier();
  const double wall = since(t0);
  const StepTimings& ta = sim->timings();
  const double comm_s = (ta.halos - t_before.halos) + (ta.migrate - t_before.migrate);
  const double share = comm.max(comm_s / wall);
  double halo_total = 0.0;
  for (double b : comm.allGather(&halo_bytes, 1)) halo_total += b;
  const double load = sim->localLoad();
  const std::vector<double> loads = comm.allGather(&load, 1);
  double most = 0.0, sum = 0.0;
  for (double l : loads) most = std::max(most, l), sum += l;
  const double imbalance = most / (sum / comm.size());
  // What the weights stand for, measured: the busiest rank's pair-loop time over the mean.
  const double pair_s = ta.pairs - t_before.pairs;
  double pair_most = 0.0, pair_sum = 0.0;
  for (double t : comm.allGather(&pair_s, 1)) pair_most = std::max(pair_most, t), pair_sum += t;
  const double time_imbalance = pair_sum > 0 ? pair_most / (pair_sum / comm.size()) : 1.0;
  long particles = 0;
  for (long n : comm.allGather(long(sim->particles().n_real))) particles += n;
  const double rate = double(particles) * options.steps / wall;
  const std::string geometry = Dim == 3 ? "3d" : "plane_strain";
  if (comm.rank() == 0)
    fmt::print(
        "{:>8} particles  {} rank(s) x {} thread(s)  {} {} {:<14} {:6.3f} s/step  {:6.3g} "
        "particle-steps/s  halo {:.3g} B/step  load imbalance {:.3f} (weights) {:.3f} (pair-loop "
        "time)  communication {:.1f} % (largest rank)  {} rebalances\n",
        particles, comm.size(), threads, geometry, kernel, skip ? "skip quiescent" : "all pairs",
        wall / options.steps, rate, halo_total / options.steps, imbalance, time_imbalance,
        100.0 * share, sim->rebalanceCount());
  std::fflush(stdout);
  return fmt::format(
      "{{\"target\": {}, \"particles\": {}, \"ranks\": {}, \"threads\": {}, \"geometry\": "
      "\"{}\", \"pair_kernel\": \"{}\", \"skip_quiescent\": {}, \"s_per_step\": {:.6f}, "
      "\"particle_steps_per_s\": {:.4g}, \"halo_bytes_per_step\": {:.4g}, "
      "\"load_imbalance\": {:.4f}, \"pair_time_imbalance\": {:.4f}, \"communication_share\": "
      "{:.4f}}}",
      target, particles, comm.size(), threads, geometry, kernel, skip ? "true" : "false",
      wall / options.steps, rate, halo_total / options.steps, imbalance, time_imbalance, share);
}

}  // namespace

int runBenchOnRanks(const BenchOptions& options) {
  const auto comm = parallel::Communicator::world();
  const std::string case_path = options.case_path.empty()
                                    ? std::string(UNDEX_SOURCE_DIR) + "/cases/single_hull.toml"
                                    : options.case_path;
  const Scene base = withSolidGradient(loadCase(case_path), options);
  const auto trimmedTo = [&](long count) {
    Scene scene = base;
    scaleTrim(scene, trimRadiusFor(scene, count));
    return scene;
  };
  std::vector<std::string> rows;
  for (long target : options.sizes)
    for (const std::string& geometry : options.geometries) {
      if (geometry == "axisymmetric")
        throw InputError("command line", 0, "--geometry",
                         "the rank bench runs plane_strain and 3d");
      const bool slab = geometry == "3d";
      const Scene g = trimmedTo(slab ? target / kSlabLayers : target);
      for (int threads : options.threads)
        for (const std::string& kernel : options.kernels)
          for (bool skip : {false, true})
            rows.push_back(slab ? measureRanks<3>(g, target, threads, kernel, skip, options)
                                : measureRanks<2>(g, target, threads, kernel, skip, options));
    }
  if (comm.rank() == 0) {
    fs::create_directories(options.output);
    std::string js;
    for (const std::string& r : rows) js += r + "\n";
    render::writeTextAtomically(options.output / fmt::format("bench_ranks_{}.jsonl", comm.size()),
                                js);
  }
  return 0;
}

int runBenchRanks(const BenchOptions& options) {
  // One mpirun per rank count, this executable as the program, the bench's own options; rows
  // collected from the files each launch's rank 0 writes.
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  fs::create_directories(options.output);
  fmt::print("undex bench --ranks {}: {} steps per run, sizes {}, threads {} per rank\n",
             fmt::join(options.ranks, "/"), options.steps, fmt::join(options.sizes, "/"),
             fmt::join(options.threads, "/"));
  std::fflush(stdout);
  std::string all;
  for (int n : options.ranks) {
    std::vector<std::string> args = {UNDEX_MPIEXEC, "-np", std::to_string(n)};
    if (n > omp_get_num_procs())
      args.push_back("--oversubscribe");  // honest: more ranks than cores
    args.insert(args.end(), {self, "bench", "--rank-worker", "--steps",
                             std::to_string(options.steps), "--output", options.output.string()});
    if (!options.case_path.empty()) args.insert(args.end(), {"--case", options.case_path});
    args.push_back("--sizes");
    for (long s : options.sizes) args.push_back(std::to_string(s));
    args.push_back("--threads");
    for (int t : options.threads) args.push_back(std::to_string(t));
    args.push_back("--pair-kernel");
    for (const auto& k : options.kernels) args.push_back(k);
    args.push_back("--geometry");
    for (const auto& g : options.geometries) args.push_back(g);
    args.insert(args.end(), {"--solid-gradient", options.solid_gradient});
    const pid_t pid = fork();
    if (pid == 0) {
      if (getuid() == 0) {  // OpenMPI refuses root unless told (containers, CI)
        setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
        setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
      }
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw std::runtime_error(fmt::format("the {}-rank bench failed ({})", n, args[0]));
    const fs::path part = options.output / fmt::format("bench_ranks_{}.jsonl", n);
    std::ifstream in(part);
    std::string line;
    while (std::getline(in, line)) all += (all.empty() ? "    " : ",\n    ") + line;
    fs::remove(part);
  }
  render::writeTextAtomically(options.output / "bench_ranks.json",
                              "{\n  \"steps\": " + std::to_string(options.steps) +
                                  ",\n  \"runs\": [\n" + all + "\n  ]\n}\n");
  fmt::print("undex bench: wrote {}\n", (options.output / "bench_ranks.json").string());
  return 0;
}

int runBench(const BenchOptions& options) {
  // A fixed mmap threshold (the default one). Left dynamic, glibc raises it to the size of each
  // mapped block freed (mallopt(3)), so a run that followed another took its large arrays from
  // the heap, whose freed blocks stay resident, and its peak came out higher than the same run's
  // alone (the 700 k vector loop: 548 B per particle after the scalar run, 485 B first in the
  // process; 480 B either way with the threshold fixed).
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  const std::string case_path = options.case_path.empty()
                                    ? std::string(UNDEX_SOURCE_DIR) + "/cases/single_hull.toml"
                                    : options.case_path;
  const Scene base = withSolidGradient(loadCase(case_path), options);
  bool trimmable = false;
  for (const Body& b : base.bodies) trimmable |= !b.within.empty();
  if (!trimmable)
    throw InputError(case_path, 0, "bodies",
                     "the bench scales a case by its bodies' `within` trim disks; this case has "
                     "none");
  fs::create_directories(options.output);
  fmt::print("undex bench: case '{}', {} steps per run, sizes {}, threads {}\n", base.name,
             options.steps, fmt::join(options.sizes, "/"), fmt::join(options.threads, "/"));
  const double bandwidth = measureBandwidth(), flops = measureFlops();
  const double vector_flops = measureVectorFlops();
  fmt::print(
      "machine: triad bandwidth {:.2f} GB/s, scalar multiply-add rate {:.2f} Gflop/s, vector "
      "({}) {:.2f} Gflop/s\n",
      bandwidth / 1e9, flops / 1e9, batch::pairBatchInstructionSet(), vector_flops / 1e9);

  std::vector<Row> rows;
  // The case trimmed to `count` particles in its plane.
  const auto trimmedTo = [&](long count) {
    Scene scene = base;
    scaleTrim(scene, trimRadiusFor(scene, count));
    return scene;
  };
  for (long target : options.sizes) {
    const Scene plane = trimmedTo(target);
    for (const std::string& geometry : options.geometries) {
      // 3D: the plane section holds target / kSlabLayers particles, the slab the target.
      const bool slab = geometry == "3d";
      const Scene g = slab                         ? trimmedTo(target / kSlabLayers)
                      : geometry == "axisymmetric" ? asAxisymmetric(plane)
                                                   : plane;
      for (int threads : options.threads)
        for (const std::string& precision : options.precisions)
          for (bool skip : {false, true}) {
            std::vector<Row> best(options.kernels.size());
            std::vector<std::vector<double>> walls(options.kernels.size());
            for (int rep = 0; rep < options.repeat; ++rep)
              for (std::size_t kk = 0; kk < options.kernels.size(); ++kk) {
                const std::string& kernel = options.kernels[kk];
                Row row = slab ? measure<3>(g, target, threads, precision, kernel, skip, options)
                               : measure<2>(g, target, threads, precision, kernel, skip, options);
                walls[kk].push_back(row.wall_s);
                if (rep == 0 || row.wall_s < best[kk].wall_s) best[kk] = row;
              }
            for (std::size_t kk = 0; kk < options.kernels.size(); ++kk) {
              if (options.repeat > 1) {
                std::sort(walls[kk].begin(), walls[kk].end());
                fmt::print("  {} {}: fastest of {} runs kept ({:.3f} s); the others {:.3f} s\n",
                           options.kernels[kk], skip ? "skip quiescent" : "all pairs",
                           options.repeat, walls[kk].front(),
                           fmt::join(walls[kk].begin() + 1, walls[kk].end(), " "));
              }
              rows.push_back(best[kk]);
            }
          }
    }
  }

  // Floor: a pair costs ~130 flops (counted by hand in Simulation::pairLoop, interacting pair with
  // strength terms; the ~2 candidate tests per pair add ~16) and a step moves ~1 kB per particle
  // (state read, slot gather/scatter, pair-loop streams, integration: counted from the arrays).
  constexpr double kFlopsPerPair = 146.0, kBytesPerParticleStep = 1000.0;
  std::ostringstream js;
  js << "{\n  \"case\": \"" << base.name << "\",\n  \"steps\": " << options.steps
     << ",\n  \"repeat\": " << options.repeat << ",\n";
  js << fmt::format(
      "  \"machine\": {{\"triad_bandwidth_B_s\": {:.4g}, \"scalar_flops\": {:.4g}, "
      "\"vector_flops\": {:.4g}, \"vector_instruction_set\": \"{}\", \"omp_max_threads\": {}}},\n",
      bandwidth, flops, vector_flops, batch::pairBatchInstructionSet(), omp_get_num_procs());
  js << fmt::format(
      "  \"floor_model\": {{\"flops_per_pair\": {}, \"bytes_per_particle_step\": {}}},\n",
      kFlopsPerPair, kBytesPerParticleStep);
  js << "  \"runs\": [\n";
  fmt::print(
      "\nfloor (this machine, 1 thread): max(pairs x {} flop / {:.2g} flop/s (scalar loop) or "
      "{:.2g} flop/s (vector loop), N x {} B / {:.2g} B/s)\n",
      kFlopsPerPair, flops, vector_flops, kBytesPerParticleStep, bandwidth);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Row& w = rows[r];
    const double pairs_per_step = w.pairs_per_particle * double(w.particles);
    const double rate = w.kernel == "vector" ? vector_flops : flops;
    const double floor_s = std::max(pairs_per_step * kFlopsPerPair / (rate * w.threads),
                                    double(w.particles) * kBytesPerParticleStep / bandwidth);
    const double step_s = 1.0 / w.steps_per_s;
    double speedup = NAN, vs_scalar = NAN;  // NaN: the run to compare with was not measured
    // JSON has no NaN: a ratio without its reference run is null.
    auto jsonRatio = [](double x) {
      return std::isfinite(x) ? fmt::format("{:.3f}", x) : std::string("null");
    };
    for (const Row& o : rows) {
      if (o.target == w.target && o.skip == w.skip && o.precision == w.precision &&
          o.geometry == w.geometry && o.kernel == w.kernel && o.threads == 1)
        speedup = w.steps_per_s / o.steps_per_s;
      // Against the scalar float64 loop of the same size, threads and pairs.
      if (o.target == w.target && o.skip == w.skip && o.precision == "float64" &&
          o.geometry == w.geometry && o.kernel == "scalar" && o.threads == w.threads)
        vs_scalar = w.steps_per_s / o.steps_per_s;
    }
    fmt::print(
        "{:>8} particles  {} thread(s)  {} {} {} {:<14} floor {:.4f} s/step, measured/floor "
        "{:.1f}, speed-up vs 1 thread {:.2f}, vs the scalar float64 loop {:.2f}\n",
        w.particles, w.threads, w.geometry, w.precision, w.kernel,
        w.skip ? "skip quiescent" : "all pairs", floor_s, step_s / floor_s, speedup, vs_scalar);
    js << fmt::format(
        "    {{\"target\": {}, \"particles\": {}, \"threads\": {}, \"geometry\": \"{}\", "
        "\"pair_precision\": \"{}\", \"pair_kernel\": \"{}\", "
        "\"skip_quiescent\": {}, \"speedup_vs_scalar_float64\": {}, "
        "\"wall_s\": {:.4f}, \"s_per_step\": {:.6f}, \"particle_steps_per_s\": {:.4g}, "
        "\"pairs_per_s\": {:.4g}, \"pairs_per_particle\": {:.3f}, \"bytes_per_particle_peak\": "
        "{:.1f}, \"bytes_per_particle_by_stage\": {{\"setup\": {:.1f}, \"steps\": {:.1f}, "
        "\"output\": {:.1f}, \"solver_arrays\": {:.1f}}}, \"speedup_vs_1_thread\": {}, "
        "\"floor_s_per_step\": {:.6f}, "
        "\"measured_over_floor\": {:.2f}, \"phase_s_per_step\": {{\"eos_strength_derived\": "
        "{:.6f}, "
        "\"ghosts\": {:.6f}, \"neighbour_grid\": {:.6f}, \"pair_forces\": {:.6f}, "
        "\"integration_return\": {:.6f}, \"sort\": {:.6f}, \"output_vtp_frame\": {:.6f}}}, "
        "\"vtp_encodings\": {{\"inline_binary\": {{\"bytes_per_particle\": {:.2f}, "
        "\"ms_per_frame\": {:.3f}}}, \"appended\": {{\"bytes_per_particle\": {:.2f}, "
        "\"ms_per_frame\": {:.3f}}}}}}}{}\n",
        w.target, w.particles, w.threads, w.geometry, w.precision, w.kernel,
        w.skip ? "true" : "false", jsonRatio(vs_scalar), w.wall_s, step_s, w.particle_steps_per_s,
        w.pairs_per_s, w.pairs_per_particle, w.bytes_per_particle, w.bytes_setup, w.bytes_steps,
        w.bytes_output, w.bytes_arrays, jsonRatio(speedup), floor_s, step_s / floor_s,
        w.per_step.eos, w.per_step.ghosts, w.per_step.grid, w.per_step.pairs, w.per_step.integrate,
        w.per_step.sort, w.output_s, w.vtp_inline.bytes_per_particle, w.vtp_inline.ms_per_frame,
        w.vtp_appended.bytes_per_particle, w.vtp_appended.ms_per_frame,
        r + 1 < rows.size() ? "," : "");
  }
  js << "  ]\n}\n";
  render::writeTextAtomically(options.output / "bench.json", js.str());
  fmt::print("undex bench: wrote {}\n", (options.output / "bench.json").string());
  return 0;
}

}  // namespace undex::app
