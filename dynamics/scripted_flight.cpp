#include "dynamics/scripted_flight.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "dynamics/atmosphere.hpp"
#include "dynamics/units.hpp"

namespace disnode::dyn {
namespace {

// the error for aircraft `initial` with a reason
ScriptError script_error(const InitialState& initial, const std::string& reason) {
  std::ostringstream out;
  out << "aircraft " << initial.id << " (status " << static_cast<int>(initial.status)
      << "): cannot fly the scripted turn: " << reason;
  return ScriptError(out.str());
}

}  // namespace

ScriptedMotion scripted_turn(const InitialState& initial) {
  const double airspeed_mps = initial.velocity_body_mps.norm();
  const double bank_rad = initial.bank_rad;
  if (!(airspeed_mps > 0) || !std::isfinite(airspeed_mps)) {
    throw script_error(initial, "the airspeed must be positive");
  }
  if (!(std::abs(bank_rad) < std::numbers::pi / 2)) {
    throw script_error(initial, "the bank must lie strictly between -90 and 90 deg");
  }

  // climb angle: 0 for a level turn, acos(n cos phi) for a climbing one
  double climb_rad = 0;
  if (initial.status == FlightStatus::g_turn) {
    const double n_cos_bank = initial.load_factor * std::cos(bank_rad);
    if (!(initial.load_factor > 0) || !(n_cos_bank <= 1)) {
      std::ostringstream reason;
      reason << "load factor " << initial.load_factor << " at bank " << bank_rad * kDegPerRad
             << " deg: a steady climbing turn needs 0 < n <= 1 / cos(bank) = "
             << 1 / std::cos(bank_rad) << " (the level turn's)";
      throw script_error(initial, reason.str());
    }
    climb_rad = std::acos(n_cos_bank);
  } else if (initial.status != FlightStatus::level_turn) {
    throw script_error(initial, "a piloted aircraft has no script");
  }

  // coordinated turn: omega = g tan(phi) / V about NED down, seen in body axes
  ScriptedMotion m;
  m.turn_rate_rps = kGravityMps2 * std::tan(bank_rad) / airspeed_mps;
  m.climb_angle_rad = climb_rad;
  m.velocity_body_mps = {airspeed_mps, 0, 0};
  m.attitude = {initial.heading_rad, climb_rad, bank_rad};
  m.body_rates_rps = m.turn_rate_rps * Eigen::Vector3d(-std::sin(climb_rad),
                                                       std::sin(bank_rad) * std::cos(climb_rad),
                                                       std::cos(bank_rad) * std::cos(climb_rad));
  return m;
}

}  // namespace disnode::dyn
