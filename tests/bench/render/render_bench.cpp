// Frame time of the renderer: BM_RenderFrame/N draws a 640x480 cockpit frame with the HUD and
// N other aircraft in view (each with an 8-point trail), image read back included, with the
// default 4x multisampling; BM_RenderFrameNoMsaa without it; BM_RenderBattle/N the same frame
// with a battle in it: 50 missiles trailing smoke, 50 explosions, 300 tracers, and one aircraft
// in ten smoking or on fire. Wall-clock time, because llvmpipe rasterises on its own threads
// (LP_NUM_THREADS, default one a core).
//
//   build/bin/bench_render --benchmark_filter=BM_RenderFrame

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <ctime>

#include "dynamics/units.hpp"
#include "render/renderer.hpp"

namespace disnode::render {
namespace {

constexpr int kTrailPoints = 8;

// a repeatable spread of aircraft 300 m to 3 km ahead of a piloted jet flying north
WorldSnapshot crowded_world(int count) {
  WorldSnapshot world;
  std::uint32_t seed = 12345;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
  };
  constexpr std::array<Shape, 4> shapes = {Shape::small_jet, Shape::light_propeller,
                                           Shape::large_jet, Shape::generic};
  EntitySnapshot own;
  own.id = 1;
  own.position_ned_m = Eigen::Vector3d(-3000, 0, -800);
  world.entities.push_back(own);
  for (int k = 0; k < count; ++k) {
    EntitySnapshot e;
    e.id = static_cast<std::uint64_t>(k + 2);
    e.shape = shapes[static_cast<std::size_t>(k) % shapes.size()];
    e.force_id = static_cast<std::uint8_t>(k % 4);
    const double ahead_m = 300 + 2700 * uniform();
    e.position_ned_m = own.position_ned_m + Eigen::Vector3d(ahead_m, (uniform() - 0.5) * ahead_m,
                                                            (uniform() - 0.5) * 0.6 * ahead_m);
    const double heading_rad = 360 * kRadPerDeg * uniform();
    e.attitude_body_to_ned =
        Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd((uniform() - 0.5) * 60 * kRadPerDeg, Eigen::Vector3d::UnitX());
    const Eigen::Vector3d velocity_mps(100 * std::cos(heading_rad), 100 * std::sin(heading_rad), 0);
    for (int i = kTrailPoints; i >= 1; --i)
      e.trail_ned_m.push_back(e.position_ned_m - i * velocity_mps);
    world.entities.push_back(e);
  }
  world.camera.view = View::cockpit;
  world.camera.piloted_id = own.id;
  world.hud = {0, 0, 0, 150, 800, 1};
  return world;
}

// crowded_world(count) in a fight: missiles, explosions of every age and bursts of tracers
// spread as its aircraft are, and one aircraft in ten smoking (or, every other one, on fire)
WorldSnapshot battle_world(int count) {
  constexpr int kMissiles = 50, kExplosions = 50, kBursts = 30, kRoundsPerBurst = 10;
  WorldSnapshot world = crowded_world(count);
  std::uint32_t seed = 54321;
  const auto uniform = [&seed] {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<double>(seed >> 8) / static_cast<double>(1u << 24);
  };
  const Eigen::Vector3d own = world.entities.front().position_ned_m;
  const auto somewhere_ahead = [&] {
    const double ahead_m = 300 + 2700 * uniform();
    return Eigen::Vector3d(own.x() + ahead_m, own.y() + (uniform() - 0.5) * ahead_m,
                           own.z() + (uniform() - 0.5) * 0.6 * ahead_m);
  };
  for (std::size_t k = 1; k < world.entities.size(); k += 10) {
    world.entities[k].smoking = true;
    world.entities[k].flaming = k % 20 == 1;
  }
  for (int k = 0; k < kMissiles; ++k) {
    EntitySnapshot m;
    m.id = static_cast<std::uint64_t>(100000 + k);
    m.shape = Shape::missile;
    m.force_id = static_cast<std::uint8_t>(k % 4);
    m.position_ned_m = somewhere_ahead();
    const double heading_rad = 360 * kRadPerDeg * uniform();
    m.attitude_body_to_ned = Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d velocity_mps(600 * std::cos(heading_rad), 600 * std::sin(heading_rad), 0);
    for (int i = kTrailPoints; i >= 1; --i)
      m.trail_ned_m.push_back(m.position_ned_m - 0.1 * i * velocity_mps);
    m.smoking = true;
    world.entities.push_back(m);
  }
  for (int k = 0; k < kExplosions; ++k) {
    world.explosions.push_back({somewhere_ahead(), kExplosionLifetime_s * uniform(), 10});
  }
  for (int b = 0; b < kBursts; ++b) {
    const Eigen::Vector3d muzzle = somewhere_ahead();
    const double heading_rad = 360 * kRadPerDeg * uniform();
    const Eigen::Vector3d along(std::cos(heading_rad), std::sin(heading_rad), 0);
    for (int r = 0; r < kRoundsPerBurst; ++r) {
      const Eigen::Vector3d head = muzzle + 60.0 * r * along;
      world.tracers.push_back({head, head - 15.0 * along});
    }
  }
  return world;
}

void render_frames(benchmark::State& state, int msaa_samples, bool battle = false) {
  RenderSettings settings;
  settings.width = 640;
  settings.height = 480;
  settings.msaa_samples = msaa_samples;
  Renderer renderer(settings);
  const int count = static_cast<int>(state.range(0));
  const WorldSnapshot world = battle ? battle_world(count) : crowded_world(count);
  renderer.render(world);  // shader variants compile on the first frame
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) {
    const Image& frame = renderer.render(world);
    benchmark::DoNotOptimize(frame.rgba.data());
  }

  // frames: items_per_second is the frame rate; process_cpu_ms counts every thread (llvmpipe's
  // too), so it shows the work per frame whatever else the machine is doing
  state.SetItemsProcessed(state.iterations());
  state.counters["process_cpu_ms"] =
      benchmark::Counter(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC,
                         benchmark::Counter::kAvgIterations);
}

// 0 aircraft (the frame itself: sky, ground, airfield, HUD, resolve, read-back) to 1,000
void aircraft_counts(benchmark::internal::Benchmark* b) {
  for (const int count : {0, 10, 100, 1000}) b->Arg(count);
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

void BM_RenderFrame(benchmark::State& state) {
  render_frames(state, RenderSettings{}.msaa_samples);
}
BENCHMARK(BM_RenderFrame)->Apply(aircraft_counts);

void BM_RenderFrameNoMsaa(benchmark::State& state) {
  render_frames(state, 0);
}
BENCHMARK(BM_RenderFrameNoMsaa)->Apply(aircraft_counts);

void BM_RenderBattle(benchmark::State& state) {
  render_frames(state, RenderSettings{}.msaa_samples, true);
}
BENCHMARK(BM_RenderBattle)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace disnode::render
