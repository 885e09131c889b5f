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

// the values of lane type L of four numbers row(i) of each aircraft i of a group, value j number
// j: four numbers an aircraft read at once (one load where they are contiguous) and put into lanes
// by transposed(), four aircraft at a time; a Lanes value joins two such HalfLanes. GCC made the
// gathers of one number at a time (a vmovsd, vmovhpd or vinsert a lane) of lane-by-lane code,
// 3 % slower for either fleet (docs/performance.md)
template <class L, class F>
[[gnu::always_inline]] inline std::array<L, 4> columns_of(F row) {
  const auto four = [&](int i) { return transposed({row(i), row(i + 1), row(i + 2), row(i + 3)}); };
  if constexpr (std::is_same_v<L, HalfLanes>) {
    return four(0);
  } else {
    const std::array<HalfLanes, 4> low = four(0), high = four(4);
    const auto joined = [](HalfLanes a, HalfLanes b) {
      return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
    };
    return {joined(low[0], high[0]), joined(low[1], high[1]), joined(low[2], high[2]),
            joined(low[3], high[3])};
  }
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
  const auto state_columns = [&](auto row) {
    return columns_of<L>([&](int i) { return row(state(i)); });
  };
  const auto in_columns = [&](auto row) {
    return columns_of<L>([&](int i) { return row(in(i)); });
  };
  BatchLanes<L> b;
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
  const auto [down, rpm, density, half_rho_area] = columns_of<L>([&](int i) {
    return HalfLanes{state(i).position_ned_m[2], state(i).rpm, in(i).density_kgpm3,
                     in(i).half_rho_area_kgpm};
  });
  // the quaternion method holds the Euler angles
  b.x = Vars<L>{u, v, w, p, q, r, north, east, down, rpm, q0, q1, q2, q3, L{}, L{}, L{}};
  const auto [lift, drag, side, roll] = in_columns([](const FrameInputs& f) {
    return HalfLanes{f.lift_elevator, f.drag_elevator, f.side_rudder, f.roll_controls_m};
  });
  const auto [pitch, yaw, rpm_desired, engine] = in_columns([](const FrameInputs& f) {
    return HalfLanes{f.pitch_elevator_m, f.yaw_controls_m, f.rpm_desired, f.engine_output_per_rpm};
  });
  b.in = Inputs<L>{density, half_rho_area, engine, lift, drag, side, roll, pitch, yaw, rpm_desired};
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
