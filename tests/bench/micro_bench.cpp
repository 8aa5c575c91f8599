// Google Benchmark micro-benchmarks of the kernels the solver spends its time in: EOS
// evaluations, the Johnson–Cook radial return, the kernel derivative, and a whole step of a
// water block (the pair loop dominates it). Measures, never fails; run build/release/tests/bench/
// undex_micro_bench (not part of the test suite).
#include <benchmark/benchmark.h>

#include <cmath>

#include "case/presets.hpp"
#include "materials/eos/eos.hpp"
#include "materials/strength/strength.hpp"
#include "sph/kernel.hpp"
#include "sph/simulation.hpp"

namespace {
using namespace undex;

void BM_EosJwl(benchmark::State& st) {
  const Material tnt = materialPreset("tnt");
  double rho = 1630.0, acc = 0.0;
  for (auto _ : st) {
    acc += eos::evaluate(tnt.eos, rho, 4.3e6).pressure_pa;
    rho = rho < 2000.0 ? rho + 0.1 : 1000.0;
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_EosJwl);

void BM_EosMieGruneisen(benchmark::State& st) {
  const Material water = materialPreset("water");
  double rho = 1000.0, acc = 0.0;
  for (auto _ : st) {
    acc += eos::evaluate(water.eos, rho, 1e4).pressure_pa;
    rho = rho < 1300.0 ? rho + 0.01 : 990.0;
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_EosMieGruneisen);

void BM_JohnsonCookRadialReturn(benchmark::State& st) {
  const Material steel = materialPreset("steel");
  Mat<2> S;
  double acc = 0.0, k = 0.0;
  for (auto _ : st) {
    S << 8e8 + k, 2e8, 2e8, -3e8;
    const double Y = steel.jc.yield(0.05, 1e4, 400.0);
    acc += strength::radialReturn<2>(steel.shear_modulus_pa, Y, S);
    k = k < 1e6 ? k + 1.0 : 0.0;
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_JohnsonCookRadialReturn);

void BM_CubicSplineDerivative(benchmark::State& st) {
  double r = 0.0, acc = 0.0;
  for (auto _ : st) {
    acc += CubicSpline<2>::derivative(r, 1.3e-3);
    r = r < 2.6e-3 ? r + 1e-7 : 0.0;
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_CubicSplineDerivative);

// One step of a moving water block (every pair active): items = particle-steps.
void BM_WaterBlockStep(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Numerics num;
  num.dx_m = 1e-3;
  InitialParticles<2> init;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 x((i + 0.5) * num.dx_m, (j + 0.5) * num.dx_m);
      init.x.push_back(x);
      init.v.push_back(Vec2(10.0 * std::sin(40.0 * x.y()), 10.0 * std::cos(40.0 * x.x())));
      init.volume.push_back(num.dx_m * num.dx_m);
      init.mat.push_back(0);
      init.body.push_back(0);
    }
  Simulation<2> sim({materialPreset("water")}, num, init);
  for (auto _ : st) sim.step();
  st.SetItemsProcessed(st.iterations() * static_cast<long>(n) * n);
}
BENCHMARK(BM_WaterBlockStep)->Arg(100)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
