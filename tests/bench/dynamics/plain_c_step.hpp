#pragma once
// The flight model's step written as plain C would write it: one struct of doubles per
// aircraft, one function per equation group, libm's sqrt and atan2, no Eigen, no vector types,
// no intrinsics. It computes the same equations as the library's quaternion step of a jet
// (dynamics/model_kernel.hpp; docs/model.md): forces and moments (3.3)-(3.17), the equations of
// motion (3.18)-(3.28), the quaternion (8.10)-(8.13), position (4.4), jet engine (11.1)-(11.2),
// Heun's step (3.29), and what a frame adds: the air looked up again after 0.1 m of climb (the
// troposphere of the standard atmosphere, all these aircraft fly in), the sub-step count, the
// finiteness check and the ground. It is the baseline BM_AircraftStep is measured against
// (BM_PlainCStep); tests/dynamics/plain_c_step_test.cpp keeps it computing what the library
// computes.

#include <math.h>

#include "dynamics/aircraft.hpp"
#include "dynamics/model.hpp"

namespace disnode::dyn::plain_c {

// the constants of one jet, straight from its specification
struct Airframe {
  double mass, span, chord, area;
  double ixx, iyy, izz, ixz;
  double cl0, cl_alpha, cl_q, cl_alpha_dot, cl_elevator;
  double cd0, cd_alpha, cd_elevator;
  double cy_beta, cy_rudder;
  double croll_beta, croll_p, croll_r, croll_aileron, croll_rudder;
  double cm0, cm_alpha, cm_q, cm_alpha_dot, cm_elevator;
  double cn_beta, cn_p, cn_r, cn_aileron, cn_rudder;
  double mil_thrust, max_rpm, spool_rate, timestep_factor;
};

// one aircraft: its state, its controls and the air it last looked up
struct Aircraft {
  double u, v, w, p, q, r, north, east, down, rpm, q0, q1, q2, q3;
  double elevator, aileron, rudder, rpm_desired;  // rad, rad, rad, rpm
  double air_altitude, density;
  int stopped;  // at the ground, or at a step that would have made the state non-finite
};

inline Airframe plain_airframe(const AircraftSpec& s) {
  const AeroCoefficients& k = s.aero;
  return {s.mass_kg,        s.span_m,       s.chord_m,
          s.area_m2,        s.ixx_kgm2,     s.iyy_kgm2,
          s.izz_kgm2,       s.ixz_kgm2,     k.cl0,
          k.cl_alpha,       k.cl_q,         k.cl_alpha_dot,
          k.cl_elevator,    k.cd0,          k.cd_alpha,
          k.cd_elevator,    k.cy_beta,      k.cy_rudder,
          k.croll_beta,     k.croll_p,      k.croll_r,
          k.croll_aileron,  k.croll_rudder, k.cm0,
          k.cm_alpha,       k.cm_q,         k.cm_alpha_dot,
          k.cm_elevator,    k.cn_beta,      k.cn_p,
          k.cn_r,           k.cn_aileron,   k.cn_rudder,
          s.mil_thrust_n,   s.max_rpm,      s.spool_rate_per_s,
          s.timestep_factor};
}

// density (kg/m^3) of the standard troposphere at a geometric altitude (m)
inline double plain_density(double altitude) {
  const double earth_radius = 6356766.0, gas_constant = 287.05287, g = 9.80665;
  const double h = earth_radius * altitude / (earth_radius + altitude);  // geopotential
  const double temperature = 288.15 - 0.0065 * h;
  const double pressure = 101325.0 * pow(temperature / 288.15, g / (gas_constant * 0.0065));
  return pressure / (gas_constant * temperature);
}

// a library aircraft's state and controls (stick positions in -1..1, throttle 0..1) as a plain one
inline Aircraft plain_aircraft(const AircraftSpec& s, const State& x, const Controls& c) {
  const auto deflection = [](double stick, double limit) {
    return (stick < -1 ? -1 : stick > 1 ? 1 : stick) * fabs(limit);
  };
  Aircraft a{};
  a.u = x.velocity_body_mps[0], a.v = x.velocity_body_mps[1], a.w = x.velocity_body_mps[2];
  a.p = x.body_rates_rps[0], a.q = x.body_rates_rps[1], a.r = x.body_rates_rps[2];
  a.north = x.position_ned_m[0], a.east = x.position_ned_m[1], a.down = x.position_ned_m[2];
  a.rpm = x.rpm;
  a.q0 = x.attitude[0], a.q1 = x.attitude[1], a.q2 = x.attitude[2], a.q3 = x.attitude[3];
  a.elevator = deflection(c.elevator, s.elevator_limit_rad);
  a.aileron = deflection(c.aileron, s.aileron_limit_rad);
  a.rudder = deflection(c.rudder, s.rudder_limit_rad);
  a.rpm_desired = (c.throttle < 0 ? 0 : c.throttle > 1 ? 1 : c.throttle) * s.max_rpm;
  a.air_altitude = -a.down;
  a.density = plain_density(a.air_altitude);
  return a;
}

// the 14 integrated numbers, in the order of Aircraft
struct Vector {
  double x[14];
};

// d/dt of the state x of aircraft a
inline Vector plain_rates(const Airframe& f, const Aircraft& a, const Vector& x) {
  const double g = 9.80665;
  const double u = x.x[0], v = x.x[1], w = x.x[2], p = x.x[3], q = x.x[4], r = x.x[5];
  const double rpm = x.x[9], q0 = x.x[10], q1 = x.x[11], q2 = x.x[12], q3 = x.x[13];
  Vector d;

  // direction cosines (8.10), position (4.4), quaternion rates with drift correction (8.12)-(8.13)
  const double c00 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, c01 = 2 * (q1 * q2 - q0 * q3),
               c02 = 2 * (q0 * q2 + q1 * q3), c10 = 2 * (q1 * q2 + q0 * q3),
               c11 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, c12 = 2 * (q2 * q3 - q0 * q1),
               c20 = 2 * (q1 * q3 - q0 * q2), c21 = 2 * (q2 * q3 + q0 * q1),
               c22 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3;
  d.x[6] = c00 * u + c01 * v + c02 * w;
  d.x[7] = c10 * u + c11 * v + c12 * w;
  d.x[8] = c20 * u + c21 * v + c22 * w;
  const double lambda = 1 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3);
  d.x[10] = -0.5 * (q1 * p + q2 * q + q3 * r) + lambda * q0;
  d.x[11] = 0.5 * (q0 * p + q2 * r - q3 * q) + lambda * q1;
  d.x[12] = 0.5 * (q0 * q + q3 * p - q1 * r) + lambda * q2;
  d.x[13] = 0.5 * (q0 * r + q1 * q - q2 * p) + lambda * q3;

  // airspeed, aerodynamic angles, dynamic pressure
  const double vt = sqrt(u * u + v * v + w * w);
  const double speed_uw = sqrt(u * u + w * w), speed_uv = sqrt(u * u + v * v);
  const double alpha = atan2(w, u), beta = atan2(v, u);
  const double cos_alpha = speed_uw > 0 ? u / speed_uw : 1,
               sin_alpha = speed_uw > 0 ? w / speed_uw : 0;
  const double cos_beta = speed_uv > 0 ? u / speed_uv : 1,
               sin_beta = speed_uv > 0 ? v / speed_uv : 0;
  const double qbar_s = 0.5 * a.density * vt * vt * f.area;
  const double qbar_s_per_v = 0.5 * a.density * vt * f.area;  // Q-bar S / Vt
  const double half_c = 0.5 * f.chord, half_b = 0.5 * f.span;

  // jet thrust (11.2), lift, drag (never negative), side force (3.3)-(3.5), body forces
  // (3.6)-(3.14)
  const double thrust = f.mil_thrust * (rpm / f.max_rpm) * (a.density / 1.225);
  const double lift = qbar_s * (f.cl0 + f.cl_alpha * alpha + f.cl_elevator * a.elevator) +
                      qbar_s_per_v * half_c * f.cl_q * q;
  double drag = qbar_s * (f.cd0 + f.cd_alpha * alpha + f.cd_elevator * a.elevator);
  if (drag < 0) drag = 0;
  const double side = qbar_s * (f.cy_beta * beta + f.cy_rudder * a.rudder);
  const double fx = thrust + lift * sin_alpha - drag * cos_alpha - side * sin_beta;
  const double fy = side * cos_beta;
  const double fz = -lift * cos_alpha - drag * sin_alpha;

  // linear accelerations (3.18)-(3.20) before the alpha-dot lift; then alpha-dot solved from
  // alpha-dot = (U W-dot - W U-dot) / (U^2 + W^2), in which W-dot and U-dot carry it linearly
  const double u_dot = v * r - w * q + g * c20 + fx / f.mass;
  const double v_dot = w * p - u * r + g * c21 + fy / f.mass;
  const double w_dot = u * q - v * p + g * c22 + fz / f.mass;
  const double lift_per_alpha_dot = qbar_s_per_v * half_c * f.cl_alpha_dot;  // N s
  double alpha_dot = 0;
  if (speed_uw > 1e-6) {
    alpha_dot =
        (u * w_dot - w * u_dot) / (speed_uw * speed_uw + lift_per_alpha_dot / f.mass * speed_uw);
  }
  d.x[0] = u_dot + lift_per_alpha_dot * alpha_dot / f.mass * sin_alpha;
  d.x[1] = v_dot;
  d.x[2] = w_dot - lift_per_alpha_dot * alpha_dot / f.mass * cos_alpha;

  // moments (3.9)-(3.11), angular accelerations (3.21)-(3.28)
  const double roll =
      qbar_s * f.span *
          (f.croll_beta * beta + f.croll_aileron * a.aileron + f.croll_rudder * a.rudder) +
      qbar_s_per_v * f.span * half_b * (f.croll_p * p + f.croll_r * r);
  const double pitch =
      qbar_s * f.chord * (f.cm0 + f.cm_alpha * alpha + f.cm_elevator * a.elevator) +
      qbar_s_per_v * f.chord * half_c * (f.cm_q * q + f.cm_alpha_dot * alpha_dot);
  const double yaw =
      qbar_s * f.span * (f.cn_beta * beta + f.cn_aileron * a.aileron + f.cn_rudder * a.rudder) +
      qbar_s_per_v * f.span * half_b * (f.cn_p * p + f.cn_r * r);
  const double l2 = roll + f.ixz * p * q - (f.izz - f.iyy) * q * r;
  const double n1 = yaw - (f.iyy - f.ixx) * p * q - f.ixz * q * r;
  const double det = f.ixx * f.izz - f.ixz * f.ixz;
  d.x[3] = (f.izz * l2 + f.ixz * n1) / det;
  d.x[4] = (pitch - (f.ixx - f.izz) * p * r - f.ixz * (p * p - r * r)) / f.iyy;
  d.x[5] = (f.ixx * n1 + f.ixz * l2) / det;

  // engine spool (11.1)
  d.x[9] = (a.rpm_desired - rpm) * f.spool_rate;
  return d;
}

// one Heun step (3.29) of h seconds; returns 0, leaving the aircraft as it was, when the step
// would make a number of its state non-finite
inline int plain_heun_step(const Airframe& f, Aircraft& a, double h) {
  const Vector x = {
      {a.u, a.v, a.w, a.p, a.q, a.r, a.north, a.east, a.down, a.rpm, a.q0, a.q1, a.q2, a.q3}};
  const Vector k0 = plain_rates(f, a, x);
  Vector predicted;
  for (int i = 0; i < 14; ++i) predicted.x[i] = x.x[i] + h * k0.x[i];
  const Vector k1 = plain_rates(f, a, predicted);
  Vector next;
  for (int i = 0; i < 14; ++i) {
    next.x[i] = x.x[i] + 0.5 * h * (k0.x[i] + k1.x[i]);
    if (!isfinite(next.x[i])) return 0;
  }
  a.u = next.x[0], a.v = next.x[1], a.w = next.x[2];
  a.p = next.x[3], a.q = next.x[4], a.r = next.x[5];
  a.north = next.x[6], a.east = next.x[7], a.down = next.x[8];
  a.rpm = next.x[9];
  a.q0 = next.x[10], a.q1 = next.x[11], a.q2 = next.x[12], a.q3 = next.x[13];
  return 1;
}

// one frame of dt seconds for n aircraft: the air, the sub-steps (Fig. 16), the steps, the ground
inline void plain_frame(const Airframe& f, Aircraft* aircraft, int n, double dt) {
  for (int i = 0; i < n; ++i) {
    Aircraft& a = aircraft[i];
    if (a.stopped) continue;
    if (fabs(-a.down - a.air_altitude) > 0.1) {
      a.air_altitude = -a.down;
      a.density = plain_density(a.air_altitude);
    }
    int substeps = (int)ceil(f.timestep_factor * sqrt(a.u * a.u + a.v * a.v + a.w * a.w));
    if (substeps < 1) substeps = 1;
    for (int k = 0; k < substeps && !a.stopped; ++k)
      a.stopped = !plain_heun_step(f, a, dt / substeps);
    if (a.down >= 0) a.stopped = 1;
  }
}

}  // namespace disnode::dyn::plain_c
