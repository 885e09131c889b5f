#pragma once
// Trim of a piloted aircraft for steady, straight flight: wings level, no sideslip, no rates,
// pitch = alpha + gamma at a flight path angle gamma (0: level; > 0 climbing), at a given
// airspeed, altitude and heading.
// Newton's method on the three longitudinal equations U-dot = W-dot = Q-dot = 0 (3.18),
// (3.20), (3.27) in the unknowns alpha, elevator deflection and throttle, with a
// central-difference Jacobian and Eigen's LU solve; the engine runs at the rpm the throttle
// demands (11.1), so rpm-dot = 0 too.

#include "dynamics/aircraft.hpp"
#include "dynamics/error.hpp"
#include "dynamics/model.hpp"

namespace disnode::dyn {

// Largest |alpha| this linear stability-derivative model is trusted with; a trim beyond it is
// taken as being below the model's stall speed.
inline constexpr double kTrimAlphaLimitRad = 0.3;

// A trim that failed; what() gives the aircraft, airspeed, altitude and what was out of range.
class TrimError : public InputError {
 public:
  using InputError::InputError;
};

// The trimmed flight condition.
struct Trim {
  State state;               // velocity (V cos alpha, 0, V sin alpha), attitude (psi, theta, 0)
  Controls controls;         // stick positions and throttle that hold it
  double alpha_rad = 0;      // angle of attack
  double pitch_rad = 0;      // theta = alpha + flight path angle
  double elevator_rad = 0;   // deflection
  int iterations = 0;        // Newton iterations taken
  double residual_mps2 = 0;  // max(|U-dot|, |W-dot|, |Q-dot| * chord) at the solution
};

// Trims an airframe for level flight at airspeed_mps, at position_ned_m (altitude -z) and
// heading_rad, or, with flight_path_rad, for a straight climb (> 0) or descent (< 0) at that
// angle; the description (e.g. "aircraft 3 (type 4)") leads any TrimError message, which says
// which limit stops the trim.
Trim trim_level_flight(const Airframe& airframe, double airspeed_mps,
                       const Eigen::Vector3d& position_ned_m, double heading_rad,
                       const std::string& description, double flight_path_rad = 0);

}  // namespace disnode::dyn
