#pragma once
// The paper's nondynamic script for autonomous aircraft (section 10): their velocities come
// from the flight record, not from the aerodynamic model. Both scripts are steady coordinated
// turns about the NED down axis, flown with constant body velocity (V, 0, 0) (alpha = beta = 0)
// and constant body rates; position and attitude are propagated by the same kinematics as a
// piloted aircraft. Equations (docs/model.md):
//   turn rate about the vertical   omega = g tan(phi) / V
//   body rates                     (P, Q, R) = omega (-sin gamma, sin phi cos gamma,
//                                                      cos phi cos gamma)
//   status 1, level turn:          bank phi from the record, climb angle gamma = 0,
//                                  load factor 1 / cos(phi)
//   status 2, climbing turn:       bank phi and load factor n from the record; a steady
//                                  climbing turn has n = cos(gamma) / cos(phi), so
//                                  gamma = acos(n cos phi) > 0, needing n cos(phi) <= 1
//                                  (a climb needs less lift than the level turn at that bank)

#include <Eigen/Core>

#include "dynamics/aircraft.hpp"
#include "dynamics/error.hpp"
#include "dynamics/orientation.hpp"

namespace disnode::dyn {

// A flight record whose script cannot be flown (zero airspeed, bank at or past 90 deg, a load
// factor no steady climbing turn has); what() says which and why.
class ScriptError : public InputError {
 public:
  using InputError::InputError;
};

// The constant motion of a scripted aircraft.
struct ScriptedMotion {
  Eigen::Vector3d velocity_body_mps = Eigen::Vector3d::Zero();  // (V, 0, 0)
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();     // P, Q, R
  EulerAngles attitude;                                         // heading, gamma, bank at start
  double turn_rate_rps = 0;                                     // about NED down
  double climb_angle_rad = 0;                                   // gamma
};

// The script of a status-1 or status-2 record: airspeed |velocity_body_mps|, heading, bank_rad
// and (status 2) load_factor; throws ScriptError when it cannot be flown.
ScriptedMotion scripted_turn(const InitialState& initial);

}  // namespace disnode::dyn
