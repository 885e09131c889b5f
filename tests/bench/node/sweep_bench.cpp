// BM_SweepAircraftSeconds: what one configuration of `disnode sweep` costs on one thread, on the
// 200-aircraft scenario (config/scenarios/battlefield.toml) at 60 Hz, FPW, DIS thresholds, 5 %
// loss: the send policy, encoding, the simulated network, decoding, the receiver's dead
// reckoning and the error every frame. The truth is flown once before timing, as the sweep
// flies it once for the whole grid. Items are simulated aircraft-seconds.
// BM_SweepTruth is that truth flight itself (the model and the conversion to ECEF), per
// aircraft-second, for scale.

#include <benchmark/benchmark.h>

#include <cmath>

#include "config/exercise.hpp"
#include "node/sweep/sweep_engine.hpp"

namespace disnode::node {
namespace {

constexpr double kSimulatedS = 20.0;  // truth held: 200 aircraft x 1201 frames

const config::Exercise& battlefield() {
  static const config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/scenarios/battlefield.toml");
  return exercise;
}

std::size_t frames(double rate_hz) {
  return static_cast<std::size_t>(std::lround(kSimulatedS * rate_hz)) + 1;
}

void BM_SweepAircraftSeconds(benchmark::State& state) {
  const config::Exercise& exercise = battlefield();
  const double rate_hz = exercise.sweep->rate_hz;
  TruthFlight truth(exercise, rate_hz);
  TruthBlock block;
  truth.fly(frames(rate_hz), block);
  Configuration configuration = configuration_at(*exercise.sweep, 0);
  configuration.network.loss = 0.05;

  for (auto _ : state) {
    ConfigurationRun run(truth, exercise.network, configuration, exercise.sweep->seed);
    run.run(block);
    benchmark::DoNotOptimize(run.loads().data());
  }
  state.SetItemsProcessed(
      state.iterations() *
      static_cast<std::int64_t>(kSimulatedS * static_cast<double>(block.aircraft)));
}
BENCHMARK(BM_SweepAircraftSeconds)->Unit(benchmark::kMillisecond);

void BM_SweepTruth(benchmark::State& state) {
  const config::Exercise& exercise = battlefield();
  const double rate_hz = exercise.sweep->rate_hz;
  TruthBlock block;
  for (auto _ : state) {
    TruthFlight truth(exercise, rate_hz);
    truth.fly(frames(rate_hz), block);
    benchmark::DoNotOptimize(block.pose.data());
  }
  state.SetItemsProcessed(
      state.iterations() *
      static_cast<std::int64_t>(kSimulatedS * static_cast<double>(block.aircraft)));
}
BENCHMARK(BM_SweepTruth)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace disnode::node
