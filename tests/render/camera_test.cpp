// Tests render/camera.hpp: where each view puts the camera, the GL matrices, and the errors of
// views that need an aircraft the snapshot does not have.

#include "render/camera.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "render/error.hpp"
#include "render/mesh.hpp"
#include "render/scene.hpp"
#include "tests/render/fixtures.hpp"

namespace disnode::render {
namespace {

using Eigen::Vector3d;

constexpr double kTol = 1e-9;
using test::kAspect;

// the message of the Error that camera_pose throws, or "" when it throws none
std::string pose_error(const WorldSnapshot& world) {
  try {
    camera_pose(world, kAspect, {});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

EntitySnapshot entity(std::uint64_t id, const Vector3d& position, double heading_rad = 0) {
  EntitySnapshot e;
  e.id = id;
  e.position_ned_m = position;
  e.attitude_body_to_ned = test::euler_attitude(heading_rad, 0, 0);
  return e;
}

TEST(CameraPose, CockpitSitsAtTheEyePointLookingAlongTheNose) {
  const WorldSnapshot world =
      test::piloted_snapshot(30 * kRadPerDeg, 10 * kRadPerDeg, -20 * kRadPerDeg, 500);
  const CameraPose pose = camera_pose(world, kAspect, {});
  const Eigen::Matrix3d c = world.entities[0].attitude_body_to_ned.toRotationMatrix();
  const Vector3d eye =
      world.entities[0].position_ned_m + c * shape_dimensions(Shape::small_jet).eye_body_m;
  EXPECT_LT((pose.position_ned_m - eye).norm(), kTol);
  EXPECT_LT((pose.camera_to_ned - c).norm(), kTol);
  EXPECT_FALSE(pose.orthographic);
  EXPECT_NEAR(pose.vfov_rad, 60 * kRadPerDeg, kTol);
}

TEST(CameraPose, CockpitWithoutAPilotedAircraftIsAnError) {
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0);
  world.camera.piloted_id.reset();
  EXPECT_NE(pose_error(world).find("needs a piloted aircraft"), std::string::npos);
  world.camera.piloted_id = 99;  // not among the entities
  const std::string missing = pose_error(world);
  EXPECT_NE(missing.find("entity 99"), std::string::npos) << missing;
}

TEST(CameraPose, ChaseIsBehindAndAboveLookingAtTheAircraft) {
  WorldSnapshot world =
      test::piloted_snapshot(90 * kRadPerDeg, 5 * kRadPerDeg, 30 * kRadPerDeg, 400);
  world.camera.view = View::chase;
  const CameraPose pose = camera_pose(world, kAspect, {});
  const Vector3d target = world.entities[0].position_ned_m;
  const Vector3d to_target = target - pose.position_ned_m;
  // heading east: the camera is west of the aircraft and higher
  EXPECT_GT(to_target.y(), 0);
  EXPECT_NEAR(to_target.x(), 0, 1e-6);
  EXPECT_GT(to_target.z(), 0);
  EXPECT_LT((pose.camera_to_ned.col(0) - to_target.normalized()).norm(), kTol);
  // level: the camera's right axis is horizontal
  EXPECT_NEAR(pose.camera_to_ned.col(1).z(), 0, kTol);
  EXPECT_NEAR(pose.camera_to_ned.determinant(), 1, kTol);
}

TEST(CameraPose, ChaseFollowsTheFirstEntityWithoutAPilotAndFailsWithNone) {
  WorldSnapshot world;
  world.camera.view = View::chase;
  EXPECT_NE(pose_error(world).find("chase"), std::string::npos);
  world.entities.push_back(entity(3, {1000, 0, -200}));
  const CameraPose pose = camera_pose(world, kAspect, {});
  EXPECT_LT(pose.position_ned_m.x(), 1000);  // behind a north-flying aircraft
}

TEST(CameraPose, ADrawableViewIsTheOneAskedForWhenItCanBeAndTheTowerWhenNot) {
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0);
  for (const View view : {View::cockpit, View::chase, View::tower, View::map}) {
    EXPECT_EQ(drawable_view(view, world), view);
  }
  world.camera.piloted_id = 99;  // the piloted aircraft left
  EXPECT_EQ(drawable_view(View::cockpit, world), View::tower);
  EXPECT_EQ(drawable_view(View::chase, world), View::chase);
  world.entities.clear();  // every aircraft left
  EXPECT_EQ(drawable_view(View::chase, world), View::tower);
  EXPECT_EQ(drawable_view(View::map, world), View::map);
  // and what it gives can be drawn: every view falls back to one without an error
  for (const View view : {View::cockpit, View::chase, View::tower, View::map}) {
    world.camera.view = drawable_view(view, world);
    EXPECT_EQ(pose_error(world), "") << view_name(view);
  }
}

TEST(CameraPose, ChaseOfAVerticalClimbStaysFinite) {
  WorldSnapshot world = test::piloted_snapshot(0, 90 * kRadPerDeg, 0, 400);
  world.camera.view = View::chase;
  const CameraPose pose = camera_pose(world, kAspect, {});
  EXPECT_TRUE(pose.position_ned_m.allFinite());
  EXPECT_TRUE(pose.camera_to_ned.allFinite());
  EXPECT_LT(pose.position_ned_m.x(), 0);  // behind: the climb started northwards
}

// how many units of height/480 the bounding sphere of an aircraft of shape at position spans in
// the pose, by a pinhole camera: (240 / tan(vfov / 2)) diameter / distance
double tower_subject_units(const CameraPose& pose, Shape shape, const Vector3d& position) {
  return 240 / std::tan(0.5 * pose.vfov_rad) * 2 * shape_dimensions(shape).bounding_radius_m() /
         (position - pose.position_ned_m).norm();
}

TEST(CameraPose, TowerStaysBesideTheRunwayAndZoomsOnTheFirstAircraft) {
  WorldSnapshot world;
  world.camera.view = View::tower;
  world.entities.push_back(entity(1, {-3000, 0, -300}));
  world.entities.push_back(entity(2, {500, -100, -300}));
  const CameraSettings settings;
  for (const Vector3d& position : {Vector3d(-3000, 0, -300), Vector3d(12000, -8000, -3000),
                                   Vector3d(40, 280, -45), Vector3d(-45000, 0, -900)}) {
    world.entities[0].position_ned_m = position;
    const CameraPose pose = camera_pose(world, kAspect, settings);
    EXPECT_LT((pose.position_ned_m - kDefaultTowerNed_m).norm(), kTol);
    const Vector3d to_subject = (position - pose.position_ned_m).normalized();
    EXPECT_LT((pose.camera_to_ned.col(0) - to_subject).norm(), kTol) << position.transpose();
    ASSERT_TRUE(pose.subject.has_value());
    EXPECT_EQ(*pose.subject, 0u);

    // never wider than the tower's widest; exactly the set size where that is too wide
    EXPECT_LE(pose.vfov_rad, settings.tower_vfov_deg * kRadPerDeg + kTol);
    const double units = tower_subject_units(pose, Shape::generic, position);
    EXPECT_GE(units, settings.tower_subject_units - 1e-6) << position.transpose();
    if (pose.vfov_rad < settings.tower_vfov_deg * kRadPerDeg - kTol) {
      EXPECT_NEAR(units, settings.tower_subject_units, 1e-6) << position.transpose();
    }

    // the subject inside the depth range
    const double along_m = pose.camera_to_ned.col(0).dot(position - pose.position_ned_m);
    EXPECT_LT(pose.near_m, along_m);
    EXPECT_GT(pose.far_m, along_m);
  }

  // a tower position from the snapshot moves it
  world.camera.tower_position_ned_m = Vector3d(10, 20, -30);
  EXPECT_LT((camera_pose(world, kAspect, settings).position_ned_m - Vector3d(10, 20, -30)).norm(),
            kTol);
}

TEST(CameraPose, TowerWithoutAircraftLooksAtTheRunway36Threshold) {
  WorldSnapshot world;
  world.camera.view = View::tower;
  const CameraPose pose = camera_pose(world, kAspect, {});
  const Vector3d threshold(-0.5 * kRunwayLength_m, 0, 0);
  EXPECT_LT((pose.camera_to_ned.col(0) - (threshold - pose.position_ned_m).normalized()).norm(),
            kTol);
}

TEST(CameraPose, TowerTurnsToFollowItsTarget) {
  WorldSnapshot world;
  world.camera.view = View::tower;
  world.entities.push_back(entity(1, {-3000, 0, -300}));
  world.entities.push_back(entity(7, {2000, 4000, -800}));
  world.camera.tower_target_id = 7;
  const CameraPose pose = camera_pose(world, kAspect, {});
  EXPECT_LT((pose.position_ned_m - kDefaultTowerNed_m).norm(), kTol);
  const Vector3d to_target = (world.entities[1].position_ned_m - pose.position_ned_m).normalized();
  EXPECT_LT((pose.camera_to_ned.col(0) - to_target).norm(), kTol);
  ASSERT_TRUE(pose.subject.has_value());
  EXPECT_EQ(*pose.subject, 1u);

  // a target that is not there (or gone): the first aircraft again
  world.camera.tower_target_id = 99;
  const CameraPose first = camera_pose(world, kAspect, {});
  const Vector3d to_first = (world.entities[0].position_ned_m - first.position_ned_m).normalized();
  EXPECT_LT((first.camera_to_ned.col(0) - to_first).norm(), kTol);
  ASSERT_TRUE(first.subject.has_value());
  EXPECT_EQ(*first.subject, 0u);
}

TEST(CameraPose, MapIsNorthUpAndShowsEveryEntityAndTheRunway) {
  WorldSnapshot world;
  world.camera.view = View::map;
  world.entities.push_back(entity(1, {8000, -2000, -500}));
  world.entities.push_back(entity(2, {-6000, 9000, -3000}));
  world.entities[1].trail_ned_m = {{-7000, 9500, -3000}};
  const CameraPose pose = camera_pose(world, kAspect, {});
  ASSERT_TRUE(pose.orthographic);
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity();
  view.topLeftCorner<3, 3>() = view_rotation(pose);
  const Eigen::Matrix4f clip_of = projection(pose, kAspect) * view;
  const auto ndc = [&](const Vector3d& p) {
    const Eigen::Vector4f c = clip_of * (p - pose.position_ned_m).cast<float>().homogeneous();
    return Eigen::Vector3f(c.x() / c.w(), c.y() / c.w(), c.z() / c.w());
  };
  for (const Vector3d& p :
       {world.entities[0].position_ned_m, world.entities[1].position_ned_m,
        world.entities[1].trail_ned_m[0], Vector3d(1500, 0, 0), Vector3d(-1500, 0, 0)}) {
    const Eigen::Vector3f n = ndc(p);
    EXPECT_LE(std::abs(n.x()), 1.0f) << p.transpose();
    EXPECT_LE(std::abs(n.y()), 1.0f) << p.transpose();
    EXPECT_LE(std::abs(n.z()), 1.0f) << p.transpose();  // within the depth range
  }
  // north is up the screen, east to the right
  const Eigen::Vector3f centre = ndc(pose.position_ned_m + Vector3d(0, 0, 1000));
  EXPECT_GT(ndc(pose.position_ned_m + Vector3d(100, 0, 1000)).y(), centre.y());
  EXPECT_GT(ndc(pose.position_ned_m + Vector3d(0, 100, 1000)).x(), centre.x());
}

TEST(CameraPose, MapIgnoresNonFinitePositions) {
  WorldSnapshot world;
  world.camera.view = View::map;
  world.entities.push_back(entity(1, {std::nan(""), 0, -100}));
  world.entities[0].trail_ned_m = {{0, std::numeric_limits<double>::infinity(), 0}};
  const CameraPose pose = camera_pose(world, kAspect, {});
  EXPECT_TRUE(pose.position_ned_m.allFinite());
  EXPECT_NEAR(pose.half_height_m, CameraSettings{}.map_min_half_height_m, kTol);
}

TEST(ViewRotation, MapsCameraAxesToOpenGlEyeAxes) {
  CameraPose pose;
  pose.camera_to_ned =
      test::euler_attitude(40 * kRadPerDeg, -15 * kRadPerDeg, 70 * kRadPerDeg).toRotationMatrix();
  const Eigen::Matrix3f r = view_rotation(pose);
  const auto eye = [&](int axis) -> Eigen::Vector3f {
    return r * pose.camera_to_ned.col(axis).cast<float>();
  };
  EXPECT_LT((eye(0) - Eigen::Vector3f(0, 0, -1)).norm(), 1e-6f);  // forward: -z
  EXPECT_LT((eye(1) - Eigen::Vector3f(1, 0, 0)).norm(), 1e-6f);   // right: +x
  EXPECT_LT((eye(2) - Eigen::Vector3f(0, -1, 0)).norm(), 1e-6f);  // down: -y
}

TEST(Projection, PerspectivePutsTheFieldOfViewEdgeOnTheFrameEdge) {
  CameraPose pose;
  pose.vfov_rad = 60 * kRadPerDeg;
  const Eigen::Matrix4f p = projection(pose, kAspect);
  // a point 100 m ahead, 30 deg up: top edge; near and far planes at depth -1 and 1
  const Eigen::Vector4f top =
      p * Eigen::Vector4d(0, 100 * std::tan(30 * kRadPerDeg), -100, 1).cast<float>();
  EXPECT_NEAR(top.y() / top.w(), 1.0f, 1e-5f);
  const Eigen::Vector4f near = p * Eigen::Vector4d(0, 0, -pose.near_m, 1).cast<float>();
  const Eigen::Vector4f far = p * Eigen::Vector4d(0, 0, -pose.far_m, 1).cast<float>();
  EXPECT_NEAR(near.z() / near.w(), -1.0f, 1e-5f);
  EXPECT_NEAR(far.z() / far.w(), 1.0f, 1e-4f);
}

TEST(SphereVisible, InsideTheFrustumOrTouchingItOnly) {
  CameraPose pose;  // at the origin looking north, 60 deg high, 80 deg wide at 4:3
  pose.vfov_rad = 60 * kRadPerDeg;
  const double tan_h = std::tan(30 * kRadPerDeg) * kAspect;
  EXPECT_TRUE(sphere_visible(pose, kAspect, {100, 0, 0}, 1));
  EXPECT_FALSE(sphere_visible(pose, kAspect, {-100, 0, 0}, 1));  // behind
  EXPECT_TRUE(sphere_visible(pose, kAspect, {-0.4, 0, 0}, 1));   // straddles the near plane
  // just outside the right edge: hidden with a small radius, visible with a big one
  const Vector3d beyond(100, 100 * tan_h + 5, 0);
  EXPECT_FALSE(sphere_visible(pose, kAspect, beyond, 1));
  EXPECT_TRUE(sphere_visible(pose, kAspect, beyond, 5));
  EXPECT_FALSE(sphere_visible(pose, kAspect, {100, 0, 100 * std::tan(30 * kRadPerDeg) + 5}, 1));
  EXPECT_FALSE(sphere_visible(pose, kAspect, {pose.far_m + 10, 0, 0}, 1));
  // orthographic: a box
  pose.orthographic = true;
  pose.half_height_m = 50;
  EXPECT_TRUE(sphere_visible(pose, kAspect, {10, 50 * kAspect + 1, 0}, 2));
  EXPECT_FALSE(sphere_visible(pose, kAspect, {10, 0, 53}, 2));
}

TEST(LookAt, StraightDownIsFiniteAndRightHanded) {
  const Eigen::Matrix3d axes = look_at({0, 0, -100}, {0, 0, 0});
  EXPECT_TRUE(axes.allFinite());
  EXPECT_NEAR(axes.determinant(), 1, kTol);
  EXPECT_LT((axes.col(0) - Vector3d::UnitZ()).norm(), kTol);
}

TEST(ViewName, RoundTripsAndRejectsUnknownNames) {
  for (const View v : {View::cockpit, View::chase, View::tower, View::map}) {
    EXPECT_EQ(parse_view(view_name(v)), v);
  }
  EXPECT_FALSE(parse_view("sideways"));
  EXPECT_FALSE(parse_view(""));
}

}  // namespace
}  // namespace disnode::render
