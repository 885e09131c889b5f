#include "dynamics/intercept.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace disnode::dyn {
namespace {

TEST(ClosestApproach, ExactForStraightLinesWithinTheFrame) {
  // passing 3 m abeam half-way through the frame
  const Approach mid = closest_approach({10, 3, 0}, {-10, 3, 0});
  EXPECT_DOUBLE_EQ(mid.fraction, 0.5);
  EXPECT_DOUBLE_EQ(mid.distance_m, 3);
  // still closing at the frame's end: its end
  const Approach closing = closest_approach({10, 4, 0}, {5, 4, 0});
  EXPECT_DOUBLE_EQ(closing.fraction, 1);
  EXPECT_DOUBLE_EQ(closing.distance_m, std::hypot(5.0, 4.0));
  // already opening: its start
  const Approach opening = closest_approach({1, 1, 1}, {2, 2, 2});
  EXPECT_DOUBLE_EQ(opening.fraction, 0);
  EXPECT_DOUBLE_EQ(opening.distance_m, std::sqrt(3.0));
  // not moving apart at all
  const Approach still = closest_approach({0, 0, 7}, {0, 0, 7});
  EXPECT_DOUBLE_EQ(still.distance_m, 7);
}

TEST(ProportionalNavigation, OnACollisionCourseItDoesNotTurn) {
  // target crossing at 150 m/s; the missile led so that the bearing stays constant
  const Eigen::Vector3d target(2000, 0, 0), target_velocity(0, 150, 0);
  const double speed = 600;
  const double lead = std::asin(150 / speed);
  MissileKinematics m{.velocity_mps = speed * Eigen::Vector3d(std::cos(lead), std::sin(lead), 0)};
  const Eigen::Vector3d a =
      navigation_acceleration(m, target, target_velocity, {.max_acceleration_mps2 = 1e6});
  EXPECT_LT(a.norm(), 1e-9);
}

TEST(ProportionalNavigation, TurnsNoFasterThanItsLimitAndKeepsItsSpeed) {
  const Guidance guidance{.navigation_constant = 4, .max_acceleration_mps2 = 20 * 9.80665};
  MissileKinematics m{.velocity_mps = {600, 0, 0}};
  const Eigen::Vector3d target(300, 300, 0);  // far off the nose: the limit binds
  const double dt = 0.01;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d before = m.velocity_mps;
    guide(m, target, Eigen::Vector3d::Zero(), guidance, dt);
    EXPECT_NEAR(m.velocity_mps.norm(), 600, 1e-9);
    EXPECT_LE(m.acceleration_mps2.norm(), guidance.max_acceleration_mps2 * (1 + 1e-12));
    // a turn of at most a dt / v per step (the chord of the turn, not more)
    const double turned =
        std::acos(std::clamp(before.dot(m.velocity_mps) / (600.0 * 600.0), -1.0, 1.0));
    EXPECT_LE(turned, guidance.max_acceleration_mps2 * dt / 600 + 1e-12);
    EXPECT_NEAR(m.acceleration_mps2.dot(before), 0, 1e-6);  // lateral only
  }
}

TEST(ProportionalNavigation, HitsAStraightFlyingCrosserItDidNotLeadAtLaunch) {
  const Guidance guidance{.navigation_constant = 4, .max_acceleration_mps2 = 30 * 9.80665};
  MissileKinematics m{.velocity_mps = {600, 0, 0}};
  Eigen::Vector3d target(3000, -500, 0);
  const Eigen::Vector3d target_velocity(0, 200, 0);
  const double dt = 1.0 / 60;
  double nearest = 1e9;
  for (int k = 0; k < 60 * 10; ++k) {
    const Eigen::Vector3d from = m.position_m, target_from = target;
    guide(m, target, target_velocity, guidance, dt);
    target += target_velocity * dt;
    nearest =
        std::min(nearest, closest_approach(target_from - from, target - m.position_m).distance_m);
  }
  EXPECT_LT(nearest, 2.0);
}

TEST(Ballistics, ARoundDropsAsGravitySays) {
  const Eigen::Vector3d p = ballistic_position({0, 0, -1000}, {1000, 0, 0}, {0, 0, 9.80665}, 0.4);
  EXPECT_DOUBLE_EQ(p.x(), 400);
  EXPECT_NEAR(p.z(), -1000 + 0.5 * 9.80665 * 0.16, 1e-12);
}

}  // namespace
}  // namespace disnode::dyn
