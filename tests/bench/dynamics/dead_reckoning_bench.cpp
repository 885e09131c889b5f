// Dead reckoning of remote entities, per frame, and the sender's per-frame send decision.
// Items are entity updates (one entity advanced by one frame) or send decisions.

#include <benchmark/benchmark.h>

#include <array>
#include <random>
#include <vector>

#include "dynamics/dead_reckoning.hpp"
#include "dynamics/send_policy.hpp"

namespace {

using disnode::dyn::DrAlgorithm;
using disnode::dyn::DrKinematics;
using disnode::dyn::DrTrack;

constexpr double kFrameStepS = 1.0 / 60.0;

constexpr std::array<DrAlgorithm, 9> kAllAlgorithms = {
    DrAlgorithm::static_, DrAlgorithm::fpw, DrAlgorithm::rpw, DrAlgorithm::rvw, DrAlgorithm::fvw,
    DrAlgorithm::fpb,     DrAlgorithm::rpb, DrAlgorithm::rvb, DrAlgorithm::fvb};

// aircraft-like reports scattered over the globe: ECEF locations, 100-300 m/s, turning
DrKinematics random_report(std::mt19937_64& rng, DrAlgorithm algorithm) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> speed(100, 300), rate(-0.3, 0.3), accel(-3, 3);
  DrKinematics k;
  k.algorithm = algorithm;
  k.location_ecef_m = 6.4e6 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
  k.velocity_dr_axes_mps = {speed(rng), rate(rng) * 10, rate(rng) * 10};
  k.acceleration_dr_axes_mps2 = {accel(rng), accel(rng), accel(rng)};
  k.orientation =
      Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
  k.body_rates_rps = {rate(rng), rate(rng), rate(rng)};
  return k;
}

// each entity received its last PDU up to a second before the first frame
std::vector<DrTrack> make_tracks(std::size_t count, bool mixed) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> offset(0, 1);
  std::vector<DrTrack> tracks(count);
  for (std::size_t i = 0; i < count; ++i) {
    const DrAlgorithm algorithm =
        mixed ? kAllAlgorithms[i % kAllAlgorithms.size()] : DrAlgorithm::rvb;
    tracks[i].reset(random_report(rng, algorithm), kFrameStepS, offset(rng));
  }
  return tracks;
}

// One remote entity's per-frame update (position and orientation, q <- q * dq), all RVB,
// over an array of entities.
void BM_DeadReckonQuaternion(benchmark::State& state) {
  std::vector<DrTrack> tracks = make_tracks(static_cast<std::size_t>(state.range(0)), false);
  for (auto _ : state) {
    for (DrTrack& track : tracks) track.advance();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DeadReckonQuaternion)->Arg(10000)->Arg(100000);

// The same with the nine algorithms interleaved (a branch per entity).
void BM_DeadReckonQuaternionMixed(benchmark::State& state) {
  std::vector<DrTrack> tracks = make_tracks(static_cast<std::size_t>(state.range(0)), true);
  for (auto _ : state) {
    for (DrTrack& track : tracks) track.advance();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DeadReckonQuaternionMixed)->Arg(10000);

// For comparison: the closed form (trigonometry, R1 and R2) evaluated per entity per frame.
void BM_DeadReckonClosedForm(benchmark::State& state) {
  std::mt19937_64 rng(42);
  std::vector<DrKinematics> reports;
  for (int i = 0; i < state.range(0); ++i) reports.push_back(random_report(rng, DrAlgorithm::rvb));
  double t = 0.5;
  for (auto _ : state) {
    for (const DrKinematics& k : reports) benchmark::DoNotOptimize(disnode::dyn::dead_reckon(k, t));
    t += kFrameStepS;
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DeadReckonClosedForm)->Arg(10000);

// The sender's per-frame decision for one aircraft: the full check, no send (the truth stays
// 1 ms after the last send, inside every threshold).
void BM_SendSchedulerUpdate(benchmark::State& state) {
  std::mt19937_64 rng(42);
  const DrKinematics k = random_report(rng, DrAlgorithm::rvb);
  disnode::dyn::SendScheduler scheduler({});
  disnode::dyn::EntityTruth truth{0.0,
                                  k.location_ecef_m,
                                  k.orientation * k.velocity_dr_axes_mps,
                                  Eigen::Vector3d::Zero(),
                                  k.orientation,
                                  k.body_rates_rps};
  scheduler.update(truth);
  truth.time_s = 1e-3;
  for (auto _ : state) benchmark::DoNotOptimize(scheduler.update(truth));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SendSchedulerUpdate);

}  // namespace
