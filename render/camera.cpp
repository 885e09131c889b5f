#include "render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dynamics/units.hpp"
#include "render/error.hpp"
#include "render/mesh.hpp"
#include "render/scene.hpp"

namespace disnode::render {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

const EntitySnapshot* find_entity(const WorldSnapshot& world, std::uint64_t id) {
  for (const EntitySnapshot& e : world.entities) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

// the piloted entity; throws when there is none
const EntitySnapshot& piloted(const WorldSnapshot& world, const char* view) {
  if (!world.camera.piloted_id) {
    throw Error(std::string("the ") + view + " view needs a piloted aircraft and there is none");
  }
  const EntitySnapshot* e = find_entity(world, *world.camera.piloted_id);
  if (e == nullptr) {
    throw Error(std::string("the ") + view + " view needs the piloted aircraft (entity " +
                std::to_string(*world.camera.piloted_id) + ") and it is not in the snapshot");
  }
  return *e;
}

// the piloted entity, else the first; nullptr when there are none
const EntitySnapshot* followed(const WorldSnapshot& world) {
  if (world.camera.piloted_id) {
    if (const EntitySnapshot* e = find_entity(world, *world.camera.piloted_id)) return e;
  }
  return world.entities.empty() ? nullptr : &world.entities.front();
}

// the horizontal direction an aircraft flies in; the belly's when the nose is vertical
Vector3d level_forward(const Eigen::Quaterniond& attitude) {
  const Matrix3d c = attitude.normalized().toRotationMatrix();
  Vector3d forward(c(0, 0), c(1, 0), 0);
  if (forward.norm() < 1e-6) forward = Vector3d(c(0, 2), c(1, 2), 0);
  return forward.normalized();
}

CameraPose cockpit(const WorldSnapshot& world, const CameraSettings& settings) {
  const EntitySnapshot& own = piloted(world, "cockpit");
  const Matrix3d body_to_ned = own.attitude_body_to_ned.normalized().toRotationMatrix();
  CameraPose pose;
  pose.subject = static_cast<std::size_t>(&own - world.entities.data());
  pose.position_ned_m = own.position_ned_m + body_to_ned * shape_dimensions(own.shape).eye_body_m;
  pose.camera_to_ned = body_to_ned;
  pose.vfov_rad = settings.cockpit_vfov_deg * kRadPerDeg;
  return pose;
}

CameraPose chase(const WorldSnapshot& world, const CameraSettings& settings) {
  const EntitySnapshot* target = followed(world);
  if (target == nullptr) {
    throw Error("the chase view needs an aircraft to follow and the snapshot has none");
  }
  const double length_m = shape_dimensions(target->shape).length_m;
  CameraPose pose;
  pose.subject = static_cast<std::size_t>(target - world.entities.data());
  pose.position_ned_m =
      target->position_ned_m -
      settings.chase_distance_lengths * length_m * level_forward(target->attitude_body_to_ned) -
      settings.chase_height_lengths * length_m * Vector3d::UnitZ();
  pose.camera_to_ned = look_at(pose.position_ned_m, target->position_ned_m);
  pose.vfov_rad = settings.chase_vfov_deg * kRadPerDeg;
  return pose;
}

// the tower's subject: the selected aircraft, else (none selected, or gone) the first one;
// nullptr when none can be looked at (none, or not finite, or at the tower itself)
const EntitySnapshot* tower_subject(const WorldSnapshot& world, const Vector3d& tower_ned_m) {
  const auto usable = [&](const EntitySnapshot* e) {
    return e != nullptr && e->position_ned_m.allFinite() &&
           (e->position_ned_m - tower_ned_m).norm() > 1.0;
  };
  if (world.camera.tower_target_id) {
    const EntitySnapshot* selected = find_entity(world, *world.camera.tower_target_id);
    if (usable(selected)) return selected;
  }
  for (const EntitySnapshot& e : world.entities) {
    if (usable(&e)) return &e;
  }
  return nullptr;
}

CameraPose tower(const WorldSnapshot& world, const CameraSettings& settings) {
  // beside the runway; down it at its 36 threshold, wide, when there is no aircraft to look at
  CameraPose pose;
  pose.position_ned_m = world.camera.tower_position_ned_m.value_or(kDefaultTowerNed_m);
  pose.vfov_rad = settings.tower_vfov_deg * kRadPerDeg;
  pose.near_m = 1.0;
  pose.far_m = 40000.0;
  const EntitySnapshot* subject = tower_subject(world, pose.position_ned_m);
  if (subject == nullptr) {
    pose.camera_to_ned = look_at(pose.position_ned_m, Vector3d(-0.5 * kRunwayLength_m, 0, 0));
    return pose;
  }

  // turned to the subject and zoomed in until its bounding sphere, diameter D at distance d,
  // spans tower_subject_units of height/480: (240 / tan(vfov / 2)) D / d of them
  pose.subject = static_cast<std::size_t>(subject - world.entities.data());
  pose.camera_to_ned = look_at(pose.position_ned_m, subject->position_ned_m);
  const double distance_m = (subject->position_ned_m - pose.position_ned_m).norm();
  const double diameter_m = 2 * shape_dimensions(subject->shape).bounding_radius_m();
  const double tan_half = std::min(std::tan(0.5 * pose.vfov_rad),
                                   240 * diameter_m / (settings.tower_subject_units * distance_m));
  pose.vfov_rad = 2 * std::atan(tan_half);

  // depth resolution where the subject is (a narrow view shows little nearer than it)
  pose.near_m = std::max(1.0, 0.25 * distance_m);
  pose.far_m = std::max(pose.far_m, 2 * distance_m);
  return pose;
}

CameraPose map(const WorldSnapshot& world, double aspect, const CameraSettings& settings) {
  // the extent of the runway, the entities and their trails (skipping non-finite points)
  Eigen::AlignedBox3d box;
  box.extend(Vector3d(-0.5 * kRunwayLength_m, 0, 0));
  box.extend(Vector3d(0.5 * kRunwayLength_m, 0, 0));
  for (const EntitySnapshot& e : world.entities) {
    if (e.position_ned_m.allFinite()) box.extend(e.position_ned_m);
    for (const Vector3d& p : e.trail_ned_m) {
      if (p.allFinite()) box.extend(p);
    }
  }

  // north up, east right; fit the north extent to the height and the east one to the width
  const Vector3d centre = box.center();
  const Vector3d size = box.sizes();
  CameraPose pose;
  pose.orthographic = true;
  pose.half_height_m =
      std::max({settings.map_min_half_height_m, 0.5 * settings.map_margin * size.x(),
                0.5 * settings.map_margin * size.y() / aspect});
  const double top_m = std::min(box.min().z(), 0.0) - 1000.0;
  pose.position_ned_m = Vector3d(centre.x(), centre.y(), top_m);
  pose.camera_to_ned.col(0) = Vector3d::UnitZ();   // forward: down
  pose.camera_to_ned.col(1) = Vector3d::UnitY();   // right: east
  pose.camera_to_ned.col(2) = -Vector3d::UnitX();  // image down: south
  pose.near_m = 1.0;
  pose.far_m = -top_m + 1000.0;
  return pose;
}

}  // namespace

Matrix3d look_at(const Vector3d& eye_ned_m, const Vector3d& target_ned_m) {
  const Vector3d down = Vector3d::UnitZ();
  Vector3d forward = target_ned_m - eye_ned_m;
  if (forward.norm() < 1e-9) forward = Vector3d::UnitX();
  forward.normalize();
  Vector3d right = down.cross(forward);
  if (right.norm() < 1e-9) right = Vector3d::UnitY();  // looking straight up or down
  right.normalize();
  Matrix3d axes;
  axes.col(0) = forward;
  axes.col(1) = right;
  axes.col(2) = forward.cross(right);
  return axes;
}

View drawable_view(View wanted, const WorldSnapshot& world) {
  const bool can = wanted == View::cockpit
                       ? world.camera.piloted_id && find_entity(world, *world.camera.piloted_id)
                   : wanted == View::chase ? !world.entities.empty()
                                           : true;
  return can ? wanted : View::tower;
}

CameraPose camera_pose(const WorldSnapshot& world, double aspect, const CameraSettings& settings) {
  switch (world.camera.view) {
    case View::cockpit:
      return cockpit(world, settings);
    case View::chase:
      return chase(world, settings);
    case View::tower:
      return tower(world, settings);
    case View::map:
      return map(world, aspect, settings);
  }
  throw Error("unknown view");
}

bool sphere_visible(const CameraPose& pose, double aspect, const Vector3d& centre_ned_m,
                    double radius_m) {
  // the centre in camera axes: forward, right, down
  const Vector3d c = pose.camera_to_ned.transpose() * (centre_ned_m - pose.position_ned_m);
  const double r = radius_m;
  if (c.x() < pose.near_m - r || c.x() > pose.far_m + r) return false;
  if (pose.orthographic) {
    return std::abs(c.y()) <= pose.half_height_m * aspect + r &&
           std::abs(c.z()) <= pose.half_height_m + r;
  }

  // distances outside the side planes, each through the eye
  const double tan_v = std::tan(0.5 * pose.vfov_rad), tan_h = tan_v * aspect;
  return (std::abs(c.y()) - c.x() * tan_h) <= r * std::sqrt(1 + tan_h * tan_h) &&
         (std::abs(c.z()) - c.x() * tan_v) <= r * std::sqrt(1 + tan_v * tan_v);
}

Eigen::Matrix3f view_rotation(const CameraPose& pose) {
  // camera (forward, right, down) to eye (right, up, backwards)
  Matrix3d camera_to_eye;
  camera_to_eye << 0, 1, 0,  //
      0, 0, -1,              //
      -1, 0, 0;
  return (camera_to_eye * pose.camera_to_ned.transpose()).cast<float>();
}

Eigen::Matrix4f projection(const CameraPose& pose, double aspect) {
  const double n = pose.near_m, f = pose.far_m;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  if (pose.orthographic) {
    const double h = pose.half_height_m, w = h * aspect;
    m(0, 0) = 1 / w;
    m(1, 1) = 1 / h;
    m(2, 2) = -2 / (f - n);
    m(2, 3) = -(f + n) / (f - n);
    m(3, 3) = 1;
  } else {
    const double t = 1 / std::tan(0.5 * pose.vfov_rad);
    m(0, 0) = t / aspect;
    m(1, 1) = t;
    m(2, 2) = (f + n) / (n - f);
    m(2, 3) = 2 * f * n / (n - f);
    m(3, 2) = -1;
  }
  return m.cast<float>();
}

}  // namespace disnode::render
