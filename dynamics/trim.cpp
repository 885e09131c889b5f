#include "dynamics/trim.hpp"

#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace disnode::dyn {
namespace {

constexpr int kMaxIterations = 50;
constexpr double kResidualTolMps2 = 1e-10;  // on U-dot, W-dot and Q-dot * chord
constexpr double kMaxAlphaStepRad = 0.1;    // Newton steps are shortened to this in alpha

// unknowns: alpha (rad), elevator deflection (rad), throttle (0..1, not clamped while solving)
using Unknowns = Eigen::Vector3d;

// the state and inputs of level flight with these unknowns
struct Condition {
  State state;
  FrameInputs inputs;
};
Condition condition(const Airframe& af, const FrameInputs& air, double airspeed_mps,
                    const Eigen::Vector3d& position_ned_m, double heading_rad, const Unknowns& x) {
  Condition c;
  c.state.velocity_body_mps = {airspeed_mps * std::cos(x[0]), 0, airspeed_mps * std::sin(x[0])};
  c.state.euler = {heading_rad, x[0], 0};
  c.state.attitude = quaternion_from_euler(c.state.euler);
  c.state.position_ned_m = position_ned_m;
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
                       const std::string& description) {
  const double altitude_m = -position_ned_m[2];
  auto fail = [&](const std::string& what) {
    std::ostringstream out;
    out << description << ": cannot trim for level flight at " << airspeed_mps << " m/s, "
        << altitude_m << " m: " << what;
    return TrimError(out.str());
  };
  if (!(airspeed_mps > 0) || !std::isfinite(airspeed_mps)) throw fail("the airspeed must be > 0");

  const FrameInputs air = frame_inputs(af, Controls{}, altitude_m);
  auto residual_at = [&](const Unknowns& x) {
    return residual(af, condition(af, air, airspeed_mps, position_ned_m, heading_rad, x));
  };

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
  } else if (x[2] < 0 || x[2] > 1) {
    range << "throttle " << x[2] << " is outside 0..1";
  }
  if (!range.str().empty()) throw fail(range.str());

  const Condition c = condition(af, air, airspeed_mps, position_ned_m, heading_rad, x);
  Trim t;
  t.state = c.state;
  t.alpha_rad = x[0];
  t.elevator_rad = x[1];
  t.controls.elevator = af.elevator_limit_rad > 0 ? x[1] / af.elevator_limit_rad : 0;
  t.controls.throttle = x[2];
  t.iterations = iterations;
  t.residual_mps2 = f.cwiseAbs().maxCoeff();
  return t;
}

}  // namespace disnode::dyn
