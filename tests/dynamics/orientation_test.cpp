// Tests of dynamics/orientation.hpp: quaternion kinematics against the exact constant-rate
// solution, the two direction cosine matrices, the two Euler extractions, the gimbal band.

#include "dynamics/orientation.hpp"
#include "dynamics/units.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace disnode::dyn {
namespace {

constexpr double kMatrixEntryTol = 1e-14;  // entries of two rotation matrices that must agree
constexpr double kAngleTol = 1e-12;        // Euler angles (rad) from two well-conditioned forms
constexpr double kAcosAngleTol = 1e-7;     // acos form near its worst (cos argument near +-1)

// angle difference wrapped into (-pi, pi]
double angle_diff(double a, double b) {
  return std::remainder(a - b, 2 * std::numbers::pi);
}

// one Heun step (3.29) of the quaternion kinematics alone
Quaternion heun(const Quaternion& q, const Eigen::Vector3d& w, double dt, bool lambda) {
  const Quaternion k0 = quaternion_derivative(q, w, lambda);
  const Quaternion predicted = q + dt * k0;
  return q + 0.5 * dt * (k0 + quaternion_derivative(predicted, w, lambda));
}

// random Euler angles away from the gimbal (|theta| < 80 deg)
EulerAngles random_euler(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi),
      pitch(-80 * kRadPerDeg, 80 * kRadPerDeg);
  return {yaw(rng), pitch(rng), yaw(rng)};
}

TEST(Orientation, QuaternionRateMatchesExactConstantRateSolution) {
  // q(t) = q(0) * (cos(|w| t / 2), w_hat sin(|w| t / 2)) for constant body rates w
  const Quaternion q0 = quaternion_from_euler({0.3, -0.2, 1.1});
  const Eigen::Vector3d w{0.4, -0.7, 0.25};
  const double dt = 1e-3, t_end = 10.0;
  for (const bool lambda : {true, false}) {
    Quaternion q = q0;
    for (int k = 0; k < static_cast<int>(t_end / dt); ++k) q = heun(q, w, dt, lambda);
    const double half_angle = 0.5 * w.norm() * t_end;
    Quaternion turn;
    turn << std::cos(half_angle), w.normalized() * std::sin(half_angle);
    const Quaternion exact = quaternion_product(q0, turn);
    // Heun's phase error on a rotation at W = |w| / 2 is W^3 dt^2 t / 6; allow 1.5 times that
    const double phase_error = std::pow(0.5 * w.norm(), 3) * dt * dt * t_end / 6;
    EXPECT_LT((q - exact).norm(), 1.5 * phase_error) << "lambda " << lambda;
  }
}

TEST(Orientation, QuaternionRateIsHalfQTimesOmegaPlusLambdaQ) {
  // a second path: 1/2 q * (0, w) + (1 - |q|^2) q on a quaternion that is not unit
  const Quaternion q = 1.01 * quaternion_from_euler({-1.0, 0.4, 2.0});
  const Eigen::Vector3d w{-0.3, 0.9, 1.7};
  const Quaternion pure{0, w[0], w[1], w[2]};
  const Quaternion expected = 0.5 * quaternion_product(q, pure) + (1 - q.squaredNorm()) * q;
  EXPECT_LT((quaternion_derivative(q, w) - expected).cwiseAbs().maxCoeff(), kMatrixEntryTol);
}

TEST(Orientation, LambdaPullsTheNormBackToOne) {
  // with (8.13) a quaternion 1% too long relaxes to unit length; without it, it stays long
  const Eigen::Vector3d w{0.5, 0.5, 0.5};
  Quaternion with = 1.01 * quaternion_from_euler({0.1, 0.2, 0.3}), without = with;
  for (int k = 0; k < 10000; ++k) {
    with = heun(with, w, 1e-3, true);
    without = heun(without, w, 1e-3, false);
  }
  constexpr double kNormTol = 1e-6;
  EXPECT_NEAR(with.norm(), 1.0, kNormTol);
  EXPECT_GT(without.norm(), 1.009);
}

TEST(Orientation, DcmFromQuaternionEqualsDcmFromEuler) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const EulerAngles e = random_euler(rng);
    const Eigen::Matrix3d from_q = dcm_from_quaternion(quaternion_from_euler(e));
    EXPECT_LT((from_q - dcm_from_euler(e)).cwiseAbs().maxCoeff(), kMatrixEntryTol);
  }
}

TEST(Orientation, DcmAgreesWithEigenAngleAxisAndRotatesBodyToNed) {
  // an independent oracle: Eigen's own yaw-pitch-roll composition and quaternion matrix
  const EulerAngles e{0.7, -0.3, 2.2};
  const Eigen::Matrix3d eigen_dcm = (Eigen::AngleAxisd(e.psi_rad, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(e.theta_rad, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(e.phi_rad, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
  EXPECT_LT((dcm_from_euler(e) - eigen_dcm).cwiseAbs().maxCoeff(), kMatrixEntryTol);
  const Quaternion q = quaternion_from_euler(e);
  const Eigen::Quaterniond eq(q[0], q[1], q[2], q[3]);
  EXPECT_LT((dcm_from_quaternion(q) - eq.toRotationMatrix()).cwiseAbs().maxCoeff(),
            kMatrixEntryTol);

  // a nose pitched up 30 deg points north and up (negative down)
  const Eigen::Vector3d nose = dcm_from_euler({0, 30 * kRadPerDeg, 0}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.z(), -0.5, kMatrixEntryTol);
}

TEST(Orientation, EulerExtractionRoundTripsAndBothFormsAgree) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 1000; ++k) {
    const EulerAngles e = random_euler(rng);
    const Eigen::Matrix3d c = dcm_from_quaternion(quaternion_from_euler(e));
    const EulerAngles atan2_form = euler_from_dcm(c);
    const EulerAngles acos_form = euler_from_dcm_acos(c);
    EXPECT_NEAR(angle_diff(atan2_form.psi_rad, e.psi_rad), 0, kAngleTol);
    EXPECT_NEAR(atan2_form.theta_rad, e.theta_rad, kAngleTol);
    EXPECT_NEAR(angle_diff(atan2_form.phi_rad, e.phi_rad), 0, kAngleTol);
    EXPECT_NEAR(angle_diff(acos_form.psi_rad, atan2_form.psi_rad), 0, kAcosAngleTol);
    EXPECT_NEAR(acos_form.theta_rad, atan2_form.theta_rad, kAngleTol);
    EXPECT_NEAR(angle_diff(acos_form.phi_rad, atan2_form.phi_rad), 0, kAcosAngleTol);
  }
}

TEST(Orientation, ExtractionAtTheVerticalKeepsTheAttitude) {
  // at theta = 90 deg only psi - phi is defined; the extracted angles give the same matrix
  const Eigen::Matrix3d c = dcm_from_euler({0.4, std::numbers::pi / 2, 0.1});
  const EulerAngles e = euler_from_dcm(c);
  EXPECT_NEAR(e.theta_rad, std::numbers::pi / 2, 1e-7);
  EXPECT_LT((dcm_from_euler(e) - c).cwiseAbs().maxCoeff(), 1e-7);
}

// Eigen's AngleAxis composition Rz(psi) Ry(theta) Rx(phi) as the independent oracle of the
// quaternion <-> Euler conversions
Eigen::Quaterniond angle_axis_composition(const EulerAngles& e) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(e.psi_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(e.theta_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(e.phi_rad, Eigen::Vector3d::UnitX()));
}

TEST(Orientation, QuaternionEulerConversionsAgreeWithEigenAngleAxis) {
  constexpr double kQuatTol = 1e-15;  // angular distance (rad) of two unit quaternions
  std::mt19937_64 rng(21);
  for (int i = 0; i < 500; ++i) {
    const EulerAngles e = random_euler(rng);
    const Eigen::Quaterniond oracle = angle_axis_composition(e);
    // the same rotation either way, whatever the sign
    const Eigen::Quaterniond q = eigen_quaternion(quaternion_from_euler(e));
    EXPECT_NEAR(q.norm(), 1.0, kQuatTol);
    EXPECT_LT(q.angularDistance(oracle), 1e-14);
    // scalar first: the Vector4d's first element is Eigen's w
    const Quaternion v = quaternion_from_euler(e);
    EXPECT_EQ(q.w(), v[0]);
    EXPECT_EQ(q.x(), v[1]);
    EXPECT_EQ(q.z(), v[3]);
    // and back to the angles
    const EulerAngles back = euler_from_quaternion(oracle);
    EXPECT_NEAR(angle_diff(back.psi_rad, e.psi_rad), 0.0, kAngleTol);
    EXPECT_NEAR(back.theta_rad, e.theta_rad, kAngleTol);
    EXPECT_NEAR(angle_diff(back.phi_rad, e.phi_rad), 0.0, kAngleTol);
    // a body vector rotates the same by the Vector4d's matrix and by the oracle
    const Eigen::Vector3d nose(1.0, 0.25, -0.5);
    EXPECT_LT((dcm_from_quaternion(v) * nose - oracle * nose).norm(), kMatrixEntryTol);
  }

  // identity, a tiny angle, and 0.1 deg short of the vertical (where the atan2 pairs still hold)
  const EulerAngles level = euler_from_quaternion(Eigen::Quaterniond::Identity());
  EXPECT_EQ(level.psi_rad, 0.0);
  EXPECT_EQ(level.theta_rad, 0.0);
  EXPECT_EQ(level.phi_rad, 0.0);
  const EulerAngles tiny = euler_from_quaternion(angle_axis_composition({1e-9, -2e-9, 3e-9}));
  EXPECT_NEAR(tiny.psi_rad, 1e-9, 1e-20);
  EXPECT_NEAR(tiny.theta_rad, -2e-9, 1e-20);
  EXPECT_NEAR(tiny.phi_rad, 3e-9, 1e-20);
  const EulerAngles steep{0.7, 89.9 * kRadPerDeg, -0.3};
  const EulerAngles near_vertical = euler_from_quaternion(angle_axis_composition(steep));
  EXPECT_NEAR(angle_diff(near_vertical.psi_rad, steep.psi_rad), 0.0, kAngleTol);
  EXPECT_NEAR(near_vertical.theta_rad, steep.theta_rad, kAngleTol);
  EXPECT_NEAR(angle_diff(near_vertical.phi_rad, steep.phi_rad), 0.0, kAngleTol);
}

TEST(Orientation, CanonicalFoldsPitchPastTheVertical) {
  const EulerAngles past{0.2, 100 * kRadPerDeg, -0.3};
  const EulerAngles folded = canonical(past);
  EXPECT_LE(std::abs(folded.theta_rad), std::numbers::pi / 2);
  EXPECT_NEAR(folded.theta_rad, 80 * kRadPerDeg, kAngleTol);
  EXPECT_LT((dcm_from_euler(folded) - dcm_from_euler(past)).cwiseAbs().maxCoeff(), kMatrixEntryTol);
}

TEST(Orientation, EulerRatesMatchTheQuaternionPath) {
  // the rate of C from (6.1)-(6.3) equals C [w]x, the kinematics of any attitude representation
  const EulerAngles e{0.5, 0.6, -0.9};
  const Eigen::Vector3d w{0.3, -0.4, 0.8};
  const EulerAngles rate = euler_rates(e, w);
  const double h = 1e-6;
  const EulerAngles ahead{e.psi_rad + h * rate.psi_rad, e.theta_rad + h * rate.theta_rad,
                          e.phi_rad + h * rate.phi_rad};
  const EulerAngles behind{e.psi_rad - h * rate.psi_rad, e.theta_rad - h * rate.theta_rad,
                           e.phi_rad - h * rate.phi_rad};
  const Eigen::Matrix3d c_dot = (dcm_from_euler(ahead) - dcm_from_euler(behind)) / (2 * h);
  Eigen::Matrix3d skew;
  skew << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  constexpr double kFiniteDifferenceTol = 1e-8;
  EXPECT_LT((c_dot - dcm_from_euler(e) * skew).cwiseAbs().maxCoeff(), kFiniteDifferenceTol);
}

TEST(Orientation, GimbalBandIsSkippedInTheDirectionOfTravel) {
  const double band = kGimbalBandRad;
  EXPECT_DOUBLE_EQ(pitch_past_gimbal_band(89.9 * kRadPerDeg, 89.995 * kRadPerDeg),
                   std::numbers::pi / 2 + band);
  EXPECT_DOUBLE_EQ(pitch_past_gimbal_band(90.1 * kRadPerDeg, 90.005 * kRadPerDeg),
                   std::numbers::pi / 2 - band);
  EXPECT_DOUBLE_EQ(pitch_past_gimbal_band(-89.9 * kRadPerDeg, -89.995 * kRadPerDeg),
                   -std::numbers::pi / 2 - band);
  EXPECT_DOUBLE_EQ(pitch_past_gimbal_band(260 * kRadPerDeg, 269.999 * kRadPerDeg),
                   1.5 * std::numbers::pi + band);
  EXPECT_DOUBLE_EQ(pitch_past_gimbal_band(0.0, 89.98 * kRadPerDeg), 89.98 * kRadPerDeg);
}

TEST(Orientation, RotationAngleBetweenMatrices) {
  const Eigen::Matrix3d a = dcm_from_euler({0.1, 0.2, 0.3});
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(1e-5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle_between(a, a * turn), 1e-5, 1e-15);
  EXPECT_NEAR(rotation_angle_between(
                  a, a * Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitY()).toRotationMatrix()),
              2.5, 1e-12);
}

}  // namespace
}  // namespace disnode::dyn
