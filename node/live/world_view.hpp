#pragma once
// From what the node knows to what the renderer reads: local aircraft at truth, remote ones
// where dead reckoning puts them, in the exercise's NED frame, and the piloted aircraft's HUD.

#include <cstddef>
#include <deque>
#include <unordered_map>
#include <vector>

#include "dis/announcer.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/geodesy.hpp"
#include "node/battle/battle.hpp"
#include "node/live/local_flight.hpp"
#include "node/live/seat_snapshot.hpp"
#include "pdu/entity_type.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// The mesh that draws an aircraft of this DIS entity type (its air category).
render::Shape shape_of(const pdu::EntityType& type);

// An entity's damage, smoke and flames as its DIS appearance says.
void show_appearance(std::uint32_t appearance, render::EntitySnapshot& entity);

// HUD values of a local aircraft: its Euler angles, airspeed, height above the ground and the
// normal load factor (the specific force along the body's -z axis, in g).
render::HudValues hud_of(const dyn::Snapshot& aircraft);

// Builds snapshots frame after frame, keeping a trail of past positions for each aircraft.
class WorldView {
 public:
  // trail_s of history (0: no trails), sampled every trail_step_s.
  explicit WorldView(render::View view, double trail_s = 0, double trail_step_s = 0.5);

  // The world now: every local aircraft (the first piloted one is the camera's) and every
  // remote entity, if a table is given, converted into the plane's NED frame, then, if a battle
  // is given, this node's missiles in flight, and the explosions and gun rounds of UNIX time
  // unix_s. Local aircraft come first, so the tower's default subject is this node's first
  // aircraft.
  const render::WorldSnapshot& update(double time_s, const LocalFlight& flight,
                                      const dis::EntityTable* remote,
                                      const dyn::TangentPlane& plane,
                                      const battle::Battle* battle = nullptr, double unix_s = 0);
  // Whether the views say the exercise is frozen, from the next update() on.
  void set_frozen(bool frozen) { world_.frozen = frozen; }

  // The world now as one snapshot stamped unix_s, into `world`: every entity's place, and of
  // those `detail` asks for update()'s scene, swapped in rather than copied (this view keeps
  // world's old storage for its next update), and their facts, the local aircraft's from the
  // PDUs and counts of `announcer`: the web seat's snapshot. A snapshot handed back again
  // allocates nothing.
  void take(double time_s, double unix_s, const LocalFlight& flight,
            const dis::Announcer& announcer, const dis::EntityTable& remote,
            const dyn::TangentPlane& plane, const battle::Battle& battle, const SeatDetail& detail,
            SeatSnapshot& world);

 private:
  // empties the world for a frame at time_s with room for `entities`, and decides whether its
  // trails are sampled
  void begin(double time_s, std::size_t entities);
  // local aircraft i at truth, with its damage (and the HUD's weapons) from `battle` if given;
  // false when it is held out of the exercise
  bool add_local(std::size_t i, const LocalFlight& flight, const battle::Battle* battle,
                 double time_s);
  // a remote entity where dead reckoning puts it (its track, at position_ned_m)
  void add_remote(const dis::RemoteEntity& e, const dyn::DrTrack& track,
                  const Eigen::Vector3d& position_ned_m, const dyn::TangentPlane& plane,
                  double time_s);
  void add(std::uint64_t id, render::EntitySnapshot entity, double time_s);
  // the battle's missiles, explosions and gun rounds at unix_s
  void show(const battle::Battle& battle, double unix_s, double time_s);

  render::WorldSnapshot world_;
  double trail_s_, trail_step_s_;
  double last_trail_time_s_ = -1e300;
  bool sample_trails_ = false;
  struct Trail {
    std::deque<Eigen::Vector3d> positions_ned_m;
    double last_seen_s = 0;
  };
  std::unordered_map<std::uint64_t, Trail> trails_;
};

}  // namespace disnode::node
