#include "dynamics/model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "dynamics/engine.hpp"
#include "dynamics/model_kernel.hpp"

namespace disnode::dyn {

using namespace kernel;

Inertia make_inertia(double ixx_kgm2, double iyy_kgm2, double izz_kgm2, double ixz_kgm2) {
  Inertia in;
  in.ixx_kgm2 = ixx_kgm2;
  in.iyy_kgm2 = iyy_kgm2;
  in.izz_kgm2 = izz_kgm2;
  in.ixz_kgm2 = ixz_kgm2;
  in.izz_minus_iyy_kgm2 = izz_kgm2 - iyy_kgm2;
  in.iyy_minus_ixx_kgm2 = iyy_kgm2 - ixx_kgm2;
  const double inv_det = 1 / (ixx_kgm2 * izz_kgm2 - ixz_kgm2 * ixz_kgm2);  // (3.26), (3.28)
  in.ixx_per_det_per_kgm2 = ixx_kgm2 * inv_det;
  in.izz_per_det_per_kgm2 = izz_kgm2 * inv_det;
  in.ixz_per_det_per_kgm2 = ixz_kgm2 * inv_det;
  in.inv_iyy_per_kgm2 = 1 / iyy_kgm2;  // (3.27)
  in.ixx_minus_izz_per_iyy = (ixx_kgm2 - izz_kgm2) * in.inv_iyy_per_kgm2;
  in.ixz_per_iyy = ixz_kgm2 * in.inv_iyy_per_kgm2;
  return in;
}

Airframe make_airframe(const AircraftSpec& spec) {
  assert(spec.mass_kg > 0 && spec.ixx_kgm2 > 0 && spec.iyy_kgm2 > 0 && spec.izz_kgm2 > 0);
  assert(spec.ixx_kgm2 * spec.izz_kgm2 > spec.ixz_kgm2 * spec.ixz_kgm2);
  Airframe a;
  a.propulsion = spec.propulsion;
  a.mass_kg = spec.mass_kg;
  a.inv_mass_per_kg = 1 / spec.mass_kg;
  a.area_m2 = spec.area_m2;
  a.span_m = spec.span_m;
  a.chord_m = spec.chord_m;
  a.inertia = make_inertia(spec.ixx_kgm2, spec.iyy_kgm2, spec.izz_kgm2, spec.ixz_kgm2);
  a.aero = spec.aero;
  const AeroCoefficients& k = spec.aero;
  ScaledCoefficients& scaled = a.scaled;
  const double half_span_m = 0.5 * spec.span_m, half_chord_m = 0.5 * spec.chord_m;
  scaled.lift_q_m = half_chord_m * k.cl_q;
  scaled.lift_alpha_dot_m = half_chord_m * k.cl_alpha_dot;
  scaled.roll_beta_m = a.span_m * k.croll_beta;
  scaled.roll_p_m2 = a.span_m * half_span_m * k.croll_p;
  scaled.roll_r_m2 = a.span_m * half_span_m * k.croll_r;
  scaled.pitch_0_m = a.chord_m * k.cm0;
  scaled.pitch_alpha_m = a.chord_m * k.cm_alpha;
  scaled.pitch_q_m2 = a.chord_m * half_chord_m * k.cm_q;
  scaled.pitch_alpha_dot_m2 = a.chord_m * half_chord_m * k.cm_alpha_dot;
  scaled.yaw_beta_m = a.span_m * k.cn_beta;
  scaled.yaw_p_m2 = a.span_m * half_span_m * k.cn_p;
  scaled.yaw_r_m2 = a.span_m * half_span_m * k.cn_r;
  scaled.pitch_u_m = a.chord_m * k.cm_u;
  a.inv_speed_reference_per_mps = k.speed_reference_mps > 0 ? 1 / k.speed_reference_mps : 0;
  a.mil_thrust_n = spec.mil_thrust_n;
  a.full_thrust_power_w = spec.propeller_efficiency * spec.power_w;
  const double radius_m = 0.5 * spec.propeller_diameter_m;
  a.disc_area_m2 = std::numbers::pi * radius_m * radius_m;
  a.max_rpm = spec.max_rpm;
  a.inv_max_rpm = spec.max_rpm > 0 ? 1 / spec.max_rpm : 0;
  a.spool_rate_per_s = spec.spool_rate_per_s;
  a.timestep_factor = spec.timestep_factor;
  a.elevator_limit_rad = std::abs(spec.elevator_limit_rad);
  a.aileron_limit_rad = std::abs(spec.aileron_limit_rad);
  a.rudder_limit_rad = std::abs(spec.rudder_limit_rad);
  return a;
}

void set_air(const Airframe& airframe, double altitude_m, FrameInputs& in) {
  in.air_altitude_m = altitude_m;
  in.density_kgpm3 = isa_density(altitude_m);
  const double density_ratio = in.density_kgpm3 / kSeaLevelDensityKgpm3;
  // (11.2) is linear in rpm: its value at one rpm
  in.engine_output_per_rpm =
      airframe.propulsion == Propulsion::jet
          ? jet_thrust_n(airframe.mil_thrust_n, airframe.inv_max_rpm, density_ratio)
          : airframe.full_thrust_power_w * airframe.inv_max_rpm * density_ratio;
  in.half_rho_area_kgpm = 0.5 * in.density_kgpm3 * airframe.area_m2;
}

void set_deflections(const Airframe& airframe, double elevator_rad, double aileron_rad,
                     double rudder_rad, FrameInputs& in) {
  in.elevator_rad = elevator_rad;
  in.aileron_rad = aileron_rad;
  in.rudder_rad = rudder_rad;
  const AeroCoefficients& k = airframe.aero;
  in.lift_elevator = k.cl_elevator * elevator_rad;
  in.drag_elevator = k.cd_elevator * elevator_rad;
  in.side_rudder = k.cy_rudder * rudder_rad;
  in.roll_controls_m =
      airframe.span_m * (k.croll_aileron * aileron_rad + k.croll_rudder * rudder_rad);
  in.pitch_elevator_m = airframe.chord_m * k.cm_elevator * elevator_rad;
  in.yaw_controls_m = airframe.span_m * (k.cn_aileron * aileron_rad + k.cn_rudder * rudder_rad);
}

void set_controls(const Airframe& airframe, const Controls& controls, FrameInputs& in) {
  set_deflections(airframe, surface_deflection_rad(controls.elevator, airframe.elevator_limit_rad),
                  surface_deflection_rad(controls.aileron, airframe.aileron_limit_rad),
                  surface_deflection_rad(controls.rudder, airframe.rudder_limit_rad), in);
  in.rpm_desired = std::clamp(controls.throttle, 0.0, 1.0) * airframe.max_rpm;  // (11.1)
}

FrameInputs frame_inputs(const Airframe& airframe, const Controls& controls, double altitude_m) {
  FrameInputs in;
  set_air(airframe, altitude_m, in);
  set_controls(airframe, controls, in);
  return in;
}

namespace {

// evaluate() for one orientation method
template <OrientationMethod M>
Evaluation evaluate_as(const Airframe& airframe, const FrameInputs& inputs, const State& state) {
  const Rates<double> r = rates_of<M>(airframe, inputs_of(inputs), vars_of(state));
  Evaluation ev;
  ev.rate = state_of(r.rate);
  ev.airspeed_mps = r.airspeed_mps;
  ev.alpha_rad = r.alpha_rad;
  ev.beta_rad = r.beta_rad;
  ev.alpha_dot_rps = r.alpha_dot_rps;
  ev.thrust_n = r.thrust_n;
  ev.force_body_n = {r.force_body_n[0], r.force_body_n[1], r.force_body_n[2]};
  ev.moment_body_nm = {r.moment_body_nm[0], r.moment_body_nm[1], r.moment_body_nm[2]};
  return ev;
}

}  // namespace

Evaluation evaluate(const Airframe& airframe, const FrameInputs& inputs, OrientationMethod method,
                    const State& state) {
  return method == OrientationMethod::quaternion
             ? evaluate_as<OrientationMethod::quaternion>(airframe, inputs, state)
             : evaluate_as<OrientationMethod::euler>(airframe, inputs, state);
}

namespace {

// heun_step() for one orientation method, inlined into each clone of heun_step()
template <OrientationMethod M>
[[gnu::always_inline]] inline bool heun_step_as(const Airframe& airframe, const FrameInputs& inputs,
                                                bool renormalise, double dt_s, State& state) {
  const Vars<double> x =
      heun_stepped<M>(airframe, inputs_of(inputs), renormalise, dt_s, vars_of(state));
  if (!all_finite<M>(x)) return false;
  store_lane<M>(x, 0, state);
  return true;
}

}  // namespace

// on x86-64 built for x86-64-v4 (AVX-512: 32 registers, so fewer spills), x86-64-v3 (AVX2) and
// the baseline, the loader picking what the CPU has; elsewhere once (dynamics/lanes.hpp).
// Without contraction all give the same bits.
[[DISNODE_KERNEL_TARGETS]] bool heun_step(const Airframe& airframe, const FrameInputs& inputs,
                                          OrientationMethod method, bool renormalise, double dt_s,
                                          State& state) {
  return method == OrientationMethod::quaternion
             ? heun_step_as<OrientationMethod::quaternion>(airframe, inputs, renormalise, dt_s,
                                                           state)
             : heun_step_as<OrientationMethod::euler>(airframe, inputs, renormalise, dt_s, state);
}

int substeps_per_frame(const Airframe& airframe, double airspeed_mps) {
  return static_cast<int>(substeps_of(airframe, airspeed_mps));
}

}  // namespace disnode::dyn
