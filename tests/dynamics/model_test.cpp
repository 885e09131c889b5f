// Tests of dynamics/model.hpp: the equations of motion against independent forms, rigid-body
// conservation laws and exact solutions, the order of Heun's method, zero airspeed.

#include "dynamics/model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "dynamics/model_lanes.hpp"
#include "tests/dynamics/a4_spec.hpp"
#include "tests/dynamics/state_bits.hpp"

namespace disnode::dyn {
namespace {

using test::bit_identical;
using test::is_finite;
using test::numbers_of;

// an A-4 with some of everything going on: sideslip, rates, controls, pitched and banked
State busy_state() {
  State s;
  s.velocity_body_mps = {140, 6, 12};
  s.body_rates_rps = {0.2, -0.1, 0.05};
  s.euler = {0.3, 0.15, -0.4};
  s.attitude = quaternion_from_euler(s.euler);
  s.position_ned_m = {0, 0, -2000};
  s.rpm = 6000;
  return s;
}
FrameInputs busy_inputs(const Airframe& af) {
  return frame_inputs(af, Controls{0.1, -0.2, 0.15, 0.7}, 2000);
}

// an airframe with no aerodynamics and no engine: a rigid body under gravity
Airframe rigid_body(double ixx, double iyy, double izz, double ixz) {
  AircraftSpec spec = test::a4_spec();
  spec.aero = AeroCoefficients{};
  spec.mil_thrust_n = 0;
  spec.ixx_kgm2 = ixx, spec.iyy_kgm2 = iyy, spec.izz_kgm2 = izz, spec.ixz_kgm2 = ixz;
  return make_airframe(spec);
}

// flies a state for t_s seconds in steps of dt_s
State fly(const Airframe& af, const FrameInputs& in, State s, double t_s, double dt_s,
          OrientationMethod method = OrientationMethod::quaternion) {
  const int steps = static_cast<int>(std::lround(t_s / dt_s));
  for (int k = 0; k < steps; ++k) heun_step(af, in, method, false, dt_s, s);
  return s;
}

// the inertia matrix of (3.21)-(3.23) (products of inertia with the minus sign of the tensor)
Eigen::Matrix3d inertia_matrix(const Inertia& in) {
  Eigen::Matrix3d i;
  i << in.ixx_kgm2, 0, -in.ixz_kgm2, 0, in.iyy_kgm2, 0, -in.ixz_kgm2, 0, in.izz_kgm2;
  return i;
}

TEST(Model, AngularAccelerationsPutBackIntoTheMomentEquationsGiveTheMoments) {
  // (3.21)-(3.23): L = Ixx P' - Ixz R' + (Izz - Iyy) Q R - Ixz P Q,
  //                M = Iyy Q' + (Ixx - Izz) P R + Ixz (P^2 - R^2),
  //                N = Izz R' - Ixz P' + (Iyy - Ixx) P Q + Ixz Q R
  const Inertia in = make_inertia(10968.6, 35115.7, 39589.9, 1762.6);
  const Eigen::Vector3d w{0.7, -0.4, 0.9}, moments{1.5e4, -3.2e4, 2.1e4};
  const std::array<double, 3> accel =
      angular_acceleration<double>(in, {w[0], w[1], w[2]}, {moments[0], moments[1], moments[2]});
  const Eigen::Vector3d a{accel[0], accel[1], accel[2]};
  const double p = w[0], q = w[1], r = w[2];
  const double l = in.ixx_kgm2 * a[0] - in.ixz_kgm2 * a[2] + (in.izz_kgm2 - in.iyy_kgm2) * q * r -
                   in.ixz_kgm2 * p * q;
  const double m =
      in.iyy_kgm2 * a[1] + (in.ixx_kgm2 - in.izz_kgm2) * p * r + in.ixz_kgm2 * (p * p - r * r);
  const double n = in.izz_kgm2 * a[2] - in.ixz_kgm2 * a[0] + (in.iyy_kgm2 - in.ixx_kgm2) * p * q +
                   in.ixz_kgm2 * q * r;
  constexpr double kMomentTol = 1e-9;  // N m, on moments of 1e4
  EXPECT_NEAR(l, moments[0], kMomentTol);
  EXPECT_NEAR(m, moments[1], kMomentTol);
  EXPECT_NEAR(n, moments[2], kMomentTol);

  // and Euler's equation in vector form, I w' + w x I w = moments, a third path
  const Eigen::Matrix3d i = inertia_matrix(in);
  EXPECT_LT((i * a + w.cross(i * w) - moments).cwiseAbs().maxCoeff(), kMomentTol);
}

TEST(Model, ForcesAndMomentsMatchATrigonometricTranscription) {
  // (3.3)-(3.11) written again with sin and cos of alpha and beta (the model uses the velocity
  // ratios), for an airframe without the alpha-dot terms so that alpha-dot does not enter
  AircraftSpec spec = test::a4_spec();
  spec.aero.cl_alpha_dot = 0;
  spec.aero.cm_alpha_dot = 0;
  const Airframe af = make_airframe(spec);
  const State s = busy_state();
  const FrameInputs in = busy_inputs(af);
  const Evaluation ev = evaluate(af, in, OrientationMethod::quaternion, s);

  const AeroCoefficients& k = spec.aero;
  const double u = s.velocity_body_mps[0], v = s.velocity_body_mps[1], w = s.velocity_body_mps[2];
  const double p = s.body_rates_rps[0], q = s.body_rates_rps[1], r = s.body_rates_rps[2];
  const double vt = std::sqrt(u * u + v * v + w * w);
  const double alpha = std::atan(w / u), beta = std::atan(v / u);
  const double rho = isa(2000).density_kgpm3;
  const double qbar_s = 0.5 * rho * vt * vt * spec.area_m2;
  const double b = spec.span_m, c = spec.chord_m;
  const double de = 0.1 * spec.elevator_limit_rad, da = -0.2 * spec.aileron_limit_rad;
  const double dr = 0.15 * spec.rudder_limit_rad;
  const double lift =
      (k.cl0 + k.cl_alpha * alpha + k.cl_q * q * c / (2 * vt) + k.cl_elevator * de) * qbar_s;
  const double drag = (k.cd0 + k.cd_alpha * alpha + k.cd_elevator * de) * qbar_s;
  const double side = (k.cy_beta * beta + k.cy_rudder * dr) * qbar_s;
  const double thrust = spec.mil_thrust_n * 0.6 * rho / kSeaLevelDensityKgpm3;  // 6000 rpm
  const Eigen::Vector3d force{
      lift * std::sin(alpha) - drag * std::cos(alpha) - side * std::sin(beta) + thrust,
      side * std::cos(beta), -lift * std::cos(alpha) - drag * std::sin(alpha)};
  const Eigen::Vector3d moment{
      (k.croll_beta * beta + k.croll_p * p * b / (2 * vt) + k.croll_r * r * b / (2 * vt) +
       k.croll_aileron * da + k.croll_rudder * dr) *
          qbar_s * b,
      (k.cm0 + k.cm_alpha * alpha + k.cm_q * q * c / (2 * vt) + k.cm_elevator * de) * qbar_s * c,
      (k.cn_beta * beta + k.cn_p * p * b / (2 * vt) + k.cn_r * r * b / (2 * vt) +
       k.cn_aileron * da + k.cn_rudder * dr) *
          qbar_s * b};

  constexpr double kRelTol = 1e-12;
  EXPECT_NEAR(ev.thrust_n, thrust, kRelTol * thrust);
  EXPECT_LT((ev.force_body_n - force).norm(), kRelTol * force.norm());
  EXPECT_LT((ev.moment_body_nm - moment).norm(), kRelTol * moment.norm());

  // (3.18)-(3.20) with the Euler-angle gravity terms of the paper
  const double g = kGravityMps2, th = s.euler.theta_rad, ph = s.euler.phi_rad;
  const Eigen::Vector3d accel{
      v * r - w * q - g * std::sin(th) + force[0] / spec.mass_kg,
      w * p - u * r + g * std::sin(ph) * std::cos(th) + force[1] / spec.mass_kg,
      u * q - v * p + g * std::cos(ph) * std::cos(th) + force[2] / spec.mass_kg};
  constexpr double kAccelTol = 1e-11;  // m/s^2
  EXPECT_LT((ev.rate.velocity_body_mps - accel).cwiseAbs().maxCoeff(), kAccelTol);
}

TEST(Model, SpeedDerivativesAddTheirTermsAboutTheReferenceSpeed) {
  // CLu, CDu, Cmu times (Vt - Vref) / Vref on lift, drag and pitching moment, and nothing else
  AircraftSpec spec = test::a4_spec();
  const Airframe without = make_airframe(spec);
  spec.aero.cl_u = 0.13, spec.aero.cd_u = 0.02, spec.aero.cm_u = -0.05;
  const State s = busy_state();
  const double u = s.velocity_body_mps[0], v = s.velocity_body_mps[1], w = s.velocity_body_mps[2];
  const double vt = std::sqrt(u * u + v * v + w * w), alpha = std::atan(w / u);
  const double qbar_s = 0.5 * isa(2000).density_kgpm3 * vt * vt * spec.area_m2;
  const Evaluation base = evaluate(without, busy_inputs(without), OrientationMethod::quaternion, s);
  for (const double reference_mps : {0.8 * vt, vt, 1.3 * vt}) {
    spec.aero.speed_reference_mps = reference_mps;
    const Airframe with = make_airframe(spec);
    const Evaluation ev = evaluate(with, busy_inputs(with), OrientationMethod::quaternion, s);
    const double change = (vt - reference_mps) / reference_mps;
    const double lift = spec.aero.cl_u * change * qbar_s, drag = spec.aero.cd_u * change * qbar_s;
    // alpha-dot carries part of the lift change into W-dot; compare the forces with it taken out
    const double lift_alpha_dot_n = (ev.alpha_dot_rps - base.alpha_dot_rps) *
                                    spec.aero.cl_alpha_dot * spec.chord_m / (2 * vt) * qbar_s;
    const Eigen::Vector3d force{
        (lift + lift_alpha_dot_n) * std::sin(alpha) - drag * std::cos(alpha), 0,
        -(lift + lift_alpha_dot_n) * std::cos(alpha) - drag * std::sin(alpha)};
    const double pitch = spec.aero.cm_u * change * qbar_s * spec.chord_m +
                         (ev.alpha_dot_rps - base.alpha_dot_rps) * spec.aero.cm_alpha_dot *
                             spec.chord_m * spec.chord_m / (2 * vt) * qbar_s;
    SCOPED_TRACE(testing::Message() << "Vref " << reference_mps);
    constexpr double kTol = 1e-9;  // N, N m: rounding of forces near 1e5
    EXPECT_LT((ev.force_body_n - base.force_body_n - force).cwiseAbs().maxCoeff(),
              kTol * base.force_body_n.norm());
    EXPECT_NEAR(ev.moment_body_nm[1] - base.moment_body_nm[1], pitch,
                kTol * base.moment_body_nm.norm());
    EXPECT_EQ(ev.moment_body_nm[0], base.moment_body_nm[0]);
    EXPECT_EQ(ev.moment_body_nm[2], base.moment_body_nm[2]);
    EXPECT_EQ(ev.force_body_n[1], base.force_body_n[1]);
  }
}

TEST(Model, AlphaDotIsTheKinematicRateOfTheReturnedVelocities) {
  // the closed form must satisfy alpha-dot = (U W-dot - W U-dot) / (U^2 + W^2) exactly
  const Airframe af = make_airframe(test::a4_spec());
  State s = busy_state();
  s.velocity_body_mps = {120, -4, 25};
  s.body_rates_rps = {0.1, 0.6, -0.2};
  const Evaluation ev = evaluate(af, busy_inputs(af), OrientationMethod::quaternion, s);
  const double u = s.velocity_body_mps[0], w = s.velocity_body_mps[2];
  const double u_dot = ev.rate.velocity_body_mps[0], w_dot = ev.rate.velocity_body_mps[2];
  const double kinematic = (u * w_dot - w * u_dot) / (u * u + w * w);
  constexpr double kAlphaDotTol = 1e-12;  // rad/s
  EXPECT_GT(std::abs(ev.alpha_dot_rps), 0.1);
  EXPECT_NEAR(ev.alpha_dot_rps, kinematic, kAlphaDotTol);

  // and the derivative of atan2(W, U) along the rates, by central differences
  const double h = 1e-6;
  const double ahead = std::atan2(w + h * w_dot, u + h * u_dot);
  const double behind = std::atan2(w - h * w_dot, u - h * u_dot);
  constexpr double kDifferenceTol = 1e-7;
  EXPECT_NEAR(ev.alpha_dot_rps, (ahead - behind) / (2 * h), kDifferenceTol);
}

TEST(Model, ZeroAirspeedHasNoAerodynamicsAndOnlyGravity) {
  const Airframe af = make_airframe(test::a4_spec());
  State s;
  s.euler = {0.2, 0.3, -0.5};
  s.attitude = quaternion_from_euler(s.euler);
  s.position_ned_m = {0, 0, -500};
  const Evaluation ev =
      evaluate(af, frame_inputs(af, Controls{1, 1, 1, 0}, 500), OrientationMethod::quaternion, s);
  EXPECT_EQ(ev.force_body_n, Eigen::Vector3d::Zero());
  EXPECT_EQ(ev.moment_body_nm, Eigen::Vector3d::Zero());
  EXPECT_EQ(ev.rate.body_rates_rps, Eigen::Vector3d::Zero());
  const Eigen::Vector3d gravity_body =
      dcm_from_euler(s.euler).transpose() * Eigen::Vector3d(0, 0, kGravityMps2);
  constexpr double kGravityTol = 1e-14;
  EXPECT_LT((ev.rate.velocity_body_mps - gravity_body).cwiseAbs().maxCoeff(), kGravityTol);
}

TEST(Model, QuaternionAndEulerMethodsGiveTheSameRates) {
  const Airframe af = make_airframe(test::a4_spec());
  const State s = busy_state();
  const Evaluation q = evaluate(af, busy_inputs(af), OrientationMethod::quaternion, s);
  const Evaluation e = evaluate(af, busy_inputs(af), OrientationMethod::euler, s);
  constexpr double kTol = 1e-10;
  EXPECT_LT((q.rate.velocity_body_mps - e.rate.velocity_body_mps).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((q.rate.body_rates_rps - e.rate.body_rates_rps).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((q.rate.position_ned_m - e.rate.position_ned_m).cwiseAbs().maxCoeff(), kTol);
}

TEST(Model, TorqueFreeBodyConservesWorldAngularMomentumAndEnergy) {
  // no aerodynamics, no thrust; gravity acts at the centre of gravity and exerts no torque
  const Airframe af = rigid_body(10968.6, 35115.7, 39589.9, 1762.6);
  State s;
  s.body_rates_rps = {0.8, -0.5, 0.3};
  s.attitude = quaternion_from_euler({0.4, -0.2, 0.9});
  s.position_ned_m = {0, 0, -5000};
  const FrameInputs in = frame_inputs(af, Controls{}, 5000);
  const Eigen::Matrix3d inertia = inertia_matrix(af.inertia);
  auto momentum_ned = [&](const State& x) {
    return Eigen::Vector3d(dcm_from_quaternion(x.attitude) * inertia * x.body_rates_rps);
  };
  auto energy = [&](const State& x) {
    return 0.5 * x.body_rates_rps.dot(inertia * x.body_rates_rps);
  };
  const Eigen::Vector3d h0 = momentum_ned(s);
  const double e0 = energy(s);

  // 60 s at 100 Hz; Heun's drift is of order dt^2 (seen: 2.3e-5 and 1.1e-6)
  const State end = fly(af, in, s, 60.0, 0.01);
  constexpr double kMomentumRelTol = 1e-4, kEnergyRelTol = 1e-5;
  EXPECT_LT((momentum_ned(end) - h0).norm(), kMomentumRelTol * h0.norm());
  EXPECT_NEAR(energy(end), e0, kEnergyRelTol * e0);
  // the rates did change: this is not a trivial spin
  EXPECT_GT((end.body_rates_rps - s.body_rates_rps).norm(), 0.1);
  // and the body fell freely, g t and g t^2 / 2, though its velocity is carried in spinning
  // axes, where Heun's phase error turns some of it sideways (seen: 3e-4 of it)
  constexpr double kFallRelTol = 1e-3;
  const Eigen::Vector3d v_ned = dcm_from_quaternion(end.attitude) * end.velocity_body_mps;
  const double fall_speed = kGravityMps2 * 60.0, fall_m = 0.5 * kGravityMps2 * 3600;
  EXPECT_NEAR(v_ned.z(), fall_speed, kFallRelTol * fall_speed);
  EXPECT_LT(std::hypot(v_ned.x(), v_ned.y()), kFallRelTol * fall_speed);
  EXPECT_NEAR(end.position_ned_m.z(), -5000 + fall_m, kFallRelTol * fall_m);
}

TEST(Model, AxisymmetricBodyPrecessesAtTheAnalyticRate) {
  // Ixx = Iyy = I: R stays constant and (P, Q) turns at Omega = (Izz - I) R / I
  const double i = 2000, izz = 3500;
  const Airframe af = rigid_body(i, i, izz, 0);
  State s;
  s.body_rates_rps = {0.3, 0.1, 1.2};
  const FrameInputs in = frame_inputs(af, Controls{}, 0);
  const double omega = (izz - i) * 1.2 / i;
  const double t = 20.0;
  const State end = fly(af, in, s, t, 0.001);
  const double p = 0.3 * std::cos(omega * t) - 0.1 * std::sin(omega * t);
  const double q = 0.3 * std::sin(omega * t) + 0.1 * std::cos(omega * t);
  constexpr double kRateTol = 1e-6;  // rad/s
  EXPECT_NEAR(end.body_rates_rps[0], p, kRateTol);
  EXPECT_NEAR(end.body_rates_rps[1], q, kRateTol);
  EXPECT_NEAR(end.body_rates_rps[2], 1.2, kRateTol);
}

TEST(Model, IntermediateAxisSpinFlipsAndTheOthersDoNot) {
  // Ixx < Iyy < Izz: a spin about y with a small disturbance reverses; about x or z it stays
  const Airframe af = rigid_body(1000, 2000, 3000, 0);
  const FrameInputs in = frame_inputs(af, Controls{}, 0);
  const double spin = 2.0, nudge = 1e-3;
  auto spin_about = [&](int axis) {
    State s;
    s.body_rates_rps = Eigen::Vector3d::Constant(nudge);
    s.body_rates_rps[axis] = spin;
    double lowest = spin;
    for (int k = 0; k < 6000; ++k) {  // 60 s
      s = fly(af, in, s, 0.01, 0.01);
      lowest = std::min(lowest, s.body_rates_rps[axis]);
    }
    return lowest;
  };
  EXPECT_LT(spin_about(1), -0.9 * spin);  // flipped
  EXPECT_GT(spin_about(0), 0.99 * spin);  // stable
  EXPECT_GT(spin_about(2), 0.99 * spin);  // stable
}

TEST(Model, HeunIsSecondOrder) {
  // the error against a fine reference falls by 4 when the step halves
  const Airframe af = make_airframe(test::a4_spec());
  const State s = busy_state();
  const FrameInputs in = busy_inputs(af);
  const double t = 2.0;
  const State reference = fly(af, in, s, t, 1.0 / 6400);
  auto error = [&](double dt) {
    const State x = fly(af, in, s, t, dt);
    return (x.velocity_body_mps - reference.velocity_body_mps).norm() +
           (x.body_rates_rps - reference.body_rates_rps).norm() * 100 +
           (x.position_ned_m - reference.position_ned_m).norm();
  };
  const double coarse = error(1.0 / 50), fine = error(1.0 / 100);
  constexpr double kLowRatio = 3.6, kHighRatio = 4.4;
  EXPECT_GT(coarse / fine, kLowRatio);
  EXPECT_LT(coarse / fine, kHighRatio);
}

TEST(Model, KinematicLoopQuaternionPassesTheVerticalEulerSkipsTheBand) {
  // a rigid body pitching at a constant 0.5 rad/s (P = R = 0 stay 0), 0.3 deg a step, so that
  // step 300 lands on theta = 90 deg: inside the band the Euler method jumps out of
  const Airframe af = rigid_body(1000, 2000, 3000, 0);
  const FrameInputs in = frame_inputs(af, Controls{}, 0);
  const double rate = 0.5, dt = 0.3 * std::numbers::pi / 180 / rate;
  State q, e;
  q.body_rates_rps = e.body_rates_rps = {0, rate, 0};
  Eigen::Matrix3d q_prev = Eigen::Matrix3d::Identity(), e_prev = q_prev;
  int skips = 0;
  double skip_rad = 0, worst_gap_away_rad = 0, max_theta = -1;
  double smallest_turn_rad = 1, largest_turn_rad = 0;
  for (int k = 1; k <= 600; ++k) {  // 180 deg: up, over the vertical, to inverted
    heun_step(af, in, OrientationMethod::quaternion, false, dt, q);
    heun_step(af, in, OrientationMethod::euler, false, dt, e);
    const Eigen::Matrix3d qc = dcm_from_quaternion(q.attitude.normalized());
    const Eigen::Matrix3d ec = dcm_from_euler(e.euler);
    // the quaternion method turns by the same angle every step, vertical or not
    const double turn_rad = rotation_angle_between(q_prev, qc);
    smallest_turn_rad = std::min(smallest_turn_rad, turn_rad);
    largest_turn_rad = std::max(largest_turn_rad, turn_rad);
    const double euler_step = rotation_angle_between(e_prev, ec) - rate * dt;
    if (std::abs(euler_step) > 1e-9) {
      ++skips;
      skip_rad = euler_step;
    }
    if (std::abs(std::abs(e.euler.theta_rad) - std::numbers::pi / 2) > 1 * std::numbers::pi / 180 &&
        skips == 0) {
      worst_gap_away_rad = std::max(worst_gap_away_rad, rotation_angle_between(qc, ec));
    }
    max_theta = std::max(max_theta, euler_from_dcm(qc).theta_rad);
    q_prev = qc;
    e_prev = ec;
  }
  // Heun's phase error on the quaternion is (0.5 rate dt)^3 / 3 a step, 1.2e-8 rad: the
  // quaternion leads the (here exact) Euler angles by 7e-6 rad after 600 steps
  constexpr double kSmoothTolRad = 1e-12, kAgreeTolRad = 1e-5;
  EXPECT_LT(largest_turn_rad - smallest_turn_rad, kSmoothTolRad);
  EXPECT_NEAR(smallest_turn_rad, rate * dt, 2e-8);
  // the quaternion passed through the vertical
  EXPECT_NEAR(max_theta, std::numbers::pi / 2, kAgreeTolRad);
  EXPECT_EQ(skips, 1);     // the Euler method skipped once...
  EXPECT_GT(skip_rad, 0);  // ...forward, by at most the band's width
  EXPECT_LE(skip_rad, 2 * kGimbalBandRad + 1e-12);
  EXPECT_LT(worst_gap_away_rad, kAgreeTolRad);
  // after the skip the two differ by the skip, less the quaternion's lead
  EXPECT_NEAR(
      rotation_angle_between(dcm_from_quaternion(q.attitude.normalized()), dcm_from_euler(e.euler)),
      skip_rad, kAgreeTolRad);
}

// states that take every branch of the model: ordinary flight, sideslip past tan(pi/8), flying
// backwards, straight up, at rest, and a tumble
std::vector<State> states_of_every_kind() {
  std::vector<State> states;
  for (const Eigen::Vector3d& velocity :
       {Eigen::Vector3d{140, 6, 12}, Eigen::Vector3d{120, 70, -5}, Eigen::Vector3d{-30, 2, 4},
        Eigen::Vector3d{0, 0, -50}, Eigen::Vector3d{0, 0, 0}, Eigen::Vector3d{80, -3, 60}}) {
    State s = busy_state();
    s.velocity_body_mps = velocity;
    states.push_back(s);
  }
  states.back().body_rates_rps = {2, -1.5, 0.7};
  states[4].rpm = 0;
  return states;
}

TEST(Model, LanesGiveTheBitsOfSingleSteps) {
  // a jet, and a propeller with a disc (static thrust at rest, slipstream)
  AircraftSpec prop_spec = test::a4_spec();
  prop_spec.propulsion = Propulsion::propeller;
  prop_spec.power_w = 1e6;
  prop_spec.propeller_diameter_m = 3;
  // and a jet with speed derivatives
  AircraftSpec speed_spec = test::a4_spec();
  speed_spec.aero.cl_u = 0.13, speed_spec.aero.cd_u = 0.02, speed_spec.aero.cm_u = -0.05;
  speed_spec.aero.speed_reference_mps = 120;
  const std::vector<State> kinds = states_of_every_kind();
  const double frame_s = 1.0 / 30;
  std::set<int> counts;  // the numbers of sub-steps the frames had
  for (const Airframe& af :
       {make_airframe(test::a4_spec()), make_airframe(prop_spec), make_airframe(speed_spec)}) {
    for (const bool renormalise : {false, true}) {
      // batches of 1 to kLanes aircraft, each with its own controls, and its own number of
      // sub-steps from its airspeed
      for (int count = 1; count <= kLanes; ++count) {
        for (std::size_t first = 0; first < kinds.size(); ++first) {
          State lanes[kLanes], single[kLanes];
          FrameInputs inputs[kLanes];
          LaneBatch batch;
          batch.count = count;
          for (int i = 0; i < count; ++i) {
            lanes[i] = single[i] = kinds[(first + static_cast<std::size_t>(i)) % kinds.size()];
            inputs[i] = frame_inputs(af, Controls{0.1 * i, -0.2, 0.15, 0.25 * i}, 500.0 * i);
            batch.states[i] = &lanes[i];
            batch.inputs[i] = &inputs[i];
          }
          for (int frame = 0; frame < 20; ++frame) {
            advance_frame(af, batch, renormalise, frame_s);
            for (int i = 0; i < count; ++i) {
              const int n = substeps_per_frame(af, single[i].velocity_body_mps.norm());
              counts.insert(n);
              for (int k = 0; k < n; ++k) {
                heun_step(af, inputs[i], OrientationMethod::quaternion, renormalise, frame_s / n,
                          single[i]);
              }
            }
          }
          for (int i = 0; i < count; ++i) {
            const State &x = lanes[i], &y = single[i];
            SCOPED_TRACE(testing::Message()
                         << "lane " << i << " of " << count << ", kind "
                         << (first + static_cast<std::size_t>(i)) % kinds.size());
            EXPECT_EQ(x.velocity_body_mps, y.velocity_body_mps);
            EXPECT_EQ(x.body_rates_rps, y.body_rates_rps);
            EXPECT_EQ(x.attitude, y.attitude);
            EXPECT_EQ(x.position_ned_m, y.position_ned_m);
            EXPECT_EQ(x.rpm, y.rpm);
            EXPECT_TRUE(is_finite(x));
          }
        }
      }
    }
  }
  // lanes of one and of three sub-steps side by side: the kinds' airspeeds of 0 to 50 m/s and of
  // 100 to 141 m/s at 0.02 sub-steps per m/s
  EXPECT_EQ(counts, (std::set<int>{1, 3}));
}

TEST(Model, AStepThatWouldBeNonFiniteLeavesTheStateAsItWas) {
  const Airframe af = make_airframe(test::a4_spec());
  State s = busy_state();
  s.velocity_body_mps[0] = 1e200;  // its square overflows
  const State before = s;
  EXPECT_FALSE(heun_step(af, busy_inputs(af), OrientationMethod::quaternion, false, 0.01, s));
  EXPECT_FALSE(heun_step(af, busy_inputs(af), OrientationMethod::euler, false, 0.01, s));
  EXPECT_TRUE(bit_identical(numbers_of(s), numbers_of(before)));
  State fine = busy_state();
  EXPECT_TRUE(heun_step(af, busy_inputs(af), OrientationMethod::quaternion, false, 0.01, fine));
}

TEST(Model, LanesStopWhereSingleStepsStop) {
  // frames of 100 s, in 1 to 4 sub-steps as their airspeeds of 30 to 141 m/s first give: they
  // diverge, each at its own sub-step
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = 0.025;
  const Airframe af = make_airframe(spec);
  const std::vector<State> kinds = states_of_every_kind();
  constexpr int kCount = 4;
  State lanes[kCount], single[kCount];
  const FrameInputs inputs = busy_inputs(af);
  LaneBatch batch;
  batch.count = kCount;
  for (int i = 0; i < kCount; ++i) {
    lanes[i] = single[i] = kinds[static_cast<std::size_t>(i)];
    batch.states[i] = &lanes[i];
    batch.inputs[i] = &inputs;
  }
  std::set<int> counts;  // the numbers of sub-steps the frames had
  unsigned stopped = 0;
  for (int frame = 0; frame < 50 && stopped == 0; ++frame) {
    stopped = advance_frame(af, batch, false, 100.0);
    unsigned expected = 0;
    for (int i = 0; i < kCount; ++i) {
      const int n = substeps_per_frame(af, single[i].velocity_body_mps.norm());
      counts.insert(n);
      for (int k = 0; k < n; ++k) {
        if (!heun_step(af, inputs, OrientationMethod::quaternion, false, 100.0 / n, single[i])) {
          expected |= 1u << i;
          break;
        }
      }
    }
    EXPECT_EQ(stopped, expected) << "frame " << frame;
    for (int i = 0; i < kCount; ++i) {
      EXPECT_TRUE(bit_identical(numbers_of(lanes[i]), numbers_of(single[i])))
          << "lane " << i << ", frame " << frame;
      EXPECT_TRUE(is_finite(lanes[i]));
    }
  }
  EXPECT_NE(stopped, 0u);        // some aircraft did diverge
  EXPECT_GE(counts.size(), 3u);  // in frames of different numbers of sub-steps
}

TEST(Model, RenormalisationKeepsTheQuaternionUnit) {
  const Airframe af = make_airframe(test::a4_spec());
  State s = busy_state();
  s.attitude *= 1.001;
  heun_step(af, busy_inputs(af), OrientationMethod::quaternion, true, 0.01, s);
  constexpr double kUnitTol = 1e-15;
  EXPECT_NEAR(s.attitude.norm(), 1.0, kUnitTol);
}

TEST(Model, SubstepsGrowWithAirspeed) {
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = 0.02;
  const Airframe af = make_airframe(spec);
  EXPECT_EQ(substeps_per_frame(af, 0.0), 1);
  EXPECT_EQ(substeps_per_frame(af, 49.0), 1);
  EXPECT_EQ(substeps_per_frame(af, 50.5), 2);
  EXPECT_EQ(substeps_per_frame(af, 150.0), 3);
  EXPECT_EQ(substeps_per_frame(af, 1e300), kMaxSubsteps);
  EXPECT_EQ(substeps_per_frame(af, std::nan("")), 1);
}

TEST(Model, StickMapsToDeflectionWithinTheLimits) {
  const Airframe af = make_airframe(test::a4_spec());
  const FrameInputs in = frame_inputs(af, Controls{0.5, -2.0, 1.0, 1.5}, 0);
  EXPECT_DOUBLE_EQ(in.elevator_rad, 0.5 * 0.5236);
  EXPECT_DOUBLE_EQ(in.aileron_rad, -0.5236);
  EXPECT_DOUBLE_EQ(in.rudder_rad, 0.2618);
  EXPECT_DOUBLE_EQ(in.rpm_desired, af.max_rpm);
  // a positive elevator (trailing edge down) gives more lift and a nose-down moment
  State s = busy_state();
  const FrameInputs neutral = frame_inputs(af, Controls{}, 2000);
  const FrameInputs down = frame_inputs(af, Controls{0.5, 0, 0, 0}, 2000);
  const Evaluation a = evaluate(af, neutral, OrientationMethod::quaternion, s);
  const Evaluation b = evaluate(af, down, OrientationMethod::quaternion, s);
  EXPECT_LT(b.force_body_n.z(), a.force_body_n.z());  // lift is along -z
  EXPECT_LT(b.moment_body_nm.y(), a.moment_body_nm.y());
}

}  // namespace
}  // namespace disnode::dyn

namespace disnode::dyn {
namespace {

// The drag of (3.4) with the A-4's derivatives but no lift, side force or thrust, at alpha: the
// body force is then -drag (cos alpha, 0, sin alpha).
double drag_at(double alpha_rad) {
  AircraftSpec spec = test::a4_spec();
  spec.aero.cl0 = spec.aero.cl_alpha = spec.aero.cl_alpha_dot = spec.aero.cl_elevator = 0;
  spec.aero.cl_q = 0;
  const Airframe airframe = make_airframe(spec);
  const FrameInputs inputs = frame_inputs(airframe, {}, 1000);
  State state;
  state.velocity_body_mps = {150 * std::cos(alpha_rad), 0, 150 * std::sin(alpha_rad)};
  const Evaluation ev = evaluate(airframe, inputs, OrientationMethod::quaternion, state);
  const Eigen::Vector3d& f = ev.force_body_n;
  EXPECT_NEAR(f.y(), 0, 1e-9);
  return -(f.x() * std::cos(alpha_rad) + f.z() * std::sin(alpha_rad));
}

TEST(Envelope, DragIsNeverNegative) {
  const Airframe a4 = make_airframe(test::a4_spec());
  const double qbar_s = frame_inputs(a4, {}, 1000).half_rho_area_kgpm * 150 * 150;
  // inside the data: CDo + CDa alpha
  EXPECT_NEAR(drag_at(0.2), qbar_s * (0.03 + 0.3 * 0.2), 1e-9 * qbar_s);
  // below alpha = -0.1 the linear fit would push the aircraft forward: held at 0
  EXPECT_EQ(drag_at(-0.3), 0.0);
  EXPECT_EQ(drag_at(-0.1000001), 0.0);
  EXPECT_GT(drag_at(-0.0999), 0.0);
}

}  // namespace
}  // namespace disnode::dyn
