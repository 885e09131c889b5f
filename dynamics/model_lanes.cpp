// advance_frame(): the kernel of dynamics/model_kernel.hpp on kLanes aircraft at a time.

#include "dynamics/model_lanes.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>
#include <string_view>
#include <utility>

#include "dynamics/model_kernel.hpp"

namespace disnode::dyn {

using namespace kernel;

namespace {

// a value of lane type L of f(0) .. f(kLaneCount<L> - 1), built in registers
template <class L, class F, std::size_t... I>
[[gnu::always_inline]] inline L lanes_of(F f, std::index_sequence<I...>) {
  return L{f(static_cast<int>(I))...};
}
template <class L, class F>
[[gnu::always_inline]] inline L lanes_of(F f) {
  return lanes_of<L>(f, std::make_index_sequence<kLaneCount<L>>{});
}

// rows[i] of four numbers of aircraft i as four values, lane i of value j number j of rows[i]: a
// 4 x 4 transpose in two rounds of two-source shuffles (unpcklpd and unpckhpd, then vperm2f128 and
// vinsertf128 on AVX2)
[[gnu::always_inline]] inline std::array<HalfLanes, 4> transposed(
    const std::array<HalfLanes, 4>& rows) {
  const HalfLanes t0 = shuffled<0, 4, 2, 6>(rows[0], rows[1]);
  const HalfLanes t1 = shuffled<1, 5, 3, 7>(rows[0], rows[1]);
  const HalfLanes t2 = shuffled<0, 4, 2, 6>(rows[2], rows[3]);
  const HalfLanes t3 = shuffled<1, 5, 3, 7>(rows[2], rows[3]);
  return {shuffled<0, 1, 4, 5>(t0, t2), shuffled<0, 1, 4, 5>(t1, t3), shuffled<2, 3, 6, 7>(t0, t2),
          shuffled<2, 3, 6, 7>(t1, t3)};
}

// the values of numbers row(i) of four aircraft i (transposed())
template <class F>
[[gnu::always_inline]] inline std::array<HalfLanes, 4> columns_of(F row) {
  return transposed({row(0), row(1), row(2), row(3)});
}

// the lanes of a group of a batch: aircraft first + i in lane i, the batch's first aircraft again
// in the spare lanes
template <class L>
struct BatchLanes {
  Vars<L> x;
  Inputs<L> in;
  L h, substeps;
};

template <class L>
[[gnu::always_inline]] inline BatchLanes<L> load(const Airframe& airframe, const LaneBatch& batch,
                                                 int first, double frame_dt_s) {
  const auto from = [&](int i) { return first + i < batch.count ? first + i : 0; };
  const auto state = [&](int i) -> const State& { return *batch.states[from(i)]; };
  const auto in = [&](int i) -> const FrameInputs& { return *batch.inputs[from(i)]; };
  BatchLanes<L> b;
  if constexpr (std::is_same_v<L, HalfLanes>) {
    // four neighbouring numbers of each aircraft read at once (one load where they are
    // contiguous), then transposed: GCC made the gathers of one number at a time (a vmovsd,
    // vmovhpd or vinsertf128 a lane) of the Lanes code below, 3 % slower for the AVX2 fleet
    const auto state_columns = [&](auto row) {
      return columns_of([&](int i) { return row(state(i)); });
    };
    const auto in_columns = [&](auto row) { return columns_of([&](int i) { return row(in(i)); }); };
    const auto [u, v, w, p] = state_columns([](const State& s) {
      return HalfLanes{s.velocity_body_mps[0], s.velocity_body_mps[1], s.velocity_body_mps[2],
                       s.body_rates_rps[0]};
    });
    const auto [q, r, q0, q1] = state_columns([](const State& s) {
      return HalfLanes{s.body_rates_rps[1], s.body_rates_rps[2], s.attitude[0], s.attitude[1]};
    });
    const auto [q2, q3, north, east] = state_columns([](const State& s) {
      return HalfLanes{s.attitude[2], s.attitude[3], s.position_ned_m[0], s.position_ned_m[1]};
    });
    const auto [down, rpm, density, half_rho_area] = columns_of([&](int i) {
      return HalfLanes{state(i).position_ned_m[2], state(i).rpm, in(i).density_kgpm3,
                       in(i).half_rho_area_kgpm};
    });
    b.x = Vars<L>{u, v, w, p, q, r, north, east, down, rpm, q0, q1, q2, q3, L{}, L{}, L{}};
    const auto [lift, drag, side, roll] = in_columns([](const FrameInputs& f) {
      return HalfLanes{f.lift_elevator, f.drag_elevator, f.side_rudder, f.roll_controls_m};
    });
    const auto [pitch, yaw, rpm_desired, engine] = in_columns([](const FrameInputs& f) {
      return HalfLanes{f.pitch_elevator_m, f.yaw_controls_m, f.rpm_desired,
                       f.engine_output_per_rpm};
    });
    b.in =
        Inputs<L>{density, half_rho_area, engine, lift, drag, side, roll, pitch, yaw, rpm_desired};
  } else {
    b.x[kU] = lanes_of<L>([&](int i) { return state(i).velocity_body_mps[0]; });
    b.x[kV] = lanes_of<L>([&](int i) { return state(i).velocity_body_mps[1]; });
    b.x[kW] = lanes_of<L>([&](int i) { return state(i).velocity_body_mps[2]; });
    b.x[kP] = lanes_of<L>([&](int i) { return state(i).body_rates_rps[0]; });
    b.x[kQ] = lanes_of<L>([&](int i) { return state(i).body_rates_rps[1]; });
    b.x[kR] = lanes_of<L>([&](int i) { return state(i).body_rates_rps[2]; });
    b.x[kNorth] = lanes_of<L>([&](int i) { return state(i).position_ned_m[0]; });
    b.x[kEast] = lanes_of<L>([&](int i) { return state(i).position_ned_m[1]; });
    b.x[kDown] = lanes_of<L>([&](int i) { return state(i).position_ned_m[2]; });
    b.x[kRpm] = lanes_of<L>([&](int i) { return state(i).rpm; });
    b.x[kQ0] = lanes_of<L>([&](int i) { return state(i).attitude[0]; });
    b.x[kQ1] = lanes_of<L>([&](int i) { return state(i).attitude[1]; });
    b.x[kQ2] = lanes_of<L>([&](int i) { return state(i).attitude[2]; });
    b.x[kQ3] = lanes_of<L>([&](int i) { return state(i).attitude[3]; });
    b.x[kPsi] = b.x[kTheta] = b.x[kPhi] = L{};  // the quaternion method holds the Euler angles
    b.in.density_kgpm3 = lanes_of<L>([&](int i) { return in(i).density_kgpm3; });
    b.in.half_rho_area_kgpm = lanes_of<L>([&](int i) { return in(i).half_rho_area_kgpm; });
    b.in.engine_output_per_rpm = lanes_of<L>([&](int i) { return in(i).engine_output_per_rpm; });
    b.in.lift_elevator = lanes_of<L>([&](int i) { return in(i).lift_elevator; });
    b.in.drag_elevator = lanes_of<L>([&](int i) { return in(i).drag_elevator; });
    b.in.side_rudder = lanes_of<L>([&](int i) { return in(i).side_rudder; });
    b.in.roll_controls_m = lanes_of<L>([&](int i) { return in(i).roll_controls_m; });
    b.in.pitch_elevator_m = lanes_of<L>([&](int i) { return in(i).pitch_elevator_m; });
    b.in.yaw_controls_m = lanes_of<L>([&](int i) { return in(i).yaw_controls_m; });
    b.in.rpm_desired = lanes_of<L>([&](int i) { return in(i).rpm_desired; });
  }
  // each aircraft's sub-steps at its airspeed |(U, V, W)|, one instruction for all where the
  // scalar rule took a square root, a rounding and their branches an aircraft
  const Vars<L>& x = b.x;
  b.substeps = substeps_of(airframe, sqrt_of(x[kU] * x[kU] + x[kV] * x[kV] + x[kW] * x[kW]));
  b.h = frame_dt_s / b.substeps;
  return b;
}

// advance_frame() for the aircraft first .. first + kLaneCount<L> - 1 of a batch (those it has);
// bit first + i of the result is set when aircraft first + i stopped
template <class L>
[[gnu::always_inline]] inline unsigned advance_group(const Airframe& airframe,
                                                     const LaneBatch& batch, int first,
                                                     bool renormalise, double frame_dt_s) {
  using Mask = MaskOf<L>;
  const int count = std::min(kLaneCount<L>, batch.count - first);
  BatchLanes<L> b = load<L>(airframe, batch, first, frame_dt_s);
  double fewest = lane(b.substeps, 0), most = fewest;  // of the group's aircraft, not spare lanes
  for (int i = 1; i < count; ++i) {
    fewest = std::min(fewest, lane(b.substeps, i));
    most = std::max(most, lane(b.substeps, i));
  }
  Mask flying = ~Mask{};  // every lane: none has stopped at a non-finite step
  for (int step = 0; step < most; ++step) {
    const Vars<L> next =
        heun_stepped<OrientationMethod::quaternion>(airframe, b.in, renormalise, b.h, b.x);
    const Mask finite = all_finite<OrientationMethod::quaternion>(next);
    if (step < fewest && all_of(finite)) {
      b.x = next;
      continue;
    }
    // a lane keeps its state once its aircraft has had all its sub-steps, or has stopped
    const Mask stepping = (static_cast<double>(step) < b.substeps) & flying;
    flying &= finite | ~stepping;
    for_each_var([&](auto k) { b.x[k] = select(stepping & finite, next[k], b.x[k]); });
  }
  // every value written out once, then each aircraft's state read back from there: taking lane i
  // of the values in registers wrote each whole value to the stack again for every lane
  std::array<std::array<double, kLaneCount<L>>, kVarCount> lanes;
  for_each_var([&](auto k) { std::memcpy(lanes[k].data(), &b.x[k], sizeof lanes[k]); });
  unsigned stopped = 0;
  for (int i = 0; i < count; ++i) {
    Vars<double> x;
    for_each_var([&](auto k) { x[k] = lanes[k][i]; });
    store_lane<OrientationMethod::quaternion>(x, 0, *batch.states[first + i]);
    stopped |= lane(flying, i) ? 0u : 1u << (first + i);
  }
  return stopped;
}

// whether this clone flies a batch as two HalfLanes groups: the x86-64-v3 one, whose sixteen
// registers hold half the Lanes values of AVX-512's thirty-two (docs/performance.md)
[[gnu::always_inline]] inline bool in_half_lanes() {
#if !DISNODE_X86_KERNEL
  return false;
#elif defined(DISNODE_KERNEL_ARCH)
  return std::string_view(DISNODE_KERNEL_ARCH) == "x86-64-v3";
#else
  // the loader's pick among the clones, made from the same CPU model data
  return !__builtin_cpu_supports("x86-64-v4") && __builtin_cpu_supports("x86-64-v3");
#endif
}

}  // namespace

// on x86-64 built for x86-64-v4 (AVX-512: 32 registers, so fewer spills), x86-64-v3 (AVX2) and
// the baseline, the loader picking what the CPU has; elsewhere once (dynamics/lanes.hpp).
// Without contraction all give the same bits, and so do one Lanes group and two HalfLanes ones:
// every lane's arithmetic is its own. Flattened, so that every lambda of load() is inlined too.
[[DISNODE_KERNEL_TARGETS, gnu::flatten]] unsigned advance_frame(const Airframe& airframe,
                                                                const LaneBatch& batch,
                                                                bool renormalise,
                                                                double frame_dt_s) {
  assert(batch.count >= 1 && batch.count <= kLanes);
  if (!in_half_lanes()) return advance_group<Lanes>(airframe, batch, 0, renormalise, frame_dt_s);
  unsigned stopped = 0;
  for (int first = 0; first < batch.count; first += kLanes / 2) {
    stopped |= advance_group<HalfLanes>(airframe, batch, first, renormalise, frame_dt_s);
  }
  return stopped;
}

}  // namespace disnode::dyn
