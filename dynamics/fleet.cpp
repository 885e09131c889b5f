#include "dynamics/fleet.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

#include "dynamics/error.hpp"
#include "dynamics/model_lanes.hpp"

namespace disnode::dyn {

Fleet::Fleet(FleetOptions options) : options_(options) {}

auto Fleet::kept_in_order() const {
  return [this](std::size_t x, std::size_t y) {
    const Aircraft &ax = aircraft_[x], &ay = aircraft_[y];
    return ax.airframe != ay.airframe ? ax.airframe < ay.airframe : ax.method < ay.method;
  };
}

std::pair<Fleet::Aircraft, Airframe> Fleet::prepared(const AircraftSpec& spec,
                                                     const InitialState& initial,
                                                     OrientationMethod method) {
  Aircraft a;
  a.id = initial.id;
  Airframe airframe = make_airframe(spec);
  a.method = method;

  if (initial.status == FlightStatus::piloted && initial.trim) {
    // trimmed level flight at the initial airspeed, altitude and heading
    const std::string description =
        "aircraft " + std::to_string(initial.id) + " (type " + std::to_string(spec.type) + ")";
    const Trim trim = trim_level_flight(airframe, initial.velocity_body_mps.norm(),
                                        initial.position_ned_m, initial.heading_rad, description);
    a.state = trim.state;
    a.controls = trim.controls;
  } else if (initial.status == FlightStatus::piloted) {
    // the initial state as given, controls and engine at rest
    a.state.velocity_body_mps = initial.velocity_body_mps;
    a.state.body_rates_rps = initial.body_rates_rps;
    a.state.euler = {initial.heading_rad, initial.pitch_rad, initial.roll_rad};
    a.state.attitude = quaternion_from_euler(a.state.euler);
    a.state.position_ned_m = initial.position_ned_m;
  } else {
    // the script's constant body velocity and rates
    const ScriptedMotion script = scripted_turn(initial);
    airframe.scripted = true;
    a.state.velocity_body_mps = script.velocity_body_mps;
    a.state.body_rates_rps = script.body_rates_rps;
    a.state.euler = script.attitude;
    a.state.attitude = quaternion_from_euler(script.attitude);
    a.state.position_ned_m = initial.position_ned_m;
  }
  a.inputs = frame_inputs(airframe, a.controls, -a.state.position_ned_m[2]);
  return {a, airframe};
}

std::size_t Fleet::add(const AircraftSpec& spec, const InitialState& initial,
                       OrientationMethod method) {
  auto [a, airframe] = prepared(spec, initial, method);
  // aircraft of one airframe share it, and sit together in order_
  a.airframe = airframe_index(airframe);
  const std::size_t index = aircraft_.size();
  aircraft_.push_back(a);
  order_.insert(std::upper_bound(order_.begin(), order_.end(), index, kept_in_order()), index);
  return index;
}

void Fleet::restart(std::size_t i, const AircraftSpec& spec, const InitialState& initial) {
  auto [a, airframe] = prepared(spec, initial, aircraft_[i].method);
  a.airframe = airframe_index(airframe);
  aircraft_[i] = a;
  std::stable_sort(order_.begin(), order_.end(), kept_in_order());
}

std::size_t Fleet::airframe_index(const Airframe& airframe) {
  const auto index = static_cast<std::size_t>(
      std::find(airframes_.begin(), airframes_.end(), airframe) - airframes_.begin());
  if (index == airframes_.size()) airframes_.push_back(airframe);
  return index;
}

void Fleet::disable(std::size_t i, const Controls& held) {
  Aircraft& a = aircraft_[i];
  Airframe free = airframes_[a.airframe];
  free.scripted = false;
  a.airframe = airframe_index(free);
  std::stable_sort(order_.begin(), order_.end(), kept_in_order());
  a.state.rpm = 0;
  a.controls = {std::clamp(held.elevator, -1.0, 1.0), std::clamp(held.aileron, -1.0, 1.0),
                std::clamp(held.rudder, -1.0, 1.0), 0.0};
  a.inputs = frame_inputs(airframes_[a.airframe], a.controls, -a.state.position_ned_m[2]);
  a.disabled = true;
}

void Fleet::set_controls(std::size_t i, const Controls& controls) {
  if (!std::isfinite(controls.elevator) || !std::isfinite(controls.aileron) ||
      !std::isfinite(controls.rudder) || !std::isfinite(controls.throttle)) {
    throw InputError("aircraft " + std::to_string(aircraft_[i].id) + ": controls must be finite");
  }
  Aircraft& a = aircraft_[i];
  if (a.disabled) return;
  a.controls = {std::clamp(controls.elevator, -1.0, 1.0), std::clamp(controls.aileron, -1.0, 1.0),
                std::clamp(controls.rudder, -1.0, 1.0), std::clamp(controls.throttle, 0.0, 1.0)};
  dyn::set_controls(airframes_[a.airframe], a.controls, a.inputs);
}

void Fleet::freeze(Aircraft& a) {
  a.freeze_reason = "a step would have made the state non-finite; frozen at the last finite state";
}

void Fleet::touch_down(Aircraft& a) const {
  GroundContact& g = a.ground;
  g.time_s = time_s_;
  g.attitude = a.method == OrientationMethod::quaternion
                   ? euler_from_dcm(dcm_from_quaternion(a.state.attitude.normalized()))
                   : canonical(a.state.euler);
  const Eigen::Matrix3d c = a.method == OrientationMethod::quaternion
                                ? dcm_from_quaternion(a.state.attitude.normalized())
                                : dcm_from_euler(a.state.euler);
  g.descent_rate_mps = (c * a.state.velocity_body_mps).z();
  const bool gentle = g.descent_rate_mps <= kMaxLandingDescentMps &&
                      g.attitude.theta_rad >= kLandingPitchRad[0] &&
                      g.attitude.theta_rad <= kLandingPitchRad[1] &&
                      std::abs(g.attitude.phi_rad) <= kMaxLandingBankRad;
  g.touchdown = gentle ? Touchdown::landed : Touchdown::crashed;

  // at rest on the ground, where it reached it
  a.state.position_ned_m.z() = options_.ground_down_m;
  g.position_ned_m = a.state.position_ned_m;
  a.state.velocity_body_mps.setZero();
  a.state.body_rates_rps.setZero();
}

void Fleet::advance(double frame_dt_s) {
  const bool renormalise = options_.renormalise_quaternion;
  time_s_ += frame_dt_s;  // the time at the frame's end, which a touchdown records

  // once an aircraft's frame is flown, while it is in cache: if its speed ran away it stops where
  // it is; if it reached the ground it stops there
  const auto settle = [&](Aircraft& a) {
    if (a.freeze_reason != nullptr) return;
    if (!(a.state.velocity_body_mps.squaredNorm() <= kRunawaySpeedMps * kRunawaySpeedMps)) {
      static_assert(kRunawaySpeedMps == 1400, "the reason below names the speed");
      a.freeze_reason = "its speed ran away past 1400 m/s; frozen where it was, at rest";
      a.state.velocity_body_mps.setZero();
      a.state.body_rates_rps.setZero();
    } else if (a.state.position_ned_m.z() >= options_.ground_down_m) {
      touch_down(a);
    }
  };

  // one aircraft by itself: the frame's sub-steps at its airspeed (Fig. 16) of heun_step
  const auto fly_alone = [&](Aircraft& a) {
    const Airframe& airframe = airframes_[a.airframe];
    const int n = substeps_per_frame(airframe, a.state.velocity_body_mps.norm());
    const double h = frame_dt_s / n;
    for (int k = 0; k < n; ++k) {
      if (!heun_step(airframe, a.inputs, a.method, renormalise, h, a.state)) {
        freeze(a);
        break;
      }
    }
    settle(a);
  };

  // quaternion-carried aircraft of one airframe fly kLanes at a time; a lone one by itself
  LaneBatch batch;
  std::size_t batch_airframe = 0;
  std::size_t members[kLanes];
  const auto fly_batch = [&] {
    if (batch.count == 1) {
      fly_alone(aircraft_[members[0]]);
    } else if (batch.count > 1) {
      const unsigned stopped =
          advance_frame(airframes_[batch_airframe], batch, renormalise, frame_dt_s);
      for (int k = 0; k < batch.count; ++k) {
        Aircraft& a = aircraft_[members[k]];
        if (stopped >> k & 1) freeze(a);
        settle(a);
      }
    }
    batch.count = 0;
  };

  for (const std::size_t i : order_) {
    Aircraft& a = aircraft_[i];
    if (a.held || a.freeze_reason != nullptr || a.ground.touchdown != Touchdown::none) continue;
    // the air, looked up again once the altitude has moved
    const double altitude_m = -a.state.position_ned_m[2];
    if (std::abs(altitude_m - a.inputs.air_altitude_m) > kAirRefreshAltitudeM) {
      set_air(airframes_[a.airframe], altitude_m, a.inputs);
    }
    if (a.method == OrientationMethod::euler) {
      fly_alone(a);
      continue;
    }
    if (batch.count > 0 && a.airframe != batch_airframe) fly_batch();
    batch_airframe = a.airframe;
    members[batch.count] = i;
    batch.states[batch.count] = &a.state;
    batch.inputs[batch.count] = &a.inputs;
    if (++batch.count == kLanes) fly_batch();
  }
  fly_batch();
}

Snapshot Fleet::snapshot(std::size_t i) const {
  const Aircraft& a = aircraft_[i];
  const FrameInputs& inputs = a.inputs;
  const Airframe& airframe = airframes_[a.airframe];
  const Evaluation ev = evaluate(airframe, inputs, a.method, a.state);

  Snapshot s;
  s.id = a.id;
  s.position_ned_m = a.state.position_ned_m;
  s.velocity_body_mps = a.state.velocity_body_mps;
  s.body_rates_rps = a.state.body_rates_rps;

  // attitude in both forms, whichever the aircraft carries
  Eigen::Matrix3d c;
  if (a.method == OrientationMethod::quaternion) {
    s.attitude = a.state.attitude.normalized();
    c = dcm_from_quaternion(s.attitude);
    s.euler = euler_from_dcm(c);
  } else {
    s.euler = canonical(a.state.euler);
    s.attitude = quaternion_from_euler(s.euler);
    c = dcm_from_euler(s.euler);
  }

  s.alpha_rad = ev.alpha_rad;
  s.beta_rad = ev.beta_rad;
  s.airspeed_mps = ev.airspeed_mps;
  s.rpm = a.state.rpm;
  s.thrust_n = ev.thrust_n;
  if (!airframe.scripted) {
    s.elevator_rad = inputs.elevator_rad;
    s.aileron_rad = inputs.aileron_rad;
    s.rudder_rad = inputs.rudder_rad;
    s.throttle = a.controls.throttle;
  }

  // world velocity and acceleration: d/dt (C v) = C (v-dot + omega x v)
  s.velocity_ned_mps = c * a.state.velocity_body_mps;
  s.acceleration_ned_mps2 =
      c * (ev.rate.velocity_body_mps + a.state.body_rates_rps.cross(a.state.velocity_body_mps));
  s.frozen = a.freeze_reason != nullptr;
  s.touchdown = a.ground.touchdown;
  if (s.touchdown != Touchdown::none) s.acceleration_ned_mps2.setZero();  // held by the ground
  return s;
}

}  // namespace disnode::dyn
