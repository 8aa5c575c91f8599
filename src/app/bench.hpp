// `undex bench`: solver throughput on a case scaled to chosen particle counts, on 1..n threads,
// with and without quiescent-pair skipping; prints a table and writes output/bench/bench.json.
// It measures, it never fails on speed.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace undex::app {

struct BenchOptions {
  std::string case_path;  // empty: cases/single_hull.toml of the source tree
  std::vector<long> sizes = {50000, 200000, 700000};
  std::vector<int> threads = {1, 2};
  int steps = 100;
  // Each configuration runs `repeat` times, its kernels interleaved (scalar, vector, scalar, …),
  // and the fastest run of each is kept: this shared machine has slow spells of seconds that
  // slow a whole run by up to 60 %, and the fastest of several is what the code can do.
  int repeat = 1;
  std::vector<std::string> precisions = {"float64"};  // pair-loop arithmetic, see pair_precision
  // pair-loop code (numerics.pair_kernel): each size runs with each, in the same process
  std::vector<std::string> kernels = {"scalar", "vector"};
  // plane_strain, axisymmetric (the case mirrored to r–z on the same particles) and/or 3d (the
  // case extruded into a slab of 10 particle layers between mirror planes z = 0 and z = 10 dx)
  std::vector<std::string> geometries = {"plane_strain"};
  // The stress divergence of the solids (numerics.solid_gradient): "kernel", the paper's pair
  // form (the bench's figures so far; r–z has only this one), whatever the case file says, or
  // "case", the case file's own (its default for steel: "quadratic", case_file.cpp).
  std::string solid_gradient = "kernel";
  std::filesystem::path output = "output/bench";
  // `--ranks 1 2 4`: the MPI scaling bench instead (each count under mpirun, started by undex).
  std::vector<int> ranks;
};

int runBench(const BenchOptions& options);
// Under mpirun: the scaling bench's rows on this launch's ranks (rank 0 prints them and writes
// <output>/bench_ranks_<N>.jsonl). `undex bench --ranks` runs it once per rank count.
int runBenchOnRanks(const BenchOptions& options);
// `undex bench --ranks N...` (one process): runBenchOnRanks under mpirun for each N, then
// <output>/bench_ranks.json with every row.
int runBenchRanks(const BenchOptions& options);

}  // namespace undex::app
