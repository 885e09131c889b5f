#include "dynamics/geodesy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "dynamics/units.hpp"

namespace disnode::dyn {
namespace {

// dis.md gives its check point to the millimetre and its angles to 1e-3 deg
constexpr double kCheckPointTolM = 1e-3;
constexpr double kCheckAngleTolDeg = 6e-4;

// round trips: the goal is 1e-9 rad and 1e-4 m; the iteration does far better
constexpr double kRoundTripAngleTolRad = 1e-12;
constexpr double kRoundTripHeightTolM = 1e-6;
constexpr double kRoundTripPointTolM = 1e-6;

// rotations of vectors and attitudes computed two ways
constexpr double kRotationTol = 1e-14;
constexpr double kAttitudeTolRad = 1e-12;
// Euler angles at (or within 1e-8 of) gimbal lock carry ~1e-8 rad whichever way they are read
constexpr double kNearLockTolRad = 1e-7;

// the default exercise origin (config/exercise.hpp), the Naval Postgraduate School
const Geodetic kNps{36.597 * kRadPerDeg, -121.874 * kRadPerDeg, 0.0};

double angle_difference(double a_rad, double b_rad) {
  return std::abs(std::remainder(a_rad - b_rad, 2.0 * std::numbers::pi));
}

// attitude difference, Eigen's own angular distance as the reference
double attitude_difference(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

Eigen::Quaterniond quaternion_of(const EulerAngles& e) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(e.psi_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(e.theta_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(e.phi_rad, Eigen::Vector3d::UnitX()));
}

// NED axes at a lat/lon built geometrically: up is the ellipsoid normal, east is z x up
Eigen::Matrix3d geometric_ned_axes(double latitude_rad, double longitude_rad) {
  const Eigen::Vector3d up(std::cos(latitude_rad) * std::cos(longitude_rad),
                           std::cos(latitude_rad) * std::sin(longitude_rad),
                           std::sin(latitude_rad));
  const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized();
  const Eigen::Vector3d north = up.cross(east);
  Eigen::Matrix3d rows;
  rows.row(0) = north;
  rows.row(1) = east;
  rows.row(2) = -up;
  return rows;
}

std::vector<double> test_latitudes_deg() {
  return {-90.0, -89.9999999, -89.0, -60.0, -36.5, -1e-9, 0.0, 1e-9, 23.4, 45.0, 89.9999999, 90.0};
}

std::vector<double> test_longitudes_deg() {
  return {-180.0, -179.9999999, -121.874, -90.0, 0.0, 1e-9, 45.5, 90.0, 179.9999999, 180.0};
}

std::vector<double> test_altitudes_m() {
  return {-10000.0, 0.0, 5.0, 12000.0, 4e5, 3.5786e7};
}

TEST(GeodesyWgs84, SemiMinorAxisIsDisMdValue) {
  EXPECT_NEAR(wgs84::kSemiMinorAxisM, 6356752.314245, 1e-6);
}

TEST(GeodesyEcef, DisMdCheckPoint) {
  const Eigen::Vector3d p = geodetic_to_ecef({36.5973 * kRadPerDeg, -121.8731 * kRadPerDeg, 5.0});
  EXPECT_NEAR(p.x(), -2707135.985, kCheckPointTolM);
  EXPECT_NEAR(p.y(), -4353750.737, kCheckPointTolM);
  EXPECT_NEAR(p.z(), 3781611.558, kCheckPointTolM);
}

TEST(GeodesyEcef, PointsOnTheAxes) {
  constexpr double h = 1234.5;
  const double a = wgs84::kSemiMajorAxisM, b = wgs84::kSemiMinorAxisM;
  EXPECT_LT((geodetic_to_ecef({0, 0, h}) - Eigen::Vector3d(a + h, 0, 0)).norm(), 1e-8);
  EXPECT_LT((geodetic_to_ecef({0, 90 * kRadPerDeg, h}) - Eigen::Vector3d(0, a + h, 0)).norm(),
            1e-8);
  EXPECT_LT((geodetic_to_ecef({90 * kRadPerDeg, 0, h}) - Eigen::Vector3d(0, 0, b + h)).norm(),
            1e-8);

  // and back, the poles included
  const Geodetic north = ecef_to_geodetic({0, 0, b + h});
  EXPECT_NEAR(north.latitude_rad, std::numbers::pi / 2, kRoundTripAngleTolRad);
  EXPECT_NEAR(north.altitude_m, h, kRoundTripHeightTolM);
  const Geodetic south = ecef_to_geodetic({0, 0, -(b + h)});
  EXPECT_NEAR(south.latitude_rad, -std::numbers::pi / 2, kRoundTripAngleTolRad);
  EXPECT_NEAR(south.altitude_m, h, kRoundTripHeightTolM);
  const Geodetic east = ecef_to_geodetic({0, a + h, 0});
  EXPECT_NEAR(east.latitude_rad, 0.0, kRoundTripAngleTolRad);
  EXPECT_NEAR(east.longitude_rad, std::numbers::pi / 2, kRoundTripAngleTolRad);
  EXPECT_NEAR(east.altitude_m, h, kRoundTripHeightTolM);
}

TEST(GeodesyEcef, GeodeticRoundTripEverywhere) {
  double worst_angle = 0, worst_height = 0;
  for (double lat : test_latitudes_deg()) {
    for (double lon : test_longitudes_deg()) {
      for (double alt : test_altitudes_m()) {
        const Geodetic in{lat * kRadPerDeg, lon * kRadPerDeg, alt};
        const Eigen::Vector3d p = geodetic_to_ecef(in);
        const Geodetic out = ecef_to_geodetic(p);
        SCOPED_TRACE(testing::Message() << "lat " << lat << " lon " << lon << " alt " << alt);
        EXPECT_NEAR(out.latitude_rad, in.latitude_rad, kRoundTripAngleTolRad);
        EXPECT_NEAR(out.altitude_m, in.altitude_m, kRoundTripHeightTolM);
        // at the poles the longitude is whatever atan2 makes of x, y ~ 1e-10 m: compare points
        if (std::abs(lat) < 90.0) {
          EXPECT_LT(angle_difference(out.longitude_rad, in.longitude_rad), kRoundTripAngleTolRad);
        }
        EXPECT_LT((geodetic_to_ecef(out) - p).norm(), kRoundTripPointTolM);
        worst_angle = std::max(worst_angle, std::abs(out.latitude_rad - in.latitude_rad));
        worst_height = std::max(worst_height, std::abs(out.altitude_m - in.altitude_m));
      }
    }
  }
  std::printf("geodetic round trip: worst latitude %.2e rad, worst height %.2e m\n", worst_angle,
              worst_height);
}

TEST(GeodesyEcef, EcefRoundTripRandomPoints) {
  // random directions and radii from 100 km below the surface to beyond geostationary, plus
  // points within a metre of the polar axis
  std::mt19937_64 rng(20240603);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> radius(6.25e6, 4.3e7);
  std::uniform_real_distribution<double> near_axis(-1.0, 1.0);
  for (int i = 0; i < 4000; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    p *= radius(rng);
    if (i % 10 == 0) p = {near_axis(rng), near_axis(rng), p.z()};
    const Eigen::Vector3d back = geodetic_to_ecef(ecef_to_geodetic(p));
    ASSERT_LT((back - p).norm(), kRoundTripPointTolM) << p.transpose();
  }
}

TEST(GeodesyOrientation, DisMdCheckValue) {
  const EulerAngles dis =
      dis_angles_from_attitude({20 * kRadPerDeg, 10 * kRadPerDeg, 5 * kRadPerDeg},
                               36.5973 * kRadPerDeg, -121.8731 * kRadPerDeg);
  EXPECT_NEAR(dis.psi_rad / kRadPerDeg, 18.881, kCheckAngleTolDeg);
  EXPECT_NEAR(dis.theta_rad / kRadPerDeg, -57.832, kCheckAngleTolDeg);
  EXPECT_NEAR(dis.phi_rad / kRadPerDeg, -143.952, kCheckAngleTolDeg);
}

TEST(GeodesyOrientation, DisMdFormulaOnTheMatrices) {
  // psi = atan2(M01, M00), theta = -asin(M02), phi = atan2(M12, M22), M = R_ned->body R_ecef->ned
  const double lat = -33.87 * kRadPerDeg, lon = 151.21 * kRadPerDeg;
  const EulerAngles hpr{-135 * kRadPerDeg, 25 * kRadPerDeg, -70 * kRadPerDeg};
  const Eigen::Matrix3d m =
      quaternion_of(hpr).toRotationMatrix().transpose() * ecef_to_ned_matrix(lat, lon);
  const EulerAngles dis = dis_angles_from_attitude(hpr, lat, lon);
  EXPECT_NEAR(dis.psi_rad, std::atan2(m(0, 1), m(0, 0)), kAttitudeTolRad);
  EXPECT_NEAR(dis.theta_rad, -std::asin(m(0, 2)), kAttitudeTolRad);
  EXPECT_NEAR(dis.phi_rad, std::atan2(m(1, 2), m(2, 2)), kAttitudeTolRad);
}

TEST(GeodesyOrientation, LocalRoundTripEverywhere) {
  const std::vector<EulerAngles> attitudes = {
      {0, 0, 0},
      {20 * kRadPerDeg, 10 * kRadPerDeg, 5 * kRadPerDeg},
      {-179 * kRadPerDeg, -89 * kRadPerDeg, 170 * kRadPerDeg},
      {95 * kRadPerDeg, 60 * kRadPerDeg, -45 * kRadPerDeg},
      {3 * kRadPerDeg, 90 * kRadPerDeg, 0}};
  for (double lat : test_latitudes_deg()) {
    for (double lon : test_longitudes_deg()) {
      for (const EulerAngles& hpr : attitudes) {
        const EulerAngles dis = dis_angles_from_attitude(hpr, lat * kRadPerDeg, lon * kRadPerDeg);
        const EulerAngles back = attitude_from_dis_angles(dis, lat * kRadPerDeg, lon * kRadPerDeg);
        // locked in the local frame (pitch 90) or in ECEF (e.g. heading north on the equator)
        const bool locked = std::abs(std::abs(hpr.theta_rad) - std::numbers::pi / 2) < 1e-9 ||
                            std::cos(dis.theta_rad) < 1e-7;
        ASSERT_LT(attitude_difference(quaternion_of(back), quaternion_of(hpr)),
                  locked ? kNearLockTolRad : kAttitudeTolRad)
            << "lat " << lat << " lon " << lon << " heading " << hpr.psi_rad;
      }
    }
  }
}

TEST(GeodesyOrientation, GimbalLockAtNullIsland) {
  // at 0 N 0 E north is +z, east +y, down -x: a level aircraft heading north has theta = -90 deg
  const EulerAngles north = dis_angles_from_attitude({0, 0, 0}, 0, 0);
  EXPECT_NEAR(north.theta_rad, -std::numbers::pi / 2, 1e-7);
  const Eigen::Quaterniond level_north = ned_to_ecef_rotation(0, 0);
  EXPECT_LT(attitude_difference(orientation_from_dis_angles(north), level_north), kAttitudeTolRad);

  // flying north across the equator passes the lock: within 1e-12 rad of it the attitude survives
  for (double lat : {1e-15, -3e-13, 1e-12, 1e-9, 1e-6}) {
    const EulerAngles dis = dis_angles_from_attitude({0, 0, 15 * kRadPerDeg}, lat, 0.3);
    const Eigen::Quaterniond expected =
        ned_to_ecef_rotation(lat, 0.3) * quaternion_of({0, 0, 15 * kRadPerDeg});
    EXPECT_LT(attitude_difference(orientation_from_dis_angles(dis), expected), kNearLockTolRad)
        << lat;
  }

  // heading east there: body x = +y, body y (south) = -z, body z (down) = -x: psi 90, phi -90
  const EulerAngles east = dis_angles_from_attitude({90 * kRadPerDeg, 0, 0}, 0, 0);
  EXPECT_NEAR(east.psi_rad, 90 * kRadPerDeg, kAttitudeTolRad);
  EXPECT_NEAR(east.theta_rad, 0, kAttitudeTolRad);
  EXPECT_NEAR(east.phi_rad, -90 * kRadPerDeg, kAttitudeTolRad);
}

TEST(GeodesyOrientation, NedRotationIsTheDisMdMatrix) {
  for (double lat : test_latitudes_deg()) {
    for (double lon : test_longitudes_deg()) {
      const Eigen::Matrix3d from_quaternion =
          ned_to_ecef_rotation(lat * kRadPerDeg, lon * kRadPerDeg).toRotationMatrix();
      const Eigen::Matrix3d from_formula =
          ecef_to_ned_matrix(lat * kRadPerDeg, lon * kRadPerDeg).transpose();
      ASSERT_LT((from_quaternion - from_formula).norm(), kRotationTol) << lat << " " << lon;
      ASSERT_LT((from_formula.transpose() - geometric_ned_axes(lat * kRadPerDeg, lon * kRadPerDeg))
                    .norm(),
                1e-9)
          << lat << " " << lon;
    }
  }
}

TEST(GeodesyTangentPlane, OriginAndStraightUp) {
  const TangentPlane plane(kNps);
  EXPECT_LT(plane.ned_from_ecef(plane.origin_ecef_m()).norm(), 1e-9);
  Geodetic above = kNps;
  above.altitude_m += 1000.0;
  EXPECT_LT((plane.ned_from_ecef(geodetic_to_ecef(above)) - Eigen::Vector3d(0, 0, -1000)).norm(),
            1e-8);
}

TEST(GeodesyTangentPlane, FarAwayEntityIsTheRotatedEcefDifference) {
  const TangentPlane plane(kNps);
  const Eigen::Matrix3d axes = geometric_ned_axes(kNps.latitude_rad, kNps.longitude_rad);
  const std::vector<Geodetic> far = {
      {-33.87 * kRadPerDeg, 151.21 * kRadPerDeg, 10000.0},  // Sydney
      {90 * kRadPerDeg, 0, 0},                              // north pole
      {-36.597 * kRadPerDeg, 58.126 * kRadPerDeg, 0},       // antipode
      {0, 180 * kRadPerDeg, 0},                             // equator on the antimeridian
      {0, -179.9999999 * kRadPerDeg, 3.6e7},                // beyond it, geostationary height
  };
  for (const Geodetic& g : far) {
    const Eigen::Vector3d p = geodetic_to_ecef(g);
    const Eigen::Vector3d d = p - plane.origin_ecef_m();
    const Eigen::Vector3d ned = plane.ned_from_ecef(p);
    EXPECT_LT((ned - axes * d).norm(), 1e-9 * d.norm());
    EXPECT_NEAR(ned.norm(), d.norm(), 1e-9 * d.norm());
    EXPECT_LT((plane.ecef_from_ned(ned) - p).norm(), kRoundTripPointTolM);
  }

  // the antipode is straight down, through the earth
  const Eigen::Vector3d antipode = plane.ned_from_ecef(
      geodetic_to_ecef({-kNps.latitude_rad, kNps.longitude_rad + std::numbers::pi, 0}));
  EXPECT_GT(antipode.z(), 1.2e7);
  EXPECT_LT(std::hypot(antipode.x(), antipode.y()), 1e5);
}

TEST(GeodesyTangentPlane, RoundTripsOfPointsVectorsAttitudes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-2e7, 2e7), angle(-3.14, 3.14);
  for (const Geodetic& origin :
       {kNps, Geodetic{89.9999 * kRadPerDeg, 10 * kRadPerDeg, 0},
        Geodetic{-45, 180 * kRadPerDeg, 100}, Geodetic{0, -179.99999 * kRadPerDeg, -50}}) {
    const TangentPlane plane(origin);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d ned(coordinate(rng), coordinate(rng), coordinate(rng));
      EXPECT_LT((plane.ned_from_ecef(plane.ecef_from_ned(ned)) - ned).norm(), kRoundTripPointTolM);
      const Eigen::Vector3d v(coordinate(rng) * 1e-5, coordinate(rng) * 1e-5,
                              coordinate(rng) * 1e-5);
      EXPECT_LT((plane.ned_vector_from_ecef(plane.ecef_vector_from_ned(v)) - v).norm(),
                kRotationTol * 1e3);
      // a velocity is only rotated, never shifted by the origin
      EXPECT_LT((plane.ecef_vector_from_ned(v) -
                 (plane.ecef_from_ned(v) - plane.ecef_from_ned(Eigen::Vector3d::Zero())))
                    .norm(),
                1e-8);
      const Eigen::Quaterniond q = quaternion_of({angle(rng), 0.5 * angle(rng), angle(rng)});
      EXPECT_LT(attitude_difference(
                    plane.attitude_from_orientation(plane.orientation_from_attitude(q)), q),
                kAttitudeTolRad);
    }
  }
}

// an exercise origin in degrees, over a grid of the globe: straight down is the geodetic point
// lower by as much, north and east are the geometric axes, and points within 100 km go there and
// back to within 1e-9 m
TEST(GeodesyTangentPlane, ExerciseOriginInDegreesAgreesWithClosedForms) {
  constexpr double kClosedFormTolM = 1e-8;  // a few ulps of an ECEF coordinate (~6.4e6 m)
  constexpr double kGridRoundTripTolM = 1e-9;
  for (double lat_deg = -89.0; lat_deg <= 89.0; lat_deg += 7.3) {
    for (double lon_deg = -180.0; lon_deg <= 180.0; lon_deg += 17.1) {
      const Geodetic origin = geodetic_from_deg(lat_deg, lon_deg, 250.0);
      // the multiplying form, degrees times (pi / 180)
      ASSERT_EQ(origin.latitude_rad, lat_deg * (std::numbers::pi / 180.0));
      ASSERT_EQ(origin.longitude_rad, lon_deg * (std::numbers::pi / 180.0));
      const TangentPlane plane(origin);

      const double down_m = 1234.5;
      const Eigen::Vector3d below =
          geodetic_to_ecef({origin.latitude_rad, origin.longitude_rad, origin.altitude_m - down_m});
      EXPECT_LT((plane.ecef_from_ned({0, 0, down_m}) - below).norm(), kClosedFormTolM)
          << lat_deg << ", " << lon_deg;

      const Eigen::Matrix3d axes = geometric_ned_axes(origin.latitude_rad, origin.longitude_rad);
      const Eigen::Vector3d north_east(3000.0, -4000.0, 0.0);
      EXPECT_LT((plane.ecef_from_ned(north_east) -
                 (geodetic_to_ecef(origin) + axes.transpose() * north_east))
                    .norm(),
                kClosedFormTolM)
          << lat_deg << ", " << lon_deg;

      for (const Eigen::Vector3d& ned :
           {Eigen::Vector3d(1e5, -2e4, 3e3), Eigen::Vector3d(-7e4, 9e4, -1e4),
            Eigen::Vector3d(0.25, 0.5, -0.125)}) {
        EXPECT_LT((plane.ned_from_ecef(plane.ecef_from_ned(ned)) - ned).norm(), kGridRoundTripTolM)
            << lat_deg << ", " << lon_deg;
      }
    }
  }
}

TEST(GeodesyTangentPlane, AttitudeAtTheOriginAgreesWithLocalConversion) {
  const TangentPlane plane(kNps);
  const EulerAngles hpr{20 * kRadPerDeg, 10 * kRadPerDeg, 5 * kRadPerDeg};
  const EulerAngles via_plane =
      dis_angles_from_orientation(plane.orientation_from_attitude(quaternion_of(hpr)));
  const EulerAngles via_local =
      dis_angles_from_attitude(hpr, kNps.latitude_rad, kNps.longitude_rad);
  EXPECT_NEAR(via_plane.psi_rad, via_local.psi_rad, kAttitudeTolRad);
  EXPECT_NEAR(via_plane.theta_rad, via_local.theta_rad, kAttitudeTolRad);
  EXPECT_NEAR(via_plane.phi_rad, via_local.phi_rad, kAttitudeTolRad);
}

}  // namespace
}  // namespace disnode::dyn
