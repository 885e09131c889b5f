#pragma once
// The aerodynamic model of one aircraft: stability-derivative forces and moments (3.3-3.17),
// body-axis equations of motion (3.18-3.28), attitude by quaternion (8.10-8.13) or Euler angles
// (6.1-6.3), position (4.4), engine (11.1-11.2), integrated by Heun's predictor-corrector (3.29).
// Frames and rotation conventions: dynamics/orientation.hpp. All quantities SI, angles radians;
// a dimensional quantity's name ends in its unit (_m, _m2, _kgm2, _per_kgm2, _kgpm, ...), and a
// name without one is dimensionless or says its units beside it.
//
// Choices the paper leaves open (docs/model.md lists them all):
// - alpha-dot: W-dot and U-dot are linear in alpha-dot, and alpha-dot = (U W-dot - W U-dot) /
//   (U^2 + W^2); evaluate() solves the two in closed form, so it needs no earlier derivative and
//   no iteration;
// - alpha = atan2(W, U), beta = atan2(V, U); sin and cos of alpha and beta come from the
//   velocities (W / |(U, W)| ...), not from trigonometric functions;
// - at zero airspeed every aerodynamic term is 0 (they all carry Vt or Vt^2), so a body at rest
//   just falls; below kAlphaDotMinSpeedMps of |(U, W)| alpha-dot is taken as 0.

#include <Eigen/Core>
#include <array>

#include "dynamics/aircraft.hpp"
#include "dynamics/atmosphere.hpp"
#include "dynamics/orientation.hpp"

namespace disnode::dyn {

// How an aircraft carries its attitude: the quaternion method (8.9-8.13) or, for comparison,
// the Euler-angle method (6.1-6.3) with its +-90 deg pitch truncation.
enum class OrientationMethod { quaternion, euler };

// Speed of (U, W) below which alpha-dot is taken as 0.
inline constexpr double kAlphaDotMinSpeedMps = 1e-6;

// Most aero sub-steps per frame, whatever the airspeed (a guard against a runaway state).
inline constexpr int kMaxSubsteps = 1000;

// The integrated state of one aircraft; one Heun step (3.29) advances all of it.
struct State {
  Eigen::Vector3d velocity_body_mps = Eigen::Vector3d::Zero();  // U, V, W
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();     // P, Q, R
  Quaternion attitude{1, 0, 0, 0};  // body to NED; the quaternion method's attitude
  EulerAngles euler;                // the Euler method's attitude; theta may pass +-90 deg
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  double rpm = 0;
};

// Inertia constants of (3.21)-(3.28): the inertias and the quotients the solution needs.
struct Inertia {
  double ixx_kgm2 = 1, iyy_kgm2 = 1, izz_kgm2 = 1, ixz_kgm2 = 0;
  double izz_minus_iyy_kgm2 = 0, iyy_minus_ixx_kgm2 = 0;  // of (3.21) and (3.23)
  // Ixx, Izz and Ixz over the determinant Ixx Izz - Ixz^2 of (3.26) and (3.28)
  double ixx_per_det_per_kgm2 = 1, izz_per_det_per_kgm2 = 1, ixz_per_det_per_kgm2 = 0;
  // 1, Ixx - Izz and Ixz over Iyy, of (3.27)
  double inv_iyy_per_kgm2 = 1, ixx_minus_izz_per_iyy = 0, ixz_per_iyy = 0;
  bool operator==(const Inertia&) const = default;
};

// Inertia constants of a body with these inertias (kg m^2); Ixx Izz > Ixz^2 is the caller's duty.
Inertia make_inertia(double ixx_kgm2, double iyy_kgm2, double izz_kgm2, double ixz_kgm2);

// Body angular acceleration (rad/s^2) for body rates (rad/s) and total moments L, M, N (N m),
// (3.24)-(3.28) with the corrected plus sign of (3.26). T is double or Lanes (dynamics/lanes.hpp).
template <class T>
[[gnu::always_inline]] inline std::array<T, 3> angular_acceleration(
    const Inertia& in, const std::array<T, 3>& rates, const std::array<T, 3>& moments) {
  const T p = rates[0], q = rates[1], r = rates[2];
  const T l2 = moments[0] + (in.ixz_kgm2 * p - in.izz_minus_iyy_kgm2 * r) * q;
  const T n1 = moments[2] - (in.iyy_minus_ixx_kgm2 * p + in.ixz_kgm2 * r) * q;
  return {l2 * in.izz_per_det_per_kgm2 + n1 * in.ixz_per_det_per_kgm2,  // (3.26), corrected sign
          moments[1] * in.inv_iyy_per_kgm2 -
              (in.ixx_minus_izz_per_iyy * p * r + in.ixz_per_iyy * (p - r) * (p + r)),  // (3.27)
          n1 * in.ixx_per_det_per_kgm2 + l2 * in.ixz_per_det_per_kgm2};                 // (3.28)
}

// Stability derivatives of (3.3)-(3.11) with the lengths they are always multiplied by, so that
// a term is Q-bar S or Q-bar S / Vt times one of these times a state variable: the rate and
// alpha-dot derivatives with c/2 or b/2, the moment derivatives with c or b.
struct ScaledCoefficients {
  double lift_q_m = 0, lift_alpha_dot_m = 0;             // c/2 CLq, c/2 CLalpha-dot
  double roll_beta_m = 0, roll_p_m2 = 0, roll_r_m2 = 0;  // b Clbeta, b^2/2 Clp, b^2/2 Clr
  double pitch_0_m = 0, pitch_alpha_m = 0;               // c Cm0, c Cmalpha
  double pitch_q_m2 = 0, pitch_alpha_dot_m2 = 0;         // c^2/2 Cmq, c^2/2 Cmalpha-dot
  double yaw_beta_m = 0, yaw_p_m2 = 0, yaw_r_m2 = 0;     // b Cnbeta, b^2/2 Cnp, b^2/2 Cnr
  double pitch_u_m = 0;                                  // c Cmu
  bool operator==(const ScaledCoefficients&) const = default;
};

// Constants of one aircraft derived once from its specification.
struct Airframe {
  bool scripted = false;  // autonomous: no aerodynamics, constant body velocity and rates
  Propulsion propulsion = Propulsion::jet;
  double mass_kg = 1, inv_mass_per_kg = 1;
  double area_m2 = 0, span_m = 0, chord_m = 0;
  Inertia inertia;
  AeroCoefficients aero;
  ScaledCoefficients scaled;
  // the speed derivatives' 1 / Vref (AeroCoefficients); 0 when the data have none, and then the
  // model computes no speed term at all
  double inv_speed_reference_per_mps = 0;
  double mil_thrust_n = 0;         // jet
  double full_thrust_power_w = 0;  // propeller: eta * P at max_rpm and sea level
  double disc_area_m2 = 0;         // propeller disc, 0 when the diameter is not known
  double max_rpm = 1, inv_max_rpm = 1, spool_rate_per_s = 1, timestep_factor = 0;
  double elevator_limit_rad = 0, aileron_limit_rad = 0, rudder_limit_rad = 0;
  bool operator==(const Airframe&) const = default;
};

// The airframe constants of a specification.
Airframe make_airframe(const AircraftSpec& spec);

// Altitude change (m) after which the fleet looks the air up again; between look-ups the density
// is held (a relative error below 1e-5).
inline constexpr double kAirRefreshAltitudeM = 0.1;

// What one frame holds constant for one aircraft: the air at its altitude and its controls.
struct FrameInputs {
  double air_altitude_m = 0;  // where the air below was looked up
  double density_kgpm3 = kSeaLevelDensityKgpm3;
  double half_rho_area_kgpm = 0;  // rho S / 2, so that Q-bar S = half_rho_area_kgpm Vt^2
  // what the engine gives per rpm in this air (11.2): a jet's thrust (N), a propeller's thrust
  // power eta P rho / rho0 (W)
  double engine_output_per_rpm = 0;
  double elevator_rad = 0, aileron_rad = 0, rudder_rad = 0;
  // the deflections' terms of (3.3)-(3.5) and (3.9)-(3.11): CL_de de, CD_de de, CY_dr dr,
  // b (Cl_da da + Cl_dr dr), c Cm_de de, b (Cn_da da + Cn_dr dr)
  double lift_elevator = 0, drag_elevator = 0, side_rudder = 0;
  double roll_controls_m = 0, pitch_elevator_m = 0, yaw_controls_m = 0;
  double rpm_desired = 0;  // throttle * max_rpm (11.1)
};

// Surface deflection (rad) of a stick position -1..1 (clamped) for a surface limit (rad).
inline double surface_deflection_rad(double stick, double limit_rad) {
  return (stick < -1 ? -1 : stick > 1 ? 1 : stick) * limit_rad;
}

// Sets the air of frame inputs to the standard atmosphere at an altitude (m, positive up).
void set_air(const Airframe& airframe, double altitude_m, FrameInputs& inputs);

// Sets the surface deflections (rad) of frame inputs, and their terms.
void set_deflections(const Airframe& airframe, double elevator_rad, double aileron_rad,
                     double rudder_rad, FrameInputs& inputs);

// Sets the surface deflections and rpm demand of frame inputs from stick and throttle.
void set_controls(const Airframe& airframe, const Controls& controls, FrameInputs& inputs);

// Frame inputs for an airframe flying its controls at an altitude (m, positive up).
FrameInputs frame_inputs(const Airframe& airframe, const Controls& controls, double altitude_m);

// One evaluation of the model: the state's rate of change and what it took to get it.
struct Evaluation {
  State rate;  // d/dt of every state variable
  double airspeed_mps = 0, alpha_rad = 0, beta_rad = 0, alpha_dot_rps = 0;
  double thrust_n = 0;
  Eigen::Vector3d force_body_n = Eigen::Vector3d::Zero();    // FX, FY, FZ (3.12-3.14)
  Eigen::Vector3d moment_body_nm = Eigen::Vector3d::Zero();  // L, M, N (3.15-3.17)
};

// The rate of change of a state: (3.3)-(3.28), (8.12) or (6.1)-(6.3), (4.4), (11.1).
Evaluation evaluate(const Airframe& airframe, const FrameInputs& inputs, OrientationMethod method,
                    const State& state);

// Advances a state by one Heun predictor-corrector step of dt_s seconds (3.29); with
// renormalise the quaternion is scaled back to unit length after the step. Returns false, and
// leaves the state as it was, when the step would make a number of it non-finite.
bool heun_step(const Airframe& airframe, const FrameInputs& inputs, OrientationMethod method,
               bool renormalise, double dt_s, State& state);

// Number of aero sub-steps in one frame at an airspeed (Fig. 16): ceil(timestep_factor * Vt),
// at least 1 and at most kMaxSubsteps.
int substeps_per_frame(const Airframe& airframe, double airspeed_mps);

}  // namespace disnode::dyn
