// Benchmarks of the flight model: one Heun step of the trimmed A-4 per aircraft for a fleet of 1
// and of 1,000, and one orientation update by each method (the paper's Table 1, measured).
// Run: build/bin/bench_dynamics --benchmark_min_time=0.5

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "dynamics/atmosphere.hpp"
#include "dynamics/fleet.hpp"
#include "dynamics/model.hpp"
#include "dynamics/orientation.hpp"
#include "tests/bench/dynamics/plain_c_step.hpp"
#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

// the kernel clone these figures are of, in the report's context (scripts/bench --compare):
// bench_dynamics_x86-64-v3 is built with the AVX2 clone forced, bench_dynamics runs the one the
// loader picks for this CPU (the target_clones of dynamics/lanes.hpp choose as these tests do)
const bool kKernelContext = [] {
#if defined(DISNODE_BENCH_KERNEL_ARCH)
  benchmark::AddCustomContext("kernel_isa", DISNODE_BENCH_KERNEL_ARCH " (forced)");
#elif defined(__x86_64__) && !defined(DISNODE_PORTABLE_KERNEL)
  benchmark::AddCustomContext("kernel_isa", __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                                            : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                                                  : "default");
#else
  benchmark::AddCustomContext("kernel_isa", "portable");
#endif
  return true;
}();

// a fleet of trimmed A-4s at 120-140 m/s with a little aileron and rudder, so that every term
// of the model is live and the air is looked up again as they descend
Fleet a4_fleet(int count, double timestep_factor) {
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = timestep_factor;
  Fleet fleet;
  for (int k = 0; k < count; ++k) {
    InitialState init = test::a4_cruise();
    init.id = k;
    init.velocity_body_mps = {120.0 + 0.02 * (k % 1000), 0, 0};
    init.position_ned_m = {10.0 * k, 0, -1000.0 - k};
    init.heading_rad = 0.001 * k;
    const std::size_t i = fleet.add(spec, init);
    Controls c = fleet.controls(i);
    c.aileron = 0.01;
    c.rudder = -0.01;
    fleet.set_controls(i, c);
  }
  return fleet;
}

// advances a fleet frame after frame; every 10 s of flight it starts over, so that it keeps
// flying the same gentle manoeuvre however long the benchmark runs
void fly_frames(benchmark::State& state, Fleet fleet, double frame_s, int steps_per_frame) {
  const Fleet start = fleet;
  const int frames_per_run = static_cast<int>(10 / frame_s);
  int frame = 0;
  for (auto _ : state) {
    if (++frame == frames_per_run) {
      fleet = start;
      frame = 0;
    }
    fleet.advance(frame_s);
    benchmark::DoNotOptimize(fleet.state(0).velocity_body_mps);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(fleet.size()) *
                          steps_per_frame);
}

// one full model step per aircraft: frames of one sub-step (timestep_factor 0), so that each
// step also pays the per-frame work (the air, the sub-step count, the finiteness check)
void BM_AircraftStep(benchmark::State& state) {
  fly_frames(state, a4_fleet(static_cast<int>(state.range(0)), 0), 1.0 / 180, 1);
}
BENCHMARK(BM_AircraftStep)->Arg(1)->Arg(1000);

// the baseline of BM_AircraftStep: the same aircraft and frames, stepped by the plain C
// transcription of the same equations (plain_c_step.hpp); scripts/bench --compare prints the
// ratio of the two
void BM_PlainCStep(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const Fleet fleet = a4_fleet(count, 0);
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = 0;
  const plain_c::Airframe airframe = plain_c::plain_airframe(spec);
  std::vector<plain_c::Aircraft> start;
  for (int k = 0; k < count; ++k) {
    start.push_back(plain_c::plain_aircraft(spec, fleet.state(k), fleet.controls(k)));
  }
  std::vector<plain_c::Aircraft> aircraft = start;
  const double frame_s = 1.0 / 180;
  const int frames_per_run = static_cast<int>(10 / frame_s);
  int frame = 0;
  for (auto _ : state) {
    if (++frame == frames_per_run) {
      aircraft = start;
      frame = 0;
    }
    plain_c::plain_frame(airframe, aircraft.data(), count, frame_s);
    benchmark::DoNotOptimize(aircraft[0].u);
  }
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_PlainCStep)->Arg(1)->Arg(1000);

// the same per sub-step in 60 Hz frames with the default timestep_factor 0.02 /(m/s), which at
// 120-140 m/s gives 3 sub-steps a frame (Fig. 16)
void BM_AircraftSubstepIn60HzFrame(benchmark::State& state) {
  Fleet fleet = a4_fleet(static_cast<int>(state.range(0)), 0.02);
  fly_frames(state, fleet, 1.0 / 60, substeps_per_frame(make_airframe(test::a4_spec()), 130));
}
BENCHMARK(BM_AircraftSubstepIn60HzFrame)->Arg(1)->Arg(1000);

// the standard atmosphere's density, which the fleet looks up only when the altitude has moved
void BM_IsaDensity(benchmark::State& state) {
  double altitude_m = 1000;
  for (auto _ : state) {
    benchmark::DoNotOptimize(isa_density(altitude_m));
    altitude_m += 0.01;
  }
}
BENCHMARK(BM_IsaDensity);

// body rates that vary a little from call to call
Eigen::Vector3d rates_at(int k) {
  return {0.2 + 1e-6 * (k & 255), -0.1, 0.05};
}

// one Heun step of the quaternion kinematics (8.12)-(8.13); returns the matrix (8.10)
Eigen::Matrix3d quaternion_heun_step(Quaternion& q, const Eigen::Vector3d& w, double dt) {
  const Quaternion k0 = quaternion_derivative(q, w);
  const Quaternion predicted = q + dt * k0;
  q += 0.5 * dt * (k0 + quaternion_derivative(predicted, w));
  return dcm_from_quaternion(q);
}

// one orientation update by quaternion
void BM_OrientationQuaternion(benchmark::State& state) {
  Quaternion q = quaternion_from_euler({0.1, 0.2, 0.3});
  const double dt = 1.0 / 180;
  int k = 0;
  for (auto _ : state) {
    const Eigen::Matrix3d c = quaternion_heun_step(q, rates_at(k++), dt);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_OrientationQuaternion);

// the same with the Euler angles a piloted aircraft's displays need (8.14-8.17, atan2 form)
void BM_OrientationQuaternionWithEuler(benchmark::State& state) {
  Quaternion q = quaternion_from_euler({0.1, 0.2, 0.3});
  const double dt = 1.0 / 180;
  int k = 0;
  for (auto _ : state) {
    const Eigen::Matrix3d c = quaternion_heun_step(q, rates_at(k++), dt);
    const EulerAngles e = euler_from_dcm(c);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_OrientationQuaternionWithEuler);

// one Heun step of the gimbal equations (6.1)-(6.3) with the band skip, and the matrix (4.1-4.3)
void BM_OrientationEuler(benchmark::State& state) {
  EulerAngles e{0.1, 0.2, 0.3};
  const double dt = 1.0 / 180;
  int k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d w = rates_at(k++);
    const EulerAngles k0 = euler_rates(e, w);
    const EulerAngles predicted{e.psi_rad + dt * k0.psi_rad, e.theta_rad + dt * k0.theta_rad,
                                e.phi_rad + dt * k0.phi_rad};
    const EulerAngles k1 = euler_rates(predicted, w);
    const double theta_before = e.theta_rad;
    e = {e.psi_rad + 0.5 * dt * (k0.psi_rad + k1.psi_rad),
         e.theta_rad + 0.5 * dt * (k0.theta_rad + k1.theta_rad),
         e.phi_rad + 0.5 * dt * (k0.phi_rad + k1.phi_rad)};
    e.theta_rad = pitch_past_gimbal_band(theta_before, e.theta_rad);
    const Eigen::Matrix3d c = dcm_from_euler(e);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_OrientationEuler);

}  // namespace
}  // namespace disnode::dyn
