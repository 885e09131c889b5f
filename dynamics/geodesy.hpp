#pragma once
// WGS-84 coordinates: geodetic <-> ECEF, the exercise's local NED tangent plane, and rotations
// between an attitude (local heading/pitch/roll) and an orientation (DIS psi/theta/phi).
//
// Frames. ECEF (the DIS world frame): origin at the earth's centre, x through the prime meridian
// at the equator, y through 90 deg E, z through the north pole. NED at a point: x north, y east,
// z down along the ellipsoid normal. Body: x out the nose, y out the right wing, z out the belly.
//
// Rotations (docs/architecture.md, "Names"). An attitude rotates body vectors into NED, an
// orientation rotates them into ECEF; as quaternions both are Eigen::Quaterniond. Euler angles are
// the 3-2-1 EulerAngles of orientation.hpp (yaw psi about z, pitch theta about the new y, roll phi
// about the new x, the same conventions; within cos(theta) < 1e-8 of gimbal lock the angles are
// read as locked, theta = +-90 deg and phi = 0): local heading/pitch/roll are those angles relative
// to NED, DIS psi/theta/phi the same sequence relative to ECEF.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/orientation.hpp"

namespace disnode::dyn {

// WGS-84 ellipsoid (NIMA TR8350.2).
namespace wgs84 {
inline constexpr double kSemiMajorAxisM = 6378137.0;
inline constexpr double kFlattening = 1.0 / 298.257223563;
inline constexpr double kSemiMinorAxisM = kSemiMajorAxisM * (1.0 - kFlattening);
inline constexpr double kEccentricitySq = kFlattening * (2.0 - kFlattening);  // e^2
inline constexpr double kSecondEccentricitySq = kEccentricitySq / (1.0 - kEccentricitySq);
}  // namespace wgs84

// A point by latitude, longitude (radians, east positive) and height above the ellipsoid (m).
struct Geodetic {
  double latitude_rad = 0;
  double longitude_rad = 0;
  double altitude_m = 0;
};

// A geodetic position of a latitude and longitude in degrees (the exercise file's units), each
// times kRadPerDeg, and a height above the ellipsoid (m).
Geodetic geodetic_from_deg(double latitude_deg, double longitude_deg, double altitude_m);

// The ECEF point of a geodetic position.
Eigen::Vector3d geodetic_to_ecef(const Geodetic& position);

// The geodetic position of an ECEF point: Bowring's formula iterated until the latitude moves
// less than 1e-15 rad, valid at the poles (tested from 100 km below the surface to beyond
// geostationary height).
Geodetic ecef_to_geodetic(const Eigen::Vector3d& location_ecef_m);

// The matrix taking ECEF vectors to NED vectors at a latitude and longitude.
Eigen::Matrix3d ecef_to_ned_matrix(double latitude_rad, double longitude_rad);

// The rotation taking NED vectors at a latitude and longitude to ECEF vectors.
Eigen::Quaterniond ned_to_ecef_rotation(double latitude_rad, double longitude_rad);

// DIS psi/theta/phi of an orientation (body to ECEF; dis.md: psi = atan2(M01, M00), theta =
// -asin(M02), phi = atan2(M12, M22) with M the ECEF-to-body matrix).
EulerAngles dis_angles_from_orientation(const Eigen::Quaterniond& body_to_ecef);

// The orientation (body to ECEF) of DIS psi/theta/phi.
Eigen::Quaterniond orientation_from_dis_angles(const EulerAngles& psi_theta_phi);

// DIS psi/theta/phi (body relative to ECEF) of a local heading/pitch/roll at a lat/lon.
EulerAngles dis_angles_from_attitude(const EulerAngles& heading_pitch_roll, double latitude_rad,
                                     double longitude_rad);

// Local heading/pitch/roll at a lat/lon of DIS psi/theta/phi.
EulerAngles attitude_from_dis_angles(const EulerAngles& psi_theta_phi, double latitude_rad,
                                     double longitude_rad);

// The exercise's local frame: a flat NED tangent plane touching the ellipsoid normal at an origin.
// Positions map by the exact rigid motion ECEF <-> plane, so an entity anywhere on the globe lands
// where the ECEF difference, rotated into the origin's NED axes, puts it.
class TangentPlane {
 public:
  // A tangent plane with its origin at a geodetic position.
  explicit TangentPlane(const Geodetic& origin);

  // The origin as given.
  const Geodetic& origin() const { return origin_; }
  // The origin in ECEF.
  const Eigen::Vector3d& origin_ecef_m() const { return origin_ecef_m_; }

  // Position in the plane's NED axes of an ECEF point.
  Eigen::Vector3d ned_from_ecef(const Eigen::Vector3d& location_ecef_m) const;
  // ECEF point of a position in the plane's NED axes.
  Eigen::Vector3d ecef_from_ned(const Eigen::Vector3d& position_ned_m) const;

  // A free vector (velocity, acceleration) from ECEF axes into the plane's NED axes.
  Eigen::Vector3d ned_vector_from_ecef(const Eigen::Vector3d& vector_ecef) const;
  // A free vector from the plane's NED axes into ECEF axes.
  Eigen::Vector3d ecef_vector_from_ned(const Eigen::Vector3d& vector_ned) const;

  // The orientation (body to ECEF) of an attitude in the plane's NED axes.
  Eigen::Quaterniond orientation_from_attitude(const Eigen::Quaterniond& body_to_ned) const;
  // The attitude (body to the plane's NED axes) of an orientation (body to ECEF).
  Eigen::Quaterniond attitude_from_orientation(const Eigen::Quaterniond& body_to_ecef) const;

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_m_;
  Eigen::Matrix3d ecef_to_ned_;
  Eigen::Quaterniond ned_to_ecef_;
};

}  // namespace disnode::dyn
