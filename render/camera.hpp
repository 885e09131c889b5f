#pragma once
// Where each view puts the camera, and the OpenGL matrices that follow.
//
// A camera pose uses aircraft-style axes: camera x forward (the view direction), y right,
// z down in the image. camera_to_ned's columns are those axes in NED. OpenGL eye space is
// x right, y up, z backwards; view_rotation() maps between them.

#include <cstddef>
#include <optional>

#include <Eigen/Core>

#include "render/snapshot.hpp"

namespace disnode::render {

// How the views frame the scene.
struct CameraSettings {
  double cockpit_vfov_deg = 60;  // fixed: the HUD's pitch scale follows it
  double chase_vfov_deg = 50;
  double chase_distance_lengths = 3;    // behind the aircraft, in its lengths
  double chase_height_lengths = 0.8;    // above it, in its lengths
  double tower_vfov_deg = 50;           // the tower's widest view (of the runway, when empty)
  double tower_subject_units = 80;      // the tower zooms until its subject's bounding sphere
                                        // spans this many units of height/480 (or more)
  double map_min_half_height_m = 2200;  // the map shows at least the runway and around it
  double map_margin = 1.15;             // map extent over the entities' extent
};

// A camera in the world.
struct CameraPose {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d camera_to_ned = Eigen::Matrix3d::Identity();  // columns: forward, right, down
  bool orthographic = false;
  double vfov_rad = 1;       // perspective: vertical field of view
  double half_height_m = 1;  // orthographic: half the visible height
  double near_m = 0.5, far_m = 40000;
  std::optional<std::size_t> subject;  // the entity (index) the view is framed on
};

// The camera of the snapshot's view for a frame of aspect width/height. Throws Error when
// the cockpit view has no piloted aircraft, or the piloted ID is not among the entities, or
// the chase view has no entity at all.
CameraPose camera_pose(const WorldSnapshot& world, double aspect, const CameraSettings& settings);

// `wanted` if this world can be seen from it, else the tower (which always can): the cockpit
// needs the piloted aircraft in the snapshot and the chase an entity to follow, and a node's
// aircraft may leave the exercise (Remove Entity) while its views go on.
View drawable_view(View wanted, const WorldSnapshot& world);

// The rotation from NED offsets (point minus camera position) to OpenGL eye space.
Eigen::Matrix3f view_rotation(const CameraPose& pose);

// The OpenGL projection matrix of the pose (depth -1..1).
Eigen::Matrix4f projection(const CameraPose& pose, double aspect);

// Whether any of a sphere (centre in NED, radius in metres) can be inside the pose's view
// volume for a frame of aspect width/height: the frustum test used to skip aircraft.
bool sphere_visible(const CameraPose& pose, double aspect, const Eigen::Vector3d& centre_ned_m,
                    double radius_m);

// The camera axes looking from eye_ned_m at target_ned_m, level (no roll); straight down
// gives right = east.
Eigen::Matrix3d look_at(const Eigen::Vector3d& eye_ned_m, const Eigen::Vector3d& target_ned_m);

}  // namespace disnode::render
