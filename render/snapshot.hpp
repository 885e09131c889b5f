#pragma once
// A plain picture of the world for one frame: what the renderer reads. It knows nothing of
// sockets or entity tables; the node fills it from its own aircraft (at truth) and from the
// remote ones (where dead reckoning puts them).
//
// Frames: the exercise's local flat-earth NED frame (x north, y east, z down, metres, origin on
// the ground at the runway centre). Attitudes are body-to-NED unit quaternions, body x out the
// nose, y out the right wing, z out the belly (as in disnode::dyn).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace disnode::render {

// Which low-poly mesh draws an entity; the caller picks it from the entity type (a missile for
// any munition, kind 2).
enum class Shape { small_jet, light_propeller, large_jet, generic, missile };

// DIS force IDs: the colour an aircraft is painted.
enum ForceId : std::uint8_t {
  force_other = 0,
  force_friendly = 1,
  force_opposing = 2,
  force_neutral = 3
};

// One aircraft as it should be drawn.
struct EntitySnapshot {
  std::uint64_t id = 0;    // unique in the snapshot (the node may pack site/application/entity)
  std::string label = {};  // call sign, shown beside it (map) or in a corner (other views)
  Shape shape = Shape::generic;
  std::uint8_t force_id = force_other;  // DIS force ID; unknown values draw as force_other
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();                  // centre of gravity
  Eigen::Quaterniond attitude_body_to_ned = Eigen::Quaterniond::Identity();  // unit
  std::vector<Eigen::Vector3d> trail_ned_m = {};  // past positions, oldest first; empty: none
  // DIS appearance: damage 0 none, 1 slight, 2 moderate, 3 destroyed; smoking and flaming
  // draw a plume behind it
  std::uint8_t damage = 0;
  bool smoking = false, flaming = false;
};

// A detonation as it should be drawn: a short-lived fireball that grows and fades.
struct ExplosionSnapshot {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  double age_s = 0;      // since the detonation, 0 .. kExplosionLifetime_s
  double radius_m = 10;  // at its largest
};

// How long an explosion is drawn, s.
inline constexpr double kExplosionLifetime_s = 2.0;

// One gun round in flight, drawn as a short bright streak from `tail` to `head`.
struct TracerSnapshot {
  Eigen::Vector3d head_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d tail_ned_m = Eigen::Vector3d::Zero();
};

// The four camera placements.
enum class View {
  cockpit,  // from the piloted aircraft's eye point, along its nose, with the HUD
  chase,    // behind and above the piloted aircraft (else the first entity), level
  tower,    // beside the runway, turned to the camera's tower_target_id (else the first
            // entity) and zoomed in on it; down the runway when there is none
  map,      // top-down orthographic, north up, with call-sign labels
};

// The view's name as the command line spells it: "cockpit", "chase", "tower", "map".
constexpr std::string_view view_name(View view) {
  switch (view) {
    case View::cockpit:
      return "cockpit";
    case View::chase:
      return "chase";
    case View::tower:
      return "tower";
    case View::map:
      return "map";
  }
  return "?";
}

// The view of a name, or nothing when the name is none of the four.
constexpr std::optional<View> parse_view(std::string_view name) {
  for (const View view : {View::cockpit, View::chase, View::tower, View::map}) {
    if (view_name(view) == name) return view;
  }
  return std::nullopt;
}

// Where the camera is.
struct CameraSpec {
  View view = View::cockpit;
  std::optional<std::uint64_t> piloted_id = {};              // the entity flown from this node
  std::optional<Eigen::Vector3d> tower_position_ned_m = {};  // default: kDefaultTowerNed_m
  std::optional<std::uint64_t> tower_target_id = {};         // the tower's subject, if there
};

// Tower camera position when the snapshot names none: abeam the runway's middle, 300 m east
// of its centreline (just beyond the apron), 40 m above the ground.
inline const Eigen::Vector3d kDefaultTowerNed_m{0.0, 300.0, -40.0};

// Cockpit instruments: the piloted aircraft's Euler angles (8.14)-(8.17) and air data.
// They must describe the same attitude as the piloted entity's quaternion.
struct HudValues {
  double heading_rad = 0;  // psi, 0 north, positive clockwise seen from above
  double pitch_rad = 0;    // theta, nose up positive
  double roll_rad = 0;     // phi, right wing down positive
  double airspeed_mps = 0;
  double altitude_m = 0;     // above the ground (-z)
  double load_factor_g = 1;  // normal load factor, 1 in level flight
  // its weapons left (none carried: nullopt) and its damage (0 none .. 3 destroyed)
  std::optional<int> gun_rounds = {}, missiles = {};
  std::uint8_t damage = 0;
};

// Everything one frame needs.
struct WorldSnapshot {
  double time_s = 0;    // simulated time, shown in a corner of every view
  bool frozen = false;  // the exercise is frozen (simulation management): FROZEN beside the time
  std::vector<EntitySnapshot> entities = {};
  std::vector<ExplosionSnapshot> explosions = {};
  std::vector<TracerSnapshot> tracers = {};
  CameraSpec camera = {};
  HudValues hud = {};
};

}  // namespace disnode::render
