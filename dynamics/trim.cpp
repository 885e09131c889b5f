#include "dynamics/trim.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <sstream>

namespace disnode::dyn {
namespace {

constexpr int kMaxIterations = 50;
constexpr double kResidualTolMps2 = 1e-10;  // on U-dot, W-dot and Q-dot * chord
constexpr double kMaxAlphaStepRad = 0.1;    // Newton steps are shortened to this in alpha

// unknowns: alpha (rad), elevator deflection (rad), throttle (0..1, not clamped while solving)
using Unknowns = Eigen::Vector3d;

// the flight to trim for
struct Target {
  double airspeed_mps;
  Eigen::Vector3d position_ned_m;
  double heading_rad, flight_path_rad;
};

// the state and inputs of that flight with these unknowns
struct Condition {
  State state;
  FrameInputs inputs;
};
Condition condition(const Airframe& af, const FrameInputs& air, const Target& target,
                    const Unknowns& x) {
  Condition c;
  const double v = target.airspeed_mps;
  c.state.velocity_body_mps = {v * std::cos(x[0]), 0, v * std::sin(x[0])};
  c.state.euler = {target.heading_rad, x[0] + target.flight_path_rad, 0};
  c.state.attitude = quaternion_from_euler(c.state.euler);
  c.state.position_ned_m = target.position_ned_m;
  c.state.rpm = x[2] * af.max_rpm;
  c.inputs = air;
  set_deflections(af, x[1], 0, 0, c.inputs);
  c.inputs.rpm_desired = c.state.rpm;
  return c;
}

// U-dot, W-dot (m/s^2) and Q-dot * chord (m/s^2), all zero in trim
Eigen::Vector3d residual(const Airframe& af, const Condition& c) {
  const Evaluation ev = evaluate(af, c.inputs, OrientationMethod::quaternion, c.state);
  return {ev.rate.velocity_body_mps[0], ev.rate.velocity_body_mps[2],
          ev.rate.body_rates_rps[1] * af.chord_m};
}

}  // namespace

Trim trim_level_flight(const Airframe& af, double airspeed_mps,
                       const Eigen::Vector3d& position_ned_m, double heading_rad,
                       const std::string& description, double flight_path_rad) {
  const double altitude_m = -position_ned_m[2];
  auto fail = [&](const std::string& what) {
    std::ostringstream out;
    out << description << ": cannot trim for ";
    if (flight_path_rad == 0) {
      out << "level flight";
    } else {
      out << "a flight path of " << flight_path_rad * 180 / std::numbers::pi << " deg";
    }
    out << " at " << airspeed_mps << " m/s, " << altitude_m << " m: " << what;
    return TrimError(out.str());
  };
  if (!(airspeed_mps > 0) || !std::isfinite(airspeed_mps)) throw fail("the airspeed must be > 0");
  if (!(std::abs(flight_path_rad) < std::numbers::pi / 2)) {
    throw fail("the flight path angle must lie within +-90 deg");
  }

  const FrameInputs air = frame_inputs(af, Controls{}, altitude_m);
  const Target target{airspeed_mps, position_ned_m, heading_rad, flight_path_rad};
  auto residual_at = [&](const Unknowns& x) { return residual(af, condition(af, air, target, x)); };

  // Newton iteration with a central-difference Jacobian
  Unknowns x{0.05, 0.0, 0.5};
  const Unknowns step{1e-6, 1e-6, 1e-6};
  Eigen::Vector3d f = residual_at(x);
  int iterations = 0;
  while (f.cwiseAbs().maxCoeff() > kResidualTolMps2) {
    if (++iterations > kMaxIterations || !f.allFinite()) {
      throw fail("Newton's method did not converge (residual " +
                 std::to_string(f.cwiseAbs().maxCoeff()) + " m/s^2)");
    }
    Eigen::Matrix3d jacobian;
    for (int j = 0; j < 3; ++j) {
      Unknowns lo = x, hi = x;
      lo[j] -= step[j];
      hi[j] += step[j];
      jacobian.col(j) = (residual_at(hi) - residual_at(lo)) / (2 * step[j]);
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
    if (!lu.isInvertible()) throw fail("the trim equations are singular (no elevator or engine?)");
    Unknowns dx = -lu.solve(f);
    if (std::abs(dx[0]) > kMaxAlphaStepRad) dx *= kMaxAlphaStepRad / std::abs(dx[0]);
    x += dx;
    f = residual_at(x);
  }

  // the solution must lie where the model and the aircraft can hold it
  std::ostringstream range;
  if (std::abs(x[0]) > kTrimAlphaLimitRad) {
    range << "angle of attack " << x[0] << " rad is beyond the linear range +-"
          << kTrimAlphaLimitRad << " rad (below the model's stall speed?)";
  } else if (std::abs(x[1]) > af.elevator_limit_rad) {
    range << "elevator " << x[1] << " rad is beyond its limit " << af.elevator_limit_rad << " rad";
  } else if (x[2] > 1) {
    range << "throttle " << x[2] << " is above 1: it needs more than the maximum thrust (too "
          << "fast, or too steep a climb)";
  } else if (x[2] < 0) {
    range << "throttle " << x[2] << " is below 0: it needs negative thrust (too steep a descent)";
  }
  if (!range.str().empty()) throw fail(range.str());

  const Condition c = condition(af, air, target, x);
  Trim t;
  t.state = c.state;
  t.alpha_rad = x[0];
  t.pitch_rad = x[0] + flight_path_rad;
  t.elevator_rad = x[1];
  t.controls.elevator = af.elevator_limit_rad > 0 ? x[1] / af.elevator_limit_rad : 0;
  t.controls.throttle = x[2];
  t.iterations = iterations;
  t.residual_mps2 = f.cwiseAbs().maxCoeff();
  return t;
}

}  // namespace disnode::dyn
