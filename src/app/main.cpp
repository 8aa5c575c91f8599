// The `undex` command: run, check and render cases. A thin layer over src/ and render/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include <fmt/core.h>

#include "app/analyse.hpp"
#include "app/bench.hpp"
#include "app/report.hpp"
#include "app/run_case.hpp"
#include "app/study.hpp"
#include "core/error.hpp"
#include "parallel/communicator.hpp"

int main(int argc, char** argv) {
  // Under mpirun/srun: MPI for the whole command (README, "Running on several processes").
  const undex::parallel::MpiSession mpi(argc, argv);
  const auto world = undex::parallel::Communicator::world();
  // Errors: rank 0 says them; another rank only its own (not the "stopped with another rank").
  auto say = [&](const char* prefix, const std::exception& e) {
    const std::string what = e.what();
    if (world.rank() == 0)
      fmt::print(stderr, "undex: {}{}\n", prefix, what);
    else if (what.find("stopped with another rank") == std::string::npos)
      fmt::print(stderr, "undex [rank {}]: {}{}\n", world.rank(), prefix, what);
  };
  CLI::App app{"undex: SPH for contact underwater explosions against hull structures"};
  app.require_subcommand(0, 1);
  undex::app::RunOptions opts;
  std::string case_path, render_dir;

  auto* run = app.add_subcommand("run", "run a case (no argument: the built-in default scene)");
  run->add_option("case", case_path, "case file (TOML)");
  run->add_option("--output", opts.output_root, "output root folder")->capture_default_str();
  auto* overwrite =
      run->add_flag("--overwrite", opts.overwrite, "replace an earlier run of the same case");
  auto* resume = run->add_option("--resume", opts.resume_dir,
                                 "continue the run in this output folder (output/<case>) from its "
                                 "checkpoint")
                     ->excludes(overwrite);
  run->add_flag("--force", opts.force, "allow very large particle counts");
  run->add_option("--resolution", opts.resolution_factor,
                  "multiply dx by this factor (2: twice as coarse)")
      ->check(CLI::PositiveNumber);
  run->add_option("--threads", opts.threads, "OpenMP threads (0: default)");
  run->add_option("--end-time", opts.end_time,
                  "replace the case's end time, e.g. \"200 us\" (smoke runs)")
      ->excludes(resume);
  bool no_frames = false;
  run->add_flag("--no-frames", no_frames, "write the .vtp series but render no PNG frames");

  auto* check = app.add_subcommand("check", "validate a case and estimate its cost");
  check->add_option("case", case_path, "case file (TOML)")->required();
  check->add_option("--resolution", opts.resolution_factor, "multiply dx by this factor");
  check->add_flag("--force", opts.force, "build even very large particle counts");

  auto* rend = app.add_subcommand("render", "render frames again from output/<case>");
  rend->add_option("folder", render_dir, "output folder of a run")->required();

  undex::app::BenchOptions bench_opts;
  auto* bench = app.add_subcommand("bench", "solver throughput, memory and thread speed-up");
  bench->add_option("--case", bench_opts.case_path,
                    "case to scale (default cases/single_hull.toml)");
  bench->add_option("--sizes", bench_opts.sizes, "particle counts")->capture_default_str();
  bench->add_option("--threads", bench_opts.threads, "thread counts")->capture_default_str();
  bench->add_option("--steps", bench_opts.steps, "steps per run")->capture_default_str();
  bench
      ->add_option("--repeat", bench_opts.repeat,
                   "runs per configuration, the kernels interleaved; the fastest is kept")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  bench
      ->add_option("--pair-precision", bench_opts.precisions,
                   "pair-loop arithmetic (float64, float32; several: one run each)")
      ->capture_default_str()
      ->check(CLI::IsMember({"float64", "float32"}));
  bench
      ->add_option("--pair-kernel", bench_opts.kernels,
                   "pair-loop code (scalar, vector; several: one run each, same process)")
      ->capture_default_str()
      ->check(CLI::IsMember({"scalar", "vector"}));
  bench
      ->add_option("--geometry", bench_opts.geometries,
                   "plane_strain, axisymmetric (the case mirrored to r-z, same particles) "
                   "and/or 3d (the case extruded into a 10-layer slab between mirror planes)")
      ->check(CLI::IsMember({"plane_strain", "axisymmetric", "3d"}))
      ->capture_default_str();
  bench
      ->add_option("--solid-gradient", bench_opts.solid_gradient,
                   "the solids' stress divergence: kernel (the paper's pair form, whatever the "
                   "case says) or case (the case file's, its default quadratic for steel)")
      ->check(CLI::IsMember({"kernel", "case"}))
      ->capture_default_str();
  bench->add_option("--output", bench_opts.output, "output folder")->capture_default_str();
  bool rank_worker = false;  // set by `--ranks` for the runs it starts (also on one rank)
  bench->add_flag("--rank-worker", rank_worker)->group("");
  bench->add_option("--ranks", bench_opts.ranks,
                    "MPI scaling: run the sizes on these rank counts (mpirun, started by undex): "
                    "particle-steps/s, halo bytes, load imbalance, communication share");
  undex::app::ReportOptions report_opts;
  auto* rep = app.add_subcommand(
      "report", "compare finished runs with the paper: report.md and comparison figures");
  rep->add_option("folders", report_opts.folders, "output folders of runs (output/<case>)")
      ->required();
  rep->add_option("--output", report_opts.output_dir, "folder for report.md and the figures")
      ->capture_default_str();
  rep->add_option("--time", report_opts.compare_time_s,
                  "time at which values are compared with the paper [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  std::string analyse_dir;
  auto* analyse = app.add_subcommand(
      "analyse", "compute the damage metrics (damage.csv, plots) again from a run's .vtp series");
  analyse->add_option("folder", analyse_dir, "output folder of a run")->required();

  undex::app::StudyOptions study_opts;
  auto* study = app.add_subcommand(
      "study",
      "speed-accuracy: error vs wall time over resolutions and methods; stability: map "
      "of stable settings (density ratio, CFL, artificial stress); damage: the hull scenes' "
      "damage metrics over failure models, methods and dx; axisymmetric: the r–z spherical charges "
      "and the Taylor bar against their references");
  study->add_option("which", study_opts.which, "speed-accuracy, stability, damage or axisymmetric")
      ->required()
      ->check(CLI::IsMember({"speed-accuracy", "stability", "damage", "axisymmetric"}));
  study->add_option("--output", study_opts.output, "output folder")->capture_default_str();
  study->add_flag("--quick", study_opts.quick, "fewer resolutions");
  study
      ->add_option("--only", study_opts.only,
                   "run only these problems (sod, water_gas, cj_water, free_field_2d) or sweeps "
                   "(density_ratio, cfl, tension, shell); damage: hulls (single_hull, "
                   "double_hull_100) and/or settings (ef0.3, ef0.1, ef0.2, ef0.5, jc_weldox, "
                   "quadratic, wendland, quadratic_wendland); axisymmetric: sphere_1kg, "
                   "sphere_51kg, sphere_51kg_fine, sphere_1kg_fine, sphere_1kg_fine_1m, taylor")
      ->delimiter(',');
  study
      ->add_option("--resolution", study_opts.resolution,
                   "damage: dx factor at which the settings are compared")
      ->capture_default_str();
  study
      ->add_option("--resolutions", study_opts.resolutions,
                   "damage: dx factors of the baseline's resolution axis")
      ->delimiter(',')
      ->capture_default_str();
  study->add_option("--end-time", study_opts.end_time, "damage: replaces the cases' end time");
  study->add_option("--threads", study_opts.threads,
                    "damage, axisymmetric: OpenMP threads per run (0: all)");
  study->add_flag("--collect-only", study_opts.collect_only,
                  "damage: run nothing; the table and charts of the runs already finished");
  study->add_option("--reuse", study_opts.reuse,
                    "damage: output root of earlier `undex run`s whose <case> folders count as "
                    "the baseline at their dx");

  CLI11_PARSE(app, argc, argv);
  opts.frames = !no_frames;
  try {
    if ((world.distributed() || rank_worker) && *bench)
      return undex::app::runBenchOnRanks(bench_opts);
    if (world.distributed() && (*check || *study || *analyse || *rep || *rend))
      throw undex::InputError(
          "command line", 0, "",
          "only `undex run` runs on several processes "
          "(mpirun -np N undex run ...); run the other commands without mpirun");
    if (*check) return undex::app::checkCase(undex::app::loadScene(case_path, opts), opts);
    if (*study) return undex::app::runStudy(study_opts);
    if (*analyse) return undex::app::analyseSeries(analyse_dir);
    if (*bench && !bench_opts.ranks.empty()) return undex::app::runBenchRanks(bench_opts);
    if (*bench) return undex::app::runBench(bench_opts);
    if (*rep) return undex::app::writeReport(report_opts);
    if (*rend) return undex::app::renderRun(render_dir);
    if (!opts.resume_dir.empty()) return undex::app::resumeCase(case_path, opts);
    // `undex` alone behaves as `undex run`.
    return undex::app::runCase(undex::app::loadScene(case_path, opts), opts);
  } catch (const undex::OutputError& e) {
    say("cannot write output: ", e);
    return undex::app::kExitOutputError;
  } catch (const undex::InputError& e) {
    say("error: ", e);
    return 2;
  } catch (const std::exception& e) {
    say("error: ", e);
    return 1;
  }
}
