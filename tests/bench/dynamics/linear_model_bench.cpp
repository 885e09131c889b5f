// Benchmark of the workbench's analysis of one aircraft: trim, linearisation (twice, to show
// convergence in the step) and eigen-analysis with the naming of the modes.
// Run: build/bin/bench_dynamics --benchmark_filter=Modes

#include <benchmark/benchmark.h>

#include "dynamics/linear_model.hpp"
#include "dynamics/trim.hpp"
#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

void BM_Modes(benchmark::State& state) {
  const Airframe af = make_airframe(test::a4_spec());
  double v = 150;
  for (auto _ : state) {
    const Trim trim = trim_level_flight(af, v, {0, 0, -1000}, 0, "A-4");
    const ModeAnalysis analysis = analyse_modes(af, trim);
    benchmark::DoNotOptimize(analysis.modes.data());
    v = v < 200 ? v + 0.5 : 150;  // a new flight condition each time
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Modes)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace disnode::dyn
