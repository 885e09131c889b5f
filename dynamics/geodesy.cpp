#include "dynamics/geodesy.hpp"

#include <cmath>
#include <numbers>

#include "dynamics/units.hpp"

namespace disnode::dyn {

namespace {

// Bowring iterations stop when the latitude moves less than this
constexpr double kLatitudeTolRad = 1e-15;
constexpr int kMaxBowringIterations = 8;

// euler_from_dcm() reads gimbal lock only at cos(theta) exactly 0; nearer than this its atan2
// pairs are rounding noise (error ~ 1e-16 / cos(theta)), so such matrices are snapped onto the
// lock first (error ~ cos(theta)): at most ~1e-8 rad either way
constexpr double kNearGimbalLockCos = 1e-8;

EulerAngles euler_near_lock_safe(Eigen::Matrix3d c) {
  if (std::hypot(c(2, 1), c(2, 2)) < kNearGimbalLockCos) {
    c(2, 0) = c(2, 0) > 0 ? 1.0 : -1.0;
    c(2, 1) = 0.0;
    c(2, 2) = 0.0;
  }
  return euler_from_dcm(c);
}

}  // namespace

Geodetic geodetic_from_deg(double latitude_deg, double longitude_deg, double altitude_m) {
  return {latitude_deg * kRadPerDeg, longitude_deg * kRadPerDeg, altitude_m};
}

Eigen::Vector3d geodetic_to_ecef(const Geodetic& position) {
  using namespace wgs84;
  const double sin_lat = std::sin(position.latitude_rad), cos_lat = std::cos(position.latitude_rad);
  const double sin_lon = std::sin(position.longitude_rad),
               cos_lon = std::cos(position.longitude_rad);

  // prime-vertical radius of curvature N
  const double n = kSemiMajorAxisM / std::sqrt(1.0 - kEccentricitySq * sin_lat * sin_lat);
  const double h = position.altitude_m;
  return {(n + h) * cos_lat * cos_lon, (n + h) * cos_lat * sin_lon,
          (n * (1.0 - kEccentricitySq) + h) * sin_lat};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& location_ecef_m) {
  using namespace wgs84;
  const double x = location_ecef_m.x(), y = location_ecef_m.y(), z = location_ecef_m.z();
  const double p = std::hypot(x, y);  // distance from the polar axis

  // Bowring: latitude from the reduced latitude beta of the foot point, iterated
  double beta = std::atan2(z, (1.0 - kFlattening) * p);
  double latitude = beta;
  for (int i = 0; i < kMaxBowringIterations; ++i) {
    const double sb = std::sin(beta), cb = std::cos(beta);
    const double next = std::atan2(z + kSecondEccentricitySq * kSemiMinorAxisM * sb * sb * sb,
                                   p - kEccentricitySq * kSemiMajorAxisM * cb * cb * cb);
    const bool converged = std::abs(next - latitude) < kLatitudeTolRad;
    latitude = next;
    if (converged) break;
    beta = std::atan2((1.0 - kFlattening) * std::sin(latitude), std::cos(latitude));
  }

  // height along the normal, a form without the 1/cos(latitude) of h = p/cos - N
  const double sin_lat = std::sin(latitude), cos_lat = std::cos(latitude);
  const double height = p * cos_lat + z * sin_lat -
                        kSemiMajorAxisM * std::sqrt(1.0 - kEccentricitySq * sin_lat * sin_lat);
  return {latitude, std::atan2(y, x), height};
}

Eigen::Matrix3d ecef_to_ned_matrix(double latitude_rad, double longitude_rad) {
  const double sl = std::sin(latitude_rad), cl = std::cos(latitude_rad);
  const double so = std::sin(longitude_rad), co = std::cos(longitude_rad);
  Eigen::Matrix3d m;
  m << -sl * co, -sl * so, cl,  //
      -so, co, 0.0,             //
      -cl * co, -cl * so, -sl;
  return m;
}

Eigen::Quaterniond ned_to_ecef_rotation(double latitude_rad, double longitude_rad) {
  // NED axes = ECEF axes turned about z by the longitude, then about the new y by -(lat + 90 deg)
  return Eigen::Quaterniond(
      Eigen::AngleAxisd(longitude_rad, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(-latitude_rad - 0.5 * std::numbers::pi, Eigen::Vector3d::UnitY()));
}

EulerAngles dis_angles_from_orientation(const Eigen::Quaterniond& body_to_ecef) {
  // M = C^T, so M01, M00, M02, M12, M22 are C10, C00, C20, C21, C22: the 3-2-1 angles of C
  return euler_near_lock_safe(body_to_ecef.normalized().toRotationMatrix());
}

Eigen::Quaterniond orientation_from_dis_angles(const EulerAngles& psi_theta_phi) {
  return eigen_quaternion(quaternion_from_euler(psi_theta_phi));
}

EulerAngles dis_angles_from_attitude(const EulerAngles& heading_pitch_roll, double latitude_rad,
                                     double longitude_rad) {
  const Eigen::Quaterniond body_to_ned =
      eigen_quaternion(quaternion_from_euler(heading_pitch_roll));
  return dis_angles_from_orientation(ned_to_ecef_rotation(latitude_rad, longitude_rad) *
                                     body_to_ned);
}

EulerAngles attitude_from_dis_angles(const EulerAngles& psi_theta_phi, double latitude_rad,
                                     double longitude_rad) {
  const Eigen::Quaterniond body_to_ned =
      ned_to_ecef_rotation(latitude_rad, longitude_rad).conjugate() *
      orientation_from_dis_angles(psi_theta_phi);
  return euler_near_lock_safe(body_to_ned.normalized().toRotationMatrix());
}

TangentPlane::TangentPlane(const Geodetic& origin)
    : origin_(origin),
      origin_ecef_m_(geodetic_to_ecef(origin)),
      ecef_to_ned_(ecef_to_ned_matrix(origin.latitude_rad, origin.longitude_rad)),
      ned_to_ecef_(ned_to_ecef_rotation(origin.latitude_rad, origin.longitude_rad)) {}

Eigen::Vector3d TangentPlane::ned_from_ecef(const Eigen::Vector3d& location_ecef_m) const {
  return ecef_to_ned_ * (location_ecef_m - origin_ecef_m_);
}

Eigen::Vector3d TangentPlane::ecef_from_ned(const Eigen::Vector3d& position_ned_m) const {
  return origin_ecef_m_ + ecef_to_ned_.transpose() * position_ned_m;
}

Eigen::Vector3d TangentPlane::ned_vector_from_ecef(const Eigen::Vector3d& vector_ecef) const {
  return ecef_to_ned_ * vector_ecef;
}

Eigen::Vector3d TangentPlane::ecef_vector_from_ned(const Eigen::Vector3d& vector_ned) const {
  return ecef_to_ned_.transpose() * vector_ned;
}

Eigen::Quaterniond TangentPlane::orientation_from_attitude(
    const Eigen::Quaterniond& body_to_ned) const {
  return ned_to_ecef_ * body_to_ned;
}

Eigen::Quaterniond TangentPlane::attitude_from_orientation(
    const Eigen::Quaterniond& body_to_ecef) const {
  return ned_to_ecef_.conjugate() * body_to_ecef;
}

}  // namespace disnode::dyn
