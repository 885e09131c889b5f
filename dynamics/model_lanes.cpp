// advance_frame(): the kernel of dynamics/model_kernel.hpp on kLanes aircraft at a time.

#include "dynamics/model_lanes.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

#include "dynamics/model_kernel.hpp"

namespace disnode::dyn {

using namespace kernel;

namespace {

// a Lanes value of f(0) .. f(kLanes - 1), built in registers
template <class F, std::size_t... I>
[[gnu::always_inline]] inline Lanes lanes_of(F f, std::index_sequence<I...>) {
  return Lanes{f(static_cast<int>(I))...};
}
template <class F>
[[gnu::always_inline]] inline Lanes lanes_of(F f) {
  return lanes_of(f, std::make_index_sequence<kLanes>{});
}

// the lanes of a batch: aircraft i in lane i, the first aircraft again in the spare lanes
struct BatchLanes {
  Vars<Lanes> x;
  Inputs<Lanes> in;
  Lanes h, substeps;
};

[[gnu::always_inline]] inline BatchLanes load(const LaneBatch& batch, double frame_dt_s) {
  const auto from = [&](int i) { return i < batch.count ? i : 0; };
  const auto state = [&](int i) -> const State& { return *batch.states[from(i)]; };
  const auto in = [&](int i) -> const FrameInputs& { return *batch.inputs[from(i)]; };
  BatchLanes b;
  b.x[kU] = lanes_of([&](int i) { return state(i).velocity_body_mps[0]; });
  b.x[kV] = lanes_of([&](int i) { return state(i).velocity_body_mps[1]; });
  b.x[kW] = lanes_of([&](int i) { return state(i).velocity_body_mps[2]; });
  b.x[kP] = lanes_of([&](int i) { return state(i).body_rates_rps[0]; });
  b.x[kQ] = lanes_of([&](int i) { return state(i).body_rates_rps[1]; });
  b.x[kR] = lanes_of([&](int i) { return state(i).body_rates_rps[2]; });
  b.x[kNorth] = lanes_of([&](int i) { return state(i).position_ned_m[0]; });
  b.x[kEast] = lanes_of([&](int i) { return state(i).position_ned_m[1]; });
  b.x[kDown] = lanes_of([&](int i) { return state(i).position_ned_m[2]; });
  b.x[kRpm] = lanes_of([&](int i) { return state(i).rpm; });
  b.x[kQ0] = lanes_of([&](int i) { return state(i).attitude[0]; });
  b.x[kQ1] = lanes_of([&](int i) { return state(i).attitude[1]; });
  b.x[kQ2] = lanes_of([&](int i) { return state(i).attitude[2]; });
  b.x[kQ3] = lanes_of([&](int i) { return state(i).attitude[3]; });
  b.x[kPsi] = b.x[kTheta] = b.x[kPhi] = Lanes{};  // the quaternion method holds the Euler angles
  b.in.density_kgpm3 = lanes_of([&](int i) { return in(i).density_kgpm3; });
  b.in.half_rho_area = lanes_of([&](int i) { return in(i).half_rho_area; });
  b.in.engine_output_per_rpm = lanes_of([&](int i) { return in(i).engine_output_per_rpm; });
  b.in.lift_elevator = lanes_of([&](int i) { return in(i).lift_elevator; });
  b.in.drag_elevator = lanes_of([&](int i) { return in(i).drag_elevator; });
  b.in.side_rudder = lanes_of([&](int i) { return in(i).side_rudder; });
  b.in.roll_controls = lanes_of([&](int i) { return in(i).roll_controls; });
  b.in.pitch_elevator = lanes_of([&](int i) { return in(i).pitch_elevator; });
  b.in.yaw_controls = lanes_of([&](int i) { return in(i).yaw_controls; });
  b.in.rpm_desired = lanes_of([&](int i) { return in(i).rpm_desired; });
  b.substeps = lanes_of([&](int i) { return static_cast<double>(batch.substeps[from(i)]); });
  b.h = frame_dt_s / b.substeps;
  return b;
}

// the aircraft of a batch, out of their lanes
[[gnu::always_inline]] inline void store(const Vars<Lanes>& x, const LaneBatch& batch) {
  for (int i = 0; i < batch.count; ++i) {
    store_lane<OrientationMethod::quaternion>(x, i, *batch.states[i]);
  }
}

}  // namespace

// on x86-64 built for x86-64-v4 (AVX-512: 32 registers, so fewer spills), x86-64-v3 (AVX2) and
// the baseline, the loader picking what the CPU has; elsewhere once (dynamics/lanes.hpp).
// Without contraction all give the same bits.
[[DISNODE_KERNEL_TARGETS]] unsigned advance_frame(const Airframe& airframe, const LaneBatch& batch,
                                                  bool renormalise, double frame_dt_s) {
  assert(batch.count >= 1 && batch.count <= kLanes);
  BatchLanes b = load(batch, frame_dt_s);
  const auto [fewest, most] = std::minmax_element(batch.substeps, batch.substeps + batch.count);
  LaneMask flying = ~LaneMask{};  // every lane: none has stopped at a non-finite step
  for (int step = 0; step < *most; ++step) {
    const Vars<Lanes> next =
        heun_stepped<OrientationMethod::quaternion>(airframe, b.in, renormalise, b.h, b.x);
    const LaneMask finite = all_finite<OrientationMethod::quaternion>(next);
    if (step < *fewest && all_of(finite)) {
      b.x = next;
      continue;
    }
    // a lane keeps its state once its aircraft has had all its sub-steps, or has stopped
    const LaneMask stepping = (static_cast<double>(step) < b.substeps) & flying;
    flying &= finite | ~stepping;
    for_each_var([&](auto k) { b.x[k] = select(stepping & finite, next[k], b.x[k]); });
  }
  store(b.x, batch);
  unsigned stopped = 0;
  for (int i = 0; i < batch.count; ++i) stopped |= lane(flying, i) ? 0u : 1u << i;
  return stopped;
}

}  // namespace disnode::dyn
