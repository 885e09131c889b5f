#include "dynamics/orientation.hpp"

#include <algorithm>
#include <numbers>

namespace disnode::dyn {
namespace {

// an angle wrapped into (-pi, pi]
double wrap_pi(double angle_rad) {
  const double wrapped = std::remainder(angle_rad, 2 * std::numbers::pi);
  return wrapped == -std::numbers::pi ? std::numbers::pi : wrapped;
}

// +1 for x >= 0, else -1: the sign() of (8.16)-(8.17), with sign(0) = +1
double sign_of(double x) {
  return x < 0 ? -1.0 : 1.0;
}

}  // namespace

Eigen::Matrix3d dcm_from_euler(const EulerAngles& e) {
  const double cf = std::cos(e.phi_rad), sf = std::sin(e.phi_rad);
  const double ct = std::cos(e.theta_rad), st = std::sin(e.theta_rad);
  const double cp = std::cos(e.psi_rad), sp = std::sin(e.psi_rad);

  // the three rotations, applied to body vectors in the order of (4.1), (4.2), (4.3)
  Eigen::Matrix3d roll, pitch, yaw;
  roll << 1, 0, 0, 0, cf, -sf, 0, sf, cf;   // (4.1)
  pitch << ct, 0, st, 0, 1, 0, -st, 0, ct;  // (4.2)
  yaw << cp, -sp, 0, sp, cp, 0, 0, 0, 1;    // (4.3)
  return yaw * pitch * roll;
}

Quaternion quaternion_from_euler(const EulerAngles& e) {
  const double h = 0.5;
  const Quaternion qz{std::cos(h * e.psi_rad), 0, 0, std::sin(h * e.psi_rad)};
  const Quaternion qy{std::cos(h * e.theta_rad), 0, std::sin(h * e.theta_rad), 0};
  const Quaternion qx{std::cos(h * e.phi_rad), std::sin(h * e.phi_rad), 0, 0};
  return quaternion_product(quaternion_product(qz, qy), qx);
}

EulerAngles euler_from_dcm(const Eigen::Matrix3d& c) {
  // (8.14) as theta = atan2(-a3, |(a1, a2)|), which is asin(-a3) for an orthonormal C and stays
  // exact for a scaled one (a quaternion a little off unit length); at theta = +-90 deg
  // a1 = a2 = b3 = c3 = 0 and the yaw is read from b1, b2. |(a1, a2)| by sqrt, not std::hypot:
  // direction cosines cannot overflow, and sqrt is correctly rounded on every CPU, while glibc's
  // hypot gives other last bits on aarch64 than on x86-64
  EulerAngles e;
  e.theta_rad = std::atan2(-c(2, 0), std::sqrt(c(0, 0) * c(0, 0) + c(1, 0) * c(1, 0)));
  if (std::hypot(c(2, 1), c(2, 2)) > 0) {
    e.psi_rad = std::atan2(c(1, 0), c(0, 0));
    e.phi_rad = std::atan2(c(2, 1), c(2, 2));
  } else {
    e.psi_rad = std::atan2(-c(0, 1), c(1, 1));
    e.phi_rad = 0;
  }
  return e;
}

EulerAngles euler_from_quaternion(const Eigen::Quaterniond& q) {
  return euler_from_dcm(q.toRotationMatrix());
}

EulerAngles euler_from_dcm_acos(const Eigen::Matrix3d& c) {
  EulerAngles e;
  e.theta_rad = std::asin(-std::clamp(c(2, 0), -1.0, 1.0));  // (8.14)
  const double cos_theta = std::cos(e.theta_rad);
  e.psi_rad = std::acos(std::clamp(c(0, 0) / cos_theta, -1.0, 1.0)) * sign_of(c(1, 0));  // (8.16)
  e.phi_rad = std::acos(std::clamp(c(2, 2) / cos_theta, -1.0, 1.0)) * sign_of(c(2, 1));  // (8.17)
  return e;
}

EulerAngles canonical(const EulerAngles& e) {
  // theta folded into [-pi/2, pi/2]: (psi, theta, phi) ~ (psi + pi, pi - theta, phi + pi)
  EulerAngles out{e.psi_rad, wrap_pi(e.theta_rad), e.phi_rad};
  if (std::abs(out.theta_rad) > std::numbers::pi / 2) {
    out.theta_rad = (out.theta_rad > 0 ? std::numbers::pi : -std::numbers::pi) - out.theta_rad;
    out.psi_rad += std::numbers::pi;
    out.phi_rad += std::numbers::pi;
  }
  out.psi_rad = wrap_pi(out.psi_rad);
  out.phi_rad = wrap_pi(out.phi_rad);
  return out;
}

double pitch_past_gimbal_band(double theta_before_rad, double theta_rad) {
  // the nearest singular pitch, pi/2 + k pi
  const double half_pi = std::numbers::pi / 2;
  const double singular_rad =
      half_pi + std::numbers::pi * std::round((theta_rad - half_pi) / std::numbers::pi);
  if (std::abs(theta_rad - singular_rad) >= kGimbalBandRad) return theta_rad;

  // inside the band: skip to the far edge in the direction of travel
  return theta_rad >= theta_before_rad ? singular_rad + kGimbalBandRad
                                       : singular_rad - kGimbalBandRad;
}

double rotation_angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // |B - A|_F = |R - I|_F = 2 sqrt(2) sin(angle / 2) for R = A^T B, well conditioned near 0
  const double chord = (b - a).norm() / (2 * std::numbers::sqrt2);
  return 2 * std::asin(std::min(chord, 1.0));
}

}  // namespace disnode::dyn
