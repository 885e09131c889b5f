#include "dynamics/dead_reckoning.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dynamics/units.hpp"

namespace disnode::dyn {
namespace {

constexpr double kGravityMps2 = 9.80665;

// an exact algorithm against an analytic path, in a world frame near the origin
constexpr double kExactPosTolM = 1e-9;
constexpr double kExactAngleTolRad = 1e-13;
// the same with ECEF-sized coordinates (one ulp of 6.4e6 m is 1e-9 m)
constexpr double kEcefPosTolM = 1e-7;
// matrices against each other and against the quaternion
constexpr double kMatrixTol = 1e-14;
// matrices against a numerical integral (Simpson, 4000 intervals)
constexpr double kQuadratureTol = 1e-11;
// series against long double closed forms; continuity across the series switch (relative)
constexpr double kSeriesTol = 1e-14;
constexpr double kContinuityTol = 1e-12;
// 60 s of q <- q * dq at 60 Hz against q0 * exp(omega t / 2)
constexpr double kRepeatedDriftRad = 1e-11;
constexpr double kRepeatedNormDrift = 1e-12;
// the per-frame track against the closed form over 60 s
constexpr double kTrackPosTolM = 1e-6;
constexpr double kTrackAngleTolRad = 1e-11;

constexpr std::array<DrAlgorithm, 9> kAllAlgorithms = {
    DrAlgorithm::static_, DrAlgorithm::fpw, DrAlgorithm::rpw, DrAlgorithm::rvw, DrAlgorithm::fvw,
    DrAlgorithm::fpb,     DrAlgorithm::rpb, DrAlgorithm::rvb, DrAlgorithm::fvb};

// an ECEF-sized location off the axes
const Eigen::Vector3d kEcefLocation(-2707135.985, -4353750.737, 3781611.558);

// rotation by angle |w| t about w, built by Eigen: the oracle for every orientation
Eigen::Quaterniond exact_rotation(const Eigen::Vector3d& w, double t) {
  if (w.norm() == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
}

Eigen::Quaterniond orientation_of(double yaw_deg, double pitch_deg, double roll_deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_deg * kRadPerDeg, Eigen::Vector3d::UnitX()));
}

// A steady turn in a NED world: heading psi0 + rate t, fixed pitch and roll, body velocity
// v_b + a_b t along fixed body axes. Position integrated by hand with the heading's sin and cos.
struct SteadyTurn {
  double heading0_rad = 0, pitch_rad = 0, roll_rad = 0;
  double turn_rate_rps = 0;  // about the world down axis
  Eigen::Vector3d velocity_body_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_body_mps2 = Eigen::Vector3d::Zero();  // d(v_b)/dt
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();

  Eigen::Quaterniond tilt() const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
  }
  Eigen::Quaterniond orientation(double t) const {
    return Eigen::Quaterniond(
               Eigen::AngleAxisd(heading0_rad + turn_rate_rps * t, Eigen::Vector3d::UnitZ())) *
           tilt();
  }
  // constant body rates: C^T (0, 0, rate) with C = Rz Ry Rx, i.e. (Ry Rx)^T e_z rate
  Eigen::Vector3d body_rates() const {
    return tilt().conjugate() * Eigen::Vector3d(0, 0, turn_rate_rps);
  }
  Eigen::Vector3d position(double t) const {
    const Eigen::Vector3d u0 = tilt() * velocity_body_mps, u1 = tilt() * accel_body_mps2;
    const double w = turn_rate_rps, p0 = heading0_rad, p = heading0_rad + w * t;
    // integrals of cos, sin, tau cos, tau sin of the heading over [0, t]
    const double ic = (std::sin(p) - std::sin(p0)) / w, is = -(std::cos(p) - std::cos(p0)) / w;
    const double itc = t * std::sin(p) / w + (std::cos(p) - std::cos(p0)) / (w * w);
    const double its = -t * std::cos(p) / w + (std::sin(p) - std::sin(p0)) / (w * w);
    return start_m + Eigen::Vector3d(u0.x() * ic - u0.y() * is + u1.x() * itc - u1.y() * its,
                                     u0.x() * is + u0.y() * ic + u1.x() * its + u1.y() * itc,
                                     u0.z() * t + 0.5 * u1.z() * t * t);
  }
  DrKinematics report(DrAlgorithm algorithm) const {
    return {algorithm, start_m, velocity_body_mps, accel_body_mps2, orientation(0), body_rates()};
  }
};

// a 200 m/s climbing turn: 30 deg bank, 5 deg pitch, 3 deg angle of attack
SteadyTurn climbing_turn() {
  SteadyTurn turn;
  turn.heading0_rad = 40 * kRadPerDeg;
  turn.pitch_rad = 5 * kRadPerDeg;
  turn.roll_rad = 30 * kRadPerDeg;
  turn.turn_rate_rps = kGravityMps2 * std::tan(turn.roll_rad) / 200.0;
  turn.velocity_body_mps = {200.0 * std::cos(3 * kRadPerDeg), 0, 200.0 * std::sin(3 * kRadPerDeg)};
  turn.start_m = {100, -200, -3000};
  return turn;
}

// a level turn speeding up along the body x axis
SteadyTurn accelerating_turn() {
  SteadyTurn turn;
  turn.heading0_rad = -70 * kRadPerDeg;
  turn.turn_rate_rps = 0.08;
  turn.velocity_body_mps = {120, 0, 0};
  turn.accel_body_mps2 = {4, 0, 0};
  turn.start_m = {-500, 250, -1500};
  return turn;
}

Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& w, double t) {
  return exact_rotation(w, t).toRotationMatrix();
}

// Simpson integral over [0, t] of f(tau) exp(Omega tau)
template <class Weight>
Eigen::Matrix3d simpson(const Eigen::Vector3d& w, double t, Weight weight) {
  constexpr int n = 4000;
  const double h = t / n;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int i = 0; i <= n; ++i) {
    const double tau = i * h;
    const double c = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += (c * weight(tau)) * rotation_matrix(w, tau);
  }
  return sum * (h / 3.0);
}

double relative_difference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / b.norm();
}

TEST(DeadReckoningMatrices, DrMatrixIsTheTransposedRotation) {
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.05, 0.1, 0.3), Eigen::Vector3d(-2, 0.5, 1),
                                   Eigen::Vector3d(0, 0, 1e-3)}) {
    for (double t : {0.01, 0.7, 3.0, 40.0, -2.5}) {
      // R(t) = DR R0 with R world-to-body; C(t) = C0 exp(Omega t) body-to-world
      EXPECT_LT((dr_matrix(w, t) - rotation_matrix(w, t).transpose()).norm(), kMatrixTol);
      EXPECT_LT(rotation_increment(w, t).angularDistance(exact_rotation(w, t)), kExactAngleTolRad);
    }
  }
}

TEST(DeadReckoningMatrices, R1AndR2AreIntegralsOfTheRotation) {
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.05, 0.1, 0.3), Eigen::Vector3d(-1.2, 0.4, 0.9),
                                   Eigen::Vector3d(1e-4, 0, 0)}) {
    const double t = 3.0;
    EXPECT_LT(relative_difference(r1_matrix(w, t), simpson(w, t, [](double) { return 1.0; })),
              kQuadratureTol);
    EXPECT_LT(relative_difference(r2_matrix(w, t), simpson(w, t, [](double tau) { return tau; })),
              kQuadratureTol);
  }
}

TEST(DeadReckoningMatrices, ZeroRateLimitsAreExact) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const double t = 2.5;
  EXPECT_EQ(dr_matrix(zero, t), Eigen::Matrix3d::Identity());
  EXPECT_EQ(r1_matrix(zero, t), t * Eigen::Matrix3d::Identity());
  EXPECT_EQ(r2_matrix(zero, t), 0.5 * t * t * Eigen::Matrix3d::Identity());
  EXPECT_EQ(rotation_increment(zero, t).coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

// closed forms in long double, where the cancellation near beta = 0.05 still leaves 1e-14
Eigen::Matrix3d long_double_closed_form(const Eigen::Vector3d& w, double t, int which) {
  using L = long double;
  const L m = std::sqrt(static_cast<L>(w.squaredNorm())), b = m * t;
  const L c = std::cos(b), s = std::sin(b);
  L ww_coef = 0, i_coef = 0, skew_coef = 0;
  if (which == 0) {  // DR
    ww_coef = (1 - c) / (m * m), i_coef = c, skew_coef = -s / m;
  } else if (which == 1) {  // R1
    ww_coef = (b - s) / (m * m * m), i_coef = s / m, skew_coef = (1 - c) / (m * m);
  } else {  // R2
    ww_coef = (b * b / 2 - c - b * s + 1) / (m * m * m * m), i_coef = (c + b * s - 1) / (m * m);
    skew_coef = (s - b * c) / (m * m * m);
  }
  Eigen::Matrix3d skew;
  skew << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return static_cast<double>(ww_coef) * (w * w.transpose()) +
         static_cast<double>(i_coef) * Eigen::Matrix3d::Identity() +
         static_cast<double>(skew_coef) * skew;
}

TEST(DeadReckoningSeries, MatchesClosedFormsInLongDouble) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double t = 2.0;
  for (double beta : {0.05, 0.2, 0.4999}) {
    const Eigen::Vector3d w = (beta / t) * axis;
    EXPECT_LT(relative_difference(dr_matrix(w, t), long_double_closed_form(w, t, 0)), kSeriesTol);
    EXPECT_LT(relative_difference(r1_matrix(w, t), long_double_closed_form(w, t, 1)), kSeriesTol);
    EXPECT_LT(relative_difference(r2_matrix(w, t), long_double_closed_form(w, t, 2)), kSeriesTol);
  }
}

// the jump at beta = b0 between the linear extrapolations from either side
template <class F>
double jump_at(double b0, F f) {
  using Value = decltype(f(b0));
  const double d = 1e-7 * b0;
  const Value left = 2.0 * f(b0 - d) - f(b0 - 2 * d);
  const Value right = 2.0 * f(b0 + d) - f(b0 + 2 * d);
  return (left - right).norm() / f(b0).norm();
}

TEST(DeadReckoningSeries, ContinuousAcrossTheSwitch) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double t = 2.0;
  const auto rates = [&](double beta) { return Eigen::Vector3d((beta / t) * axis); };
  const double s = kDrSeriesSwitch;
  EXPECT_LT(jump_at(s, [&](double b) { return dr_matrix(rates(b), t); }), kContinuityTol);
  EXPECT_LT(jump_at(s, [&](double b) { return r1_matrix(rates(b), t); }), kContinuityTol);
  EXPECT_LT(jump_at(s, [&](double b) { return r2_matrix(rates(b), t); }), kContinuityTol);
  // the quaternion switches where beta/2 crosses the switch
  EXPECT_LT(jump_at(2 * s, [&](double b) { return rotation_increment(rates(b), t).coeffs(); }),
            kContinuityTol);

  // and the RVB displacement built from them (from the origin: ECEF-sized locations would
  // only measure their own rounding)
  DrKinematics k{DrAlgorithm::rvb, Eigen::Vector3d::Zero(), {200, 3, -5}, {1, 2, 3}};
  const auto position = [&](double b) {
    k.body_rates_rps = rates(b);
    return dead_reckon(k, t).location_ecef_m;
  };
  EXPECT_LT(jump_at(s, position), kContinuityTol);
}

TEST(DeadReckoningSeries, ZeroRateLimitIsContinuousForAllNine) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double t = 4.0;
  for (DrAlgorithm algorithm : kAllAlgorithms) {
    DrKinematics k{
        algorithm, kEcefLocation, {150, -20, 8}, {2, -1, 0.5}, orientation_of(30, 10, -20)};
    const DrPose at_zero = dead_reckon(k, t);
    for (double rate : {1e-2, 1e-4, 1e-6, 1e-9, 1e-15, 1e-200, 0.0}) {
      k.body_rates_rps = rate * axis;
      const DrPose pose = dead_reckon(k, t);
      ASSERT_TRUE(pose.location_ecef_m.allFinite() && pose.orientation.coeffs().allFinite());
      // the motion changes by O(rate t) of itself and no more
      const double scale = (at_zero.location_ecef_m - kEcefLocation).norm() + 1.0;
      EXPECT_LE((pose.location_ecef_m - at_zero.location_ecef_m).norm(),
                2.0 * rate * t * scale + kEcefPosTolM)
          << static_cast<int>(algorithm) << " rate " << rate;
      EXPECT_LE(orientation_error_rad(pose.orientation, at_zero.orientation), rate * t * 1.000001);
    }
  }
}

TEST(DeadReckoningQuaternion, RepeatedMultiplicationMatchesClosedFormFor60s) {
  const Eigen::Vector3d w(0.05, 0.1, 0.3);
  const double h = 1.0 / 60.0;
  const Eigen::Quaterniond q0 = orientation_of(20, 10, 5);
  const Eigen::Quaterniond dq = rotation_increment(w, h);
  Eigen::Quaterniond q = q0;
  double worst_angle = 0, worst_angle_vs_eigen = 0;
  for (int k = 1; k <= 3600; ++k) {
    q = q * dq;
    const double t = k * h;
    worst_angle = std::max(worst_angle, orientation_error_rad(q, q0 * rotation_increment(w, t)));
    worst_angle_vs_eigen =
        std::max(worst_angle_vs_eigen, q.angularDistance(q0 * exact_rotation(w, t)));
  }
  const double norm_drift = std::abs(q.norm() - 1.0);
  std::printf(
      "60 s at 60 Hz of q <- q * dq: drift %.2e rad from q0 * exp(w t/2) (%.2e from Eigen's "
      "AngleAxis), |q| - 1 = %.2e\n",
      worst_angle, worst_angle_vs_eigen, norm_drift);
  EXPECT_LT(worst_angle, kRepeatedDriftRad);
  EXPECT_LT(worst_angle_vs_eigen, kRepeatedDriftRad);
  EXPECT_LT(norm_drift, kRepeatedNormDrift);
}

TEST(DeadReckoningAlgorithms, StaticStaysPut) {
  const DrKinematics k{DrAlgorithm::static_,       kEcefLocation,  {100, 0, 0}, {1, 1, 1},
                       orientation_of(10, 20, 30), {0.1, 0.2, 0.3}};
  const DrPose pose = dead_reckon(k, 17.0);
  EXPECT_EQ(pose.location_ecef_m, kEcefLocation);
  EXPECT_LT(orientation_error_rad(pose.orientation, k.orientation), kExactAngleTolRad);
}

TEST(DeadReckoningAlgorithms, FpwIsAStraightLineWithFixedAttitude) {
  const Eigen::Vector3d v(120, -35, 4);
  const DrKinematics k{DrAlgorithm::fpw,           kEcefLocation,  v, {5, 5, 5},
                       orientation_of(10, 20, 30), {0.1, 0.2, 0.3}};
  for (double t : {0.5, 5.0, 60.0}) {
    const DrPose pose = dead_reckon(k, t);
    EXPECT_LT((pose.location_ecef_m - (kEcefLocation + v * t)).norm(), kEcefPosTolM);
    EXPECT_LT(orientation_error_rad(pose.orientation, k.orientation), kExactAngleTolRad);
  }
}

TEST(DeadReckoningAlgorithms, RpwIsAStraightLineWhileRotating) {
  const Eigen::Vector3d v(120, -35, 4), w(0.05, 0.1, 0.3);
  const DrKinematics k{
      DrAlgorithm::rpw, kEcefLocation, v, {5, 5, 5}, orientation_of(10, 20, 30), w};
  for (double t : {0.5, 5.0, 60.0}) {
    const DrPose pose = dead_reckon(k, t);
    EXPECT_LT((pose.location_ecef_m - (kEcefLocation + v * t)).norm(), kEcefPosTolM);
    EXPECT_LT(orientation_error_rad(pose.orientation, k.orientation * exact_rotation(w, t)),
              kExactAngleTolRad);
  }
}

TEST(DeadReckoningAlgorithms, RvwAndFvwFollowABallisticParabola) {
  const Eigen::Vector3d v(80, 10, -60), g(0, 0, kGravityMps2), w(0.4, -0.2, 0.1);
  for (DrAlgorithm algorithm : {DrAlgorithm::rvw, DrAlgorithm::fvw}) {
    const DrKinematics k{algorithm, kEcefLocation, v, g, orientation_of(-60, 35, 0), w};
    for (double t : {0.5, 5.0, 12.0}) {
      const DrPose pose = dead_reckon(k, t);
      EXPECT_LT((pose.location_ecef_m - (kEcefLocation + v * t + 0.5 * g * t * t)).norm(),
                kEcefPosTolM);
      const Eigen::Quaterniond expected =
          algorithm == DrAlgorithm::rvw ? k.orientation * exact_rotation(w, t) : k.orientation;
      EXPECT_LT(orientation_error_rad(pose.orientation, expected), kExactAngleTolRad);
    }
  }
}

TEST(DeadReckoningAlgorithms, PAlgorithmsIgnoreTheAcceleration) {
  for (DrAlgorithm algorithm :
       {DrAlgorithm::fpw, DrAlgorithm::rpw, DrAlgorithm::fpb, DrAlgorithm::rpb}) {
    DrKinematics k{algorithm,
                   kEcefLocation,
                   {100, 2, 3},
                   Eigen::Vector3d::Zero(),
                   orientation_of(5, 6, 7),
                   {0.02, 0.03, 0.04}};
    const DrPose without = dead_reckon(k, 9.0);
    k.acceleration_dr_axes_mps2 = {50, -50, 9.8};
    EXPECT_EQ(dead_reckon(k, 9.0).location_ecef_m, without.location_ecef_m);
  }
}

TEST(DeadReckoningAlgorithms, FpbAndFvbAreStraightWithoutRotation) {
  const Eigen::Quaterniond q0 = orientation_of(135, -10, 60);
  const Eigen::Vector3d v_b(180, 5, -3), a_b(2, -1, 0.5);
  for (DrAlgorithm algorithm : {DrAlgorithm::fpb, DrAlgorithm::fvb}) {
    const DrKinematics k{algorithm, kEcefLocation, v_b, a_b, q0, Eigen::Vector3d::Zero()};
    const Eigen::Vector3d a = algorithm == DrAlgorithm::fvb ? a_b : Eigen::Vector3d::Zero();
    for (double t : {0.5, 5.0, 30.0}) {
      const DrPose pose = dead_reckon(k, t);
      EXPECT_LT((pose.location_ecef_m - (kEcefLocation + q0 * (v_b * t + 0.5 * a * t * t))).norm(),
                kEcefPosTolM);
      EXPECT_LT(orientation_error_rad(pose.orientation, q0), kExactAngleTolRad);
    }
  }
}

TEST(DeadReckoningAlgorithms, BodyAlgorithmsTrackASteadyClimbingTurn) {
  // RPB and RVB (a_b = 0) carry the helix exactly, attitude included; FPB and FVB follow the
  // same path with the reported attitude held
  const SteadyTurn turn = climbing_turn();
  for (DrAlgorithm algorithm :
       {DrAlgorithm::rpb, DrAlgorithm::rvb, DrAlgorithm::fpb, DrAlgorithm::fvb}) {
    const DrKinematics k = turn.report(algorithm);
    double worst = 0;
    for (double t = 0.25; t <= 60.0; t += 0.25) {
      const DrPose pose = dead_reckon(k, t);
      worst = std::max(worst, (pose.location_ecef_m - turn.position(t)).norm());
      const Eigen::Quaterniond expected =
          rotates(algorithm) ? turn.orientation(t) : turn.orientation(0);
      ASSERT_LT(orientation_error_rad(pose.orientation, expected), kExactAngleTolRad) << t;
    }
    EXPECT_LT(worst, kExactPosTolM) << static_cast<int>(algorithm);
  }
}

TEST(DeadReckoningAlgorithms, RvbTracksAnAcceleratingTurn) {
  const SteadyTurn turn = accelerating_turn();
  const DrKinematics k = turn.report(DrAlgorithm::rvb);
  for (double t = 0.5; t <= 30.0; t += 0.5) {
    const DrPose pose = dead_reckon(k, t);
    EXPECT_LT((pose.location_ecef_m - turn.position(t)).norm(), kExactPosTolM) << t;
    EXPECT_LT(orientation_error_rad(pose.orientation, turn.orientation(t)), kExactAngleTolRad);
  }
}

TEST(DeadReckoningAlgorithms, FpwDriftsOffASteadyTurn) {
  // world-frame constant velocity leaves the circle: ~ V w t^2 / 2 = 70 m after 5 s
  const SteadyTurn turn = climbing_turn();
  const DrKinematics k{DrAlgorithm::fpw, turn.start_m,
                       turn.orientation(0) * turn.velocity_body_mps};
  const double error_5s = (dead_reckon(k, 5.0).location_ecef_m - turn.position(5.0)).norm();
  EXPECT_GT(error_5s, 50.0);
  EXPECT_LT(error_5s, 90.0);
}

TEST(DeadReckoningRvbAcceleration, InertialBodyAccelerationWouldMissTheTurn) {
  // The rejected reading: a_b = the inertial acceleration in body axes, omega x v_b in a steady
  // turn, fed to the R2 term. The turn's path then bends twice as hard and leaves the circle.
  const SteadyTurn turn = climbing_turn();
  DrKinematics k = turn.report(DrAlgorithm::rvb);
  k.acceleration_dr_axes_mps2 = k.body_rates_rps.cross(k.velocity_dr_axes_mps);
  const double error_5s = (dead_reckon(k, 5.0).location_ecef_m - turn.position(5.0)).norm();
  EXPECT_GT(error_5s, 50.0);
  // with d(v_b)/dt = 0 the same report tracks it to rounding
  k.acceleration_dr_axes_mps2.setZero();
  EXPECT_LT((dead_reckon(k, 5.0).location_ecef_m - turn.position(5.0)).norm(), kExactPosTolM);
}

TEST(DeadReckoningError, OrientationAngle) {
  const Eigen::Quaterniond a = orientation_of(10, 20, 30);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  // q and -q are one attitude
  EXPECT_LT(orientation_error_rad(a, Eigen::Quaterniond(-a.coeffs())), 1e-15);
  // a known angle, and the 2 acos(|qa . qb|) form of dis.md wherever acos is well conditioned
  for (double deg : {1.0, 3.0, 30.0, 44.99, 45.0, 45.01, 90.0, 179.0, 181.0, 359.0}) {
    const Eigen::Quaterniond b = a * Eigen::Quaterniond(Eigen::AngleAxisd(deg * kRadPerDeg, axis));
    const double expected_deg = deg <= 180 ? deg : 360 - deg;
    EXPECT_NEAR(orientation_error_rad(a, b) / kRadPerDeg, expected_deg, 1e-11);
    EXPECT_NEAR(orientation_error_rad(a, b), 2 * std::acos(std::min(1.0, std::abs(a.dot(b)))),
                1e-7);
    // its short cut under 45 degrees is bit for bit the general atan2 of the same product
    const Eigen::Quaterniond d = a.conjugate() * b;
    EXPECT_EQ(orientation_error_rad(a, b), 2 * fast_atan2(d.vec().norm(), std::abs(d.w()))) << deg;
  }
  // tiny angles stay accurate, where acos of a dot product near 1 cannot
  const Eigen::Quaterniond tiny = a * Eigen::Quaterniond(Eigen::AngleAxisd(1e-10, axis));
  EXPECT_NEAR(orientation_error_rad(a, tiny), 1e-10, 1e-15);
}

TEST(DeadReckoningError, PositionDistance) {
  EXPECT_DOUBLE_EQ(position_error_m({1, 2, 3}, {4, 6, 3}), 5.0);
}

TEST(DeadReckoningTrack, MatchesTheClosedFormFor60sForAllNine) {
  const double h = 1.0 / 60.0, first_offset = 0.0137;
  for (DrAlgorithm algorithm : kAllAlgorithms) {
    const DrKinematics k{
        algorithm,       kEcefLocation, {180, -12, 6}, {1.5, 0.4, -0.3}, orientation_of(20, 10, 5),
        {0.05, 0.1, 0.3}};
    DrTrack track;
    track.reset(k, h, first_offset);
    double worst_pos = 0, worst_angle = 0;
    for (int frame = 0; frame <= 3600; ++frame) {
      const DrPose exact = dead_reckon(k, first_offset + frame * h);
      worst_pos = std::max(worst_pos, (track.location_ecef_m() - exact.location_ecef_m).norm());
      worst_angle =
          std::max(worst_angle, orientation_error_rad(track.orientation(), exact.orientation));
      track.advance();
    }
    EXPECT_NEAR(track.elapsed_s(), first_offset + 3601 * h, 1e-9);
    EXPECT_LT(worst_pos, kTrackPosTolM) << static_cast<int>(algorithm);
    EXPECT_LT(worst_angle, kTrackAngleTolRad) << static_cast<int>(algorithm);
    std::printf("track vs closed form, algorithm %d, 60 s at 60 Hz: %.2e m, %.2e rad\n",
                static_cast<int>(algorithm), worst_pos, worst_angle);
  }
}

TEST(DeadReckoningTrack, FollowsTheTurnFromALateFirstFrame) {
  const SteadyTurn turn = climbing_turn();
  DrTrack track;
  const double h = 1.0 / 30.0, late = 0.41;
  track.reset(turn.report(DrAlgorithm::rvb), h, late);
  for (int frame = 0; frame < 900; ++frame) {
    const double t = late + frame * h;
    ASSERT_LT((track.location_ecef_m() - turn.position(t)).norm(), 1e-8) << t;
    ASSERT_LT(orientation_error_rad(track.orientation(), turn.orientation(t)), kTrackAngleTolRad);
    track.advance();
  }
}

}  // namespace
}  // namespace disnode::dyn
