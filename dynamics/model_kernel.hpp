#pragma once
// The flight model written once for a number type T: double for one aircraft (heun_step and
// evaluate, dynamics/model.cpp), Lanes for kLanes aircraft at a time (advance_frame,
// dynamics/model_lanes.cpp). Internal to those two files; the API is dynamics/model.hpp, whose
// comments say what each equation is.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "dynamics/engine.hpp"
#include "dynamics/fast_atan2.hpp"
#include "dynamics/lanes.hpp"
#include "dynamics/model.hpp"
#include "dynamics/orientation.hpp"

namespace disnode::dyn::kernel {

// The numbers one Heun step integrates, as indices into Vars: body velocity, body rates,
// position, engine speed, then the two attitudes; each orientation method integrates its own
// (the quaternion (8.12) or the Euler angles (6.1-6.3)) and holds the other.
enum Var : int {
  kU,
  kV,
  kW,
  kP,
  kQ,
  kR,
  kNorth,
  kEast,
  kDown,
  kRpm,
  kQ0,
  kQ1,
  kQ2,
  kQ3,
  kPsi,
  kTheta,
  kPhi,
  kVarCount
};

// The state of one aircraft (T = double) or of one aircraft per lane (T = Lanes).
template <class T>
using Vars = std::array<T, kVarCount>;

// Calls f(std::integral_constant<int, k>) for every variable k: indices known at compile time,
// so that the compiler keeps a Vars in registers rather than in memory.
template <class F, int... K>
[[gnu::always_inline]] inline void for_each_var(F f, std::integer_sequence<int, K...>) {
  (f(std::integral_constant<int, K>{}), ...);
}
template <class F>
[[gnu::always_inline]] inline void for_each_var(F f) {
  for_each_var(f, std::make_integer_sequence<int, kVarCount>{});
}

// True when method M integrates variable k.
template <OrientationMethod M>
constexpr bool integrates(int k) {
  return k <= kRpm || (M == OrientationMethod::quaternion ? k <= kQ3 : k >= kPsi);
}

inline Vars<double> vars_of(const State& s) {
  return {s.velocity_body_mps[0], s.velocity_body_mps[1],
          s.velocity_body_mps[2], s.body_rates_rps[0],
          s.body_rates_rps[1],    s.body_rates_rps[2],
          s.position_ned_m[0],    s.position_ned_m[1],
          s.position_ned_m[2],    s.rpm,
          s.attitude[0],          s.attitude[1],
          s.attitude[2],          s.attitude[3],
          s.euler.psi_rad,        s.euler.theta_rad,
          s.euler.phi_rad};
}

inline State state_of(const Vars<double>& x) {
  State s;
  s.velocity_body_mps = {x[kU], x[kV], x[kW]};
  s.body_rates_rps = {x[kP], x[kQ], x[kR]};
  s.position_ned_m = {x[kNorth], x[kEast], x[kDown]};
  s.rpm = x[kRpm];
  s.attitude = {x[kQ0], x[kQ1], x[kQ2], x[kQ3]};
  s.euler = {x[kPsi], x[kTheta], x[kPhi]};
  return s;
}

// Writes lane i of x into a state: what method M integrates, leaving the other attitude as it is.
// Field by field, so that the state is not rebuilt and copied.
template <OrientationMethod M, class T>
[[gnu::always_inline]] inline void store_lane(const Vars<T>& x, int i, State& s) {
  s.velocity_body_mps = {lane(x[kU], i), lane(x[kV], i), lane(x[kW], i)};
  s.body_rates_rps = {lane(x[kP], i), lane(x[kQ], i), lane(x[kR], i)};
  s.position_ned_m = {lane(x[kNorth], i), lane(x[kEast], i), lane(x[kDown], i)};
  s.rpm = lane(x[kRpm], i);
  if constexpr (M == OrientationMethod::quaternion) {
    s.attitude = {lane(x[kQ0], i), lane(x[kQ1], i), lane(x[kQ2], i), lane(x[kQ3], i)};
  } else {
    s.euler = {lane(x[kPsi], i), lane(x[kTheta], i), lane(x[kPhi], i)};
  }
}

// What a frame holds constant, per aircraft or per lane (FrameInputs without the bookkeeping).
template <class T>
struct Inputs {
  T density_kgpm3, half_rho_area_kgpm, engine_output_per_rpm;
  T lift_elevator, drag_elevator, side_rudder, roll_controls_m, pitch_elevator_m, yaw_controls_m;
  T rpm_desired;
};

inline Inputs<double> inputs_of(const FrameInputs& in) {
  return {in.density_kgpm3,  in.half_rho_area_kgpm, in.engine_output_per_rpm, in.lift_elevator,
          in.drag_elevator,  in.side_rudder,        in.roll_controls_m,       in.pitch_elevator_m,
          in.yaw_controls_m, in.rpm_desired};
}

// One evaluation of the model, as Evaluation but for number type T.
template <class T>
struct Rates {
  Vars<T> rate{};  // d/dt of every variable; 0 for the attitude the method does not carry
  T airspeed_mps{}, alpha_rad{}, beta_rad{}, alpha_dot_rps{}, thrust_n{};
  std::array<T, 3> force_body_n{}, moment_body_nm{};
};

// The aerodynamic angle in a plane through the body x axis, from U and that plane's cross
// velocity X (W for alpha, V for beta): the speed |(U, X)|, the angle atan(X / U) as ordinary
// flight has it, and its cosine U / |(U, X)| and sine X / |(U, X)|.
template <class V>
struct Plane {
  V speed, angle, cos, sin;
};

// The plane of cross velocity x (V is T, or Pair with both planes of one aircraft).
template <class T, class V>
[[gnu::always_inline]] inline Plane<V> plane_of(T u, T inv_u, V x) {
  const V speed = sqrt_of(u * u + x * x);
  const V inv_speed = 1.0 / speed;
  return {speed, atan_reduced(x * inv_u), u * inv_speed, x * inv_speed};
}

// The planes of alpha and beta. One aircraft computes them side by side in a Pair, which gives
// the bits of computing them one after the other, as kLanes aircraft do.
template <class T>
[[gnu::always_inline]] inline std::array<Plane<T>, 2> planes_of(T u, T inv_u, T w, T v) {
  if constexpr (std::is_same_v<T, double>) {
    const Plane<Pair> both = plane_of(u, inv_u, Pair{w, v});
    return {Plane<T>{both.speed[0], both.angle[0], both.cos[0], both.sin[0]},
            Plane<T>{both.speed[1], both.angle[1], both.cos[1], both.sin[1]}};
  } else {
    return {plane_of(u, inv_u, w), plane_of(u, inv_u, v)};
  }
}

// Sets the rate (8.12)-(8.13) of a quaternion turning at body rates (p, q, r) among the rates.
template <class T>
[[gnu::always_inline]] inline void set_quaternion_rate(const std::array<T, 4>& attitude, T p, T q,
                                                       T r, Vars<T>& rate) {
  const std::array<T, 4> attitude_rate = quaternion_rate(attitude, p, q, r);
  rate[kQ0] = attitude_rate[0];
  rate[kQ1] = attitude_rate[1];
  rate[kQ2] = attitude_rate[2];
  rate[kQ3] = attitude_rate[3];
}

// The rate of change of a state for one orientation method: evaluate() for number type T.
template <OrientationMethod M, class T>
[[gnu::always_inline]] inline Rates<T> rates_of(const Airframe& af, const Inputs<T>& in,
                                                const Vars<T>& s) {
  Rates<T> ev;
  const T u = s[kU], v = s[kV], w = s[kW], p = s[kP], q = s[kQ], r = s[kR];

  // the quaternion's own rate (8.12)-(8.13): one aircraft's first; lanes' last, since its four
  // values held through all of the aerodynamics were spilt to the stack where registers are few
  // (AVX2's sixteen, a HalfLanes value each): the AVX2 fleet 3 % faster, the lone step as it was
  constexpr bool attitude_rate_last =
      M == OrientationMethod::quaternion && !std::is_same_v<T, double>;

  // attitude: body-to-NED matrix row by row, (8.10) or (4.1)-(4.3), and the attitude's own rate
  std::array<T, 9> c;
  if constexpr (M == OrientationMethod::quaternion) {
    const std::array<T, 4> attitude{s[kQ0], s[kQ1], s[kQ2], s[kQ3]};
    c = dcm_rows(attitude);
    if constexpr (!attitude_rate_last) set_quaternion_rate(attitude, p, q, r, ev.rate);
  } else {
    static_assert(std::is_same_v<T, double>, "the Euler method flies one aircraft at a time");
    const EulerAngles e{s[kPsi], s[kTheta], s[kPhi]};
    const Eigen::Matrix3d m = dcm_from_euler(e);
    c = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
    const EulerAngles e_rate = euler_rates(e, {p, q, r});  // (6.1)-(6.3)
    ev.rate[kPsi] = e_rate.psi_rad;
    ev.rate[kTheta] = e_rate.theta_rad;
    ev.rate[kPhi] = e_rate.phi_rad;
  }
  ev.rate[kNorth] = c[0] * u + c[1] * v + c[2] * w;  // (4.4) with (7.1)
  ev.rate[kEast] = c[3] * u + c[4] * v + c[5] * w;
  ev.rate[kDown] = c[6] * u + c[7] * v + c[8] * w;
  const T vt = sqrt_of(u * u + v * v + w * w);
  ev.airspeed_mps = vt;

  // a scripted aircraft keeps its body velocity and rates
  if (af.scripted) {
    if constexpr (attitude_rate_last) {
      set_quaternion_rate({s[kQ0], s[kQ1], s[kQ2], s[kQ3]}, p, q, r, ev.rate);
    }
    return ev;
  }

  // aerodynamic angles: in ordinary flight (U > 0, |W|, |V| <= U tan(pi/8)) both are
  // atan(ratio) from one reciprocal of U; their cosines and sines come from the velocities
  const MaskOf<T> ordinary = (u > 0.0) & (abs_of(w) <= kTanPi8 * u) & (abs_of(v) <= kTanPi8 * u);
  const auto [alpha_plane, beta_plane] = planes_of(u, 1.0 / u, w, v);
  const T speed_uw = alpha_plane.speed, speed_uv = beta_plane.speed;
  T alpha = alpha_plane.angle, beta = beta_plane.angle;
  T cos_alpha = alpha_plane.cos, sin_alpha = alpha_plane.sin;
  T cos_beta = beta_plane.cos, sin_beta = beta_plane.sin;
  if (!all_of(ordinary)) {
    // any other lane: the general atan2; the cosines and sines above hold unless |(U, W)| or
    // |(U, V)| is 0, where that plane's angle is 0 (cosine 1, sine 0)
    for (int i = 0; i < kLaneCount<T>; ++i) {
      if (lane(ordinary, i)) continue;
      const double ui = lane(u, i), vi = lane(v, i), wi = lane(w, i);
      set_lane(alpha, i, fast_atan2(wi, ui));
      set_lane(beta, i, fast_atan2(vi, ui));
      const double uw = lane(speed_uw, i), uv = lane(speed_uv, i);
      if (uw > 0 && uv > 0) continue;
      set_lane(cos_alpha, i, uw > 0 ? ui / uw : 1);
      set_lane(sin_alpha, i, uw > 0 ? wi / uw : 0);
      set_lane(cos_beta, i, uv > 0 ? ui / uv : 1);
      set_lane(sin_beta, i, uv > 0 ? vi / uv : 0);
    }
  }
  ev.alpha_rad = alpha;
  ev.beta_rad = beta;

  // dynamic pressure: Q-bar S, and Q-bar S / Vt for the rate terms
  const T qs = in.half_rho_area_kgpm * vt * vt;
  const T qs_per_v = in.half_rho_area_kgpm * vt;

  // engine: thrust at the current rpm (11.2); k Q-bar S for the controls, k of (3.3) 1 but in a
  // propeller's slipstream
  T qs_tail = qs;
  const T engine_output = s[kRpm] * in.engine_output_per_rpm;
  if (af.propulsion == Propulsion::jet) {
    ev.thrust_n = engine_output;
  } else {
    ev.thrust_n = propeller_thrust_n(engine_output, vt, in.density_kgpm3, af.disc_area_m2);
    const T tail_speed_mps =
        vt + slipstream_increment_mps(ev.thrust_n, vt, in.density_kgpm3, af.disc_area_m2);
    qs_tail = in.half_rho_area_kgpm * tail_speed_mps * tail_speed_mps;
  }
  const AeroCoefficients& k = af.aero;
  const ScaledCoefficients& scaled = af.scaled;

  // Below, alpha and then alpha-dot come last in every sum: they end the longest chains of
  // dependent operations (a division, the arctangent, another division), and what does not
  // depend on them is ready by the time they are.

  // lift, drag and side force without the alpha-dot term (3.3)-(3.5)
  T lift_static = (qs * k.cl0 + qs_per_v * (scaled.lift_q_m * q) + qs_tail * in.lift_elevator) +
                  qs * k.cl_alpha * alpha;
  T drag_linear = (qs * k.cd0 + qs_tail * in.drag_elevator) + qs * k.cd_alpha * alpha;
  // the speed derivatives' terms C_u (Vt - Vref) / Vref, only where the data give them (adding a
  // zero would still change the sign of a zero, and cost time)
  const bool speed_terms = af.inv_speed_reference_per_mps != 0;
  T qs_speed_change{};
  if (speed_terms) {
    qs_speed_change = qs * (vt * af.inv_speed_reference_per_mps - 1.0);
    lift_static += qs_speed_change * k.cl_u;
    drag_linear += qs_speed_change * k.cd_u;
  }
  // (3.4), never negative: CDo + CDa alpha + CDde de is below 0 only far outside the data (an A-4
  // at alpha < -0.1 rad), where a linear fit would push the aircraft forward (a NaN stays NaN)
  const T drag = max_of(drag_linear, T{});
  const T side = qs * (k.cy_beta * beta + in.side_rudder);  // (3.5)

  // body forces (3.6)-(3.8) and totals (3.12)-(3.14) without the alpha-dot term
  const T fx_static =
      (ev.thrust_n - side * sin_beta) + (lift_static * sin_alpha - drag * cos_alpha);
  const T fy = side * cos_beta;
  const T fz_static = -lift_static * cos_alpha - drag * sin_alpha;

  // linear accelerations (3.18)-(3.20) without the alpha-dot term; gravity from (8.10)
  const double inv_m = af.inv_mass_per_kg;
  const T u_dot_static = (v * r - w * q + kGravityMps2 * c[6]) + fx_static * inv_m;
  const T v_dot = w * p - u * r + kGravityMps2 * c[7] + fy * inv_m;
  const T w_dot_static = (u * q - v * p + kGravityMps2 * c[8]) + fz_static * inv_m;

  // alpha-dot = (U W-dot - W U-dot) / (U^2 + W^2), where U-dot and W-dot carry the lift
  // K alpha-dot: U-dot = U-dot_static + (K alpha-dot / m) sin(alpha) and W-dot = W-dot_static -
  // (K alpha-dot / m) cos(alpha), so U W-dot - W U-dot = U W-dot_static - W U-dot_static -
  // K alpha-dot |(U, W)| / m, linear in alpha-dot and solved for it (the divisor does not depend
  // on alpha, so its reciprocal is ready early)
  const T lift_per_alpha_dot = qs_per_v * scaled.lift_alpha_dot_m;
  const T lift_per_alpha_dot_per_m = lift_per_alpha_dot * inv_m;
  const T inv_divisor = 1.0 / (speed_uw * speed_uw + lift_per_alpha_dot_per_m * speed_uw);
  ev.alpha_dot_rps = select(speed_uw > kAlphaDotMinSpeedMps,
                            (u * w_dot_static - w * u_dot_static) * inv_divisor, T{});
  const T lift_dynamic = lift_per_alpha_dot * ev.alpha_dot_rps;  // (3.3), alpha-dot term
  ev.force_body_n = {fx_static + lift_dynamic * sin_alpha, fy,
                     fz_static - lift_dynamic * cos_alpha};
  const T lift_dynamic_per_m = lift_per_alpha_dot_per_m * ev.alpha_dot_rps;
  ev.rate[kU] = u_dot_static + lift_dynamic_per_m * sin_alpha;
  ev.rate[kV] = v_dot;
  ev.rate[kW] = w_dot_static - lift_dynamic_per_m * cos_alpha;

  // moments (3.9)-(3.11), totals (3.15)-(3.17)
  ev.moment_body_nm = {
      qs * (scaled.roll_beta_m * beta + in.roll_controls_m) +
          qs_per_v * (scaled.roll_p_m2 * p + scaled.roll_r_m2 * r),  // (3.9)
      (qs * scaled.pitch_0_m + qs_tail * in.pitch_elevator_m + qs_per_v * (scaled.pitch_q_m2 * q)) +
          qs * scaled.pitch_alpha_m * alpha +
          qs_per_v * scaled.pitch_alpha_dot_m2 * ev.alpha_dot_rps,  // (3.10)
      qs * (scaled.yaw_beta_m * beta + in.yaw_controls_m) +
          qs_per_v * (scaled.yaw_p_m2 * p + scaled.yaw_r_m2 * r)};  // (3.11)
  if (speed_terms) ev.moment_body_nm[1] += qs_speed_change * scaled.pitch_u_m;

  // angular accelerations (3.21)-(3.28) and engine spool (11.1)
  const std::array<T, 3> rate_dot = angular_acceleration(af.inertia, {p, q, r}, ev.moment_body_nm);
  ev.rate[kP] = rate_dot[0];
  ev.rate[kQ] = rate_dot[1];
  ev.rate[kR] = rate_dot[2];
  ev.rate[kRpm] = rpm_rate(s[kRpm], in.rpm_desired, af.spool_rate_per_s);
  if constexpr (attitude_rate_last) {
    set_quaternion_rate({s[kQ0], s[kQ1], s[kQ2], s[kQ3]}, p, q, r, ev.rate);
  }
  return ev;
}

// x + h dx for every variable the method integrates; the others are copied.
template <OrientationMethod M, class T>
[[gnu::always_inline]] inline Vars<T> advanced(const Vars<T>& x, const Vars<T>& dx, T h) {
  Vars<T> out = x;
  for_each_var([&](auto k) {
    if constexpr (integrates<M>(k)) out[k] = x[k] + h * dx[k];
  });
  return out;
}

// Where every variable that method M integrates is finite (a sum is finite only if every term
// is: infinities and NaN propagate; a finite sum past the largest double counts as not finite).
template <OrientationMethod M, class T>
[[gnu::always_inline]] inline MaskOf<T> all_finite(const Vars<T>& x) {
  T sum{};
  for_each_var([&](auto k) {
    if constexpr (integrates<M>(k)) sum += x[k];
  });
  return abs_of(sum) <= std::numeric_limits<double>::max();
}

// The sub-steps of a frame at an airspeed (Fig. 16) as a number of type T: substeps_per_frame(),
// which is this for double.
template <class T>
[[gnu::always_inline]] inline T substeps_of(const Airframe& af, T airspeed_mps) {
  const T n = ceil_of(af.timestep_factor * airspeed_mps);
  const T most = T{} + static_cast<double>(kMaxSubsteps);
  return select(n >= 1.0, select(n >= most, most, n), T{} + 1.0);  // 1 for a NaN
}

// One Heun step (3.29) of h seconds: heun_step() for number type T.
template <OrientationMethod M, class T>
[[gnu::always_inline]] inline Vars<T> heun_stepped(const Airframe& af, const Inputs<T>& in,
                                                   bool renormalise, T h, const Vars<T>& x) {
  // predictor: x* = x + f(x) h; the Euler method's pitch skips the gimbal band
  const Vars<T> rate0 = rates_of<M>(af, in, x).rate;
  Vars<T> predicted = advanced<M>(x, rate0, h);
  if constexpr (M == OrientationMethod::euler) {
    predicted[kTheta] = pitch_past_gimbal_band(x[kTheta], predicted[kTheta]);
  }

  // corrector: x + (f(x) + f(x*)) h / 2
  const Vars<T> rate1 = rates_of<M>(af, in, predicted).rate;
  const T half_h = 0.5 * h;
  Vars<T> out = x;
  for_each_var([&](auto k) {
    if constexpr (integrates<M>(k)) out[k] = x[k] + half_h * (rate0[k] + rate1[k]);
  });
  if constexpr (M == OrientationMethod::euler) {
    out[kTheta] = pitch_past_gimbal_band(x[kTheta], out[kTheta]);
  } else if (renormalise) {
    const T norm2 =
        (out[kQ0] * out[kQ0] + out[kQ1] * out[kQ1]) + (out[kQ2] * out[kQ2] + out[kQ3] * out[kQ3]);
    const T scale = select(norm2 > 0.0, 1.0 / sqrt_of(norm2), T{} + 1.0);
    out[kQ0] *= scale;
    out[kQ1] *= scale;
    out[kQ2] *= scale;
    out[kQ3] *= scale;
  }
  return out;
}

}  // namespace disnode::dyn::kernel
