#pragma once
// Attitude kinematics: the quaternion method (8.9-8.17) and the Euler-angle method (6.1-6.3).
//
// Conventions, used by every function here and by the whole flight model:
// - Euler angles are 3-2-1 intrinsic Tait-Bryan angles from NED to body: yaw psi about z (down),
//   then pitch theta about the new y, then roll phi about the new x (Fig. 9). Canonical ranges
//   psi, phi in (-pi, pi], theta in [-pi/2, pi/2].
// - The direction cosine matrix C maps body vectors to NED: v_ned = C v_body (7.1), with
//   C = Rz(psi) Ry(theta) Rx(phi) (4.1-4.3). Its columns are the body axes a, b, c in NED.
// - The quaternion q = (q0, q1, q2, q3) is scalar first and rotates body to NED:
//   v_ned = q (0, v_body) q*; it equals qz(psi) * qy(theta) * qx(phi). q and -q are one attitude.
// - Body rates omega = (P, Q, R) in rad/s, right-handed about the body axes.
// Gimbal lock: the Euler rates (6.1-6.3) are singular at theta = +-90 deg; the extraction of
// Euler angles from C keeps theta in [-90, 90] deg and at exactly +-90 deg puts all the yaw into
// psi and reports phi = 0 (the atan2 form) -- the paper's acos form is undefined there.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

namespace disnode::dyn {

// Yaw, pitch and roll (3-2-1 from NED to body), radians.
struct EulerAngles {
  double psi_rad = 0, theta_rad = 0, phi_rad = 0;
};

// Body-to-NED unit quaternion, scalar first.
using Quaternion = Eigen::Vector4d;

// The Eigen quaternion (w, x, y, z) of a scalar-first Quaternion, the same rotation.
inline Eigen::Quaterniond eigen_quaternion(const Quaternion& q) {
  return {q[0], q[1], q[2], q[3]};
}

// Hamilton product a * b of two scalar-first quaternions.
inline Quaternion quaternion_product(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// Quaternion rate for body rates (p, q, r) (8.12), with the drift-correction term lambda q of
// (8.13) when drift_correction is set; without it this is the plain q_dot = 1/2 q * (0, omega) of
// (8.11). T is double or Lanes (dynamics/lanes.hpp).
template <class T>
[[gnu::always_inline]] inline std::array<T, 4> quaternion_rate(const std::array<T, 4>& q, T p,
                                                               T r_q, T r,
                                                               bool drift_correction = true) {
  const T lambda = drift_correction
                       ? 1.0 - ((q[0] * q[0] + q[1] * q[1]) + (q[2] * q[2] + q[3] * q[3]))
                       : T{};                                         // (8.13)
  return {-0.5 * (q[1] * p + q[2] * r_q + q[3] * r) + lambda * q[0],  // (8.12)
          0.5 * (q[0] * p + q[2] * r - q[3] * r_q) + lambda * q[1],
          0.5 * (q[0] * r_q + q[3] * p - q[1] * r) + lambda * q[2],
          0.5 * (q[0] * r + q[1] * r_q - q[2] * p) + lambda * q[3]};
}

// quaternion_rate() of Eigen types.
inline Quaternion quaternion_derivative(const Quaternion& q, const Eigen::Vector3d& body_rates_rps,
                                        bool drift_correction = true) {
  const std::array<double, 4> rate =
      quaternion_rate<double>({q[0], q[1], q[2], q[3]}, body_rates_rps[0], body_rates_rps[1],
                              body_rates_rps[2], drift_correction);
  return {rate[0], rate[1], rate[2], rate[3]};
}

// Body-to-NED direction cosine matrix of a unit quaternion (8.10), row by row. T is double or
// Lanes.
template <class T>
[[gnu::always_inline]] inline std::array<T, 9> dcm_rows(const std::array<T, 4>& q) {
  const T q00 = q[0] * q[0], q11 = q[1] * q[1], q22 = q[2] * q[2], q33 = q[3] * q[3];
  const T q01 = q[0] * q[1], q02 = q[0] * q[2], q03 = q[0] * q[3];
  const T q12 = q[1] * q[2], q13 = q[1] * q[3], q23 = q[2] * q[3];
  return {q00 + q11 - q22 - q33, 2.0 * (q12 - q03),     2.0 * (q02 + q13),  // (8.10)
          2.0 * (q12 + q03),     q00 - q11 + q22 - q33, 2.0 * (q23 - q01),
          2.0 * (q13 - q02),     2.0 * (q23 + q01),     q00 - q11 - q22 + q33};
}

// dcm_rows() as an Eigen matrix.
inline Eigen::Matrix3d dcm_from_quaternion(const Quaternion& q) {
  const std::array<double, 9> c = dcm_rows<double>({q[0], q[1], q[2], q[3]});
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c.data());
}

// Body-to-NED direction cosine matrix of Euler angles, Rz(psi) Ry(theta) Rx(phi) (4.1-4.3).
Eigen::Matrix3d dcm_from_euler(const EulerAngles& e);

// Unit quaternion of Euler angles, qz(psi) * qy(theta) * qx(phi).
Quaternion quaternion_from_euler(const EulerAngles& e);

// Euler angles of a body-to-NED matrix, atan2 form: theta = atan2(-a3, sqrt(a1^2 + a2^2)),
// psi = atan2(a2, a1), phi = atan2(b3, c3) (8.14-8.17 in the better-conditioned forms of
// model.md); unchanged if C is scaled, as (8.10) scales it by |q|^2.
EulerAngles euler_from_dcm(const Eigen::Matrix3d& c);

// Euler angles of a unit body-to-reference quaternion: euler_from_dcm() of its matrix.
EulerAngles euler_from_quaternion(const Eigen::Quaterniond& q);

// Euler angles of a body-to-NED matrix in the paper's acos form (8.14-8.17); undefined at
// theta = +-90 deg, where cos(theta) = 0.
EulerAngles euler_from_dcm_acos(const Eigen::Matrix3d& c);

// Euler angles in canonical ranges (theta in [-pi/2, pi/2], psi and phi in (-pi, pi]) for the
// same attitude, e.g. after the Euler method has carried theta past 90 deg.
EulerAngles canonical(const EulerAngles& e);

// Rates of the Euler angles for body rates omega, the gimbal equations (6.1-6.3); singular at
// theta = +-90 deg (see pitch_past_gimbal_band).
[[gnu::always_inline]] inline EulerAngles euler_rates(const EulerAngles& e,
                                                      const Eigen::Vector3d& body_rates_rps) {
  const double sin_phi = std::sin(e.phi_rad), cos_phi = std::cos(e.phi_rad);
  const double cos_theta = std::cos(e.theta_rad), tan_theta = std::tan(e.theta_rad);
  const double p = body_rates_rps[0], q = body_rates_rps[1], r = body_rates_rps[2];
  const double q_sin_r_cos = q * sin_phi + r * cos_phi;
  return {q_sin_r_cos / cos_theta,       // (6.3)
          q * cos_phi - r * sin_phi,     // (6.2)
          p + q_sin_r_cos * tan_theta};  // (6.1)
}

// Half-width of the band around theta = +-90 deg that the Euler method never enters: 0.01 deg,
// the 89.99 / 90.01 deg truncation of model.md.
inline constexpr double kGimbalBandRad = 0.01 * 3.14159265358979323846 / 180.0;

// The Euler method's work-around at the singularity: a pitch that lands inside the band
// (89.99, 90.01) deg or (-90.01, -89.99) deg is pushed to the band's far edge in the direction
// it moved from theta_before, skipping up to 0.02 deg of rotation; any other pitch is returned.
double pitch_past_gimbal_band(double theta_before_rad, double theta_rad);

// Rotation angle (rad, 0..pi) between two attitudes given as direction cosine matrices.
double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace disnode::dyn
