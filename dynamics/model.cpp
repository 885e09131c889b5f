#include "dynamics/model.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "dynamics/model_kernel.hpp"

namespace disnode::dyn {

using namespace kernel;

Inertia make_inertia(double ixx_kgm2, double iyy_kgm2, double izz_kgm2, double ixz_kgm2) {
  Inertia in;
  in.ixx_kgm2 = ixx_kgm2;
  in.iyy_kgm2 = iyy_kgm2;
  in.izz_kgm2 = izz_kgm2;
  in.ixz_kgm2 = ixz_kgm2;
  in.inv_det = 1 / (ixx_kgm2 * izz_kgm2 - ixz_kgm2 * ixz_kgm2);  // (3.26), (3.28)
  in.inv_iyy = 1 / iyy_kgm2;
  in.izz_minus_iyy = izz_kgm2 - iyy_kgm2;
  in.iyy_minus_ixx = iyy_kgm2 - ixx_kgm2;
  in.ixx_minus_izz = ixx_kgm2 - izz_kgm2;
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
  a.half_span_m = 0.5 * spec.span_m;
  a.half_chord_m = 0.5 * spec.chord_m;
  a.inertia = make_inertia(spec.ixx_kgm2, spec.iyy_kgm2, spec.izz_kgm2, spec.ixz_kgm2);
  a.aero = spec.aero;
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
  in.density_ratio = in.density_kgpm3 / kSeaLevelDensityKgpm3;
  in.half_rho_area = 0.5 * in.density_kgpm3 * airframe.area_m2;
}

void set_controls(const Airframe& airframe, const Controls& controls, FrameInputs& in) {
  in.elevator_rad = surface_deflection_rad(controls.elevator, airframe.elevator_limit_rad);
  in.aileron_rad = surface_deflection_rad(controls.aileron, airframe.aileron_limit_rad);
  in.rudder_rad = surface_deflection_rad(controls.rudder, airframe.rudder_limit_rad);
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

// built for x86-64-v3 (AVX2) and the baseline; the loader picks what the CPU has. Without
// contraction both give the same bits.
[[gnu::target_clones("arch=x86-64-v3", "default")]] void heun_step(const Airframe& airframe,
                                                                   const FrameInputs& inputs,
                                                                   OrientationMethod method,
                                                                   bool renormalise, double dt_s,
                                                                   State& state) {
  const Inputs<double> in = inputs_of(inputs);
  const Vars<double> x = vars_of(state);
  if (method == OrientationMethod::quaternion) {
    constexpr OrientationMethod kMethod = OrientationMethod::quaternion;
    store_lane<kMethod>(heun_stepped<kMethod>(airframe, in, renormalise, dt_s, x), 0, state);
  } else {
    constexpr OrientationMethod kMethod = OrientationMethod::euler;
    store_lane<kMethod>(heun_stepped<kMethod>(airframe, in, renormalise, dt_s, x), 0, state);
  }
}

int substeps_per_frame(const Airframe& airframe, double airspeed_mps) {
  const double n = std::ceil(airframe.timestep_factor * airspeed_mps);  // Fig. 16
  if (!(n >= 1)) return 1;
  return n >= kMaxSubsteps ? kMaxSubsteps : static_cast<int>(n);
}

bool is_finite(const State& s) {
  // a sum is finite only if every term is (inf - inf and nan propagate); summed as a tree
  const Eigen::Vector3d vectors = s.velocity_body_mps + s.body_rates_rps + s.position_ned_m;
  const Eigen::Vector4d attitude =
      s.attitude + Eigen::Vector4d(s.euler.psi_rad, s.euler.theta_rad, s.euler.phi_rad, s.rpm);
  return std::isfinite((vectors[0] + vectors[1]) + (vectors[2] + attitude[0]) +
                       ((attitude[1] + attitude[2]) + attitude[3]));
}

}  // namespace disnode::dyn
