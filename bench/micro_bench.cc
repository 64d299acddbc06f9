// Google Benchmark micro-benchmarks of the hot paths (run build/bench/oilc_micro_bench).
#include <benchmark/benchmark.h>

#include "analysis/spectrum_routes.h"
#include "model/simulator.h"

namespace {

oilc::IterationModel model(int n, double kf, double kl) {
  oilc::IterationModel m;
  m.n = n;
  m.kf_ss = m.kf_ds = kf;
  m.kl_lateral = m.kl_sagittal = kl;
  return m;
}

void BM_PolynomialSpectralRadius(benchmark::State& state) {
  const auto m = model(static_cast<int>(state.range(0)), 0.8, 1.0);
  for (auto _ : state)
    benchmark::DoNotOptimize(oilc::spectral_radius_of(m, oilc::SpectrumMethod::kPolynomial));
}
BENCHMARK(BM_PolynomialSpectralRadius)->Arg(240)->Arg(2400)->Arg(100000);

void BM_DenseSpectralRadius(benchmark::State& state) {
  const auto m = model(static_cast<int>(state.range(0)), 0.8, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(oilc::spectral_radius_of(m, oilc::SpectrumMethod::kDense));
}
BENCHMARK(BM_DenseSpectralRadius)->Arg(24)->Arg(240)->Unit(benchmark::kMillisecond);

void BM_SimulateTenIterations(benchmark::State& state) {
  oilc::SimulationConfig c;
  c.walk.iterations = 10;
  for (auto _ : state) benchmark::DoNotOptimize(oilc::simulate(c).ticks);
}
BENCHMARK(BM_SimulateTenIterations)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
