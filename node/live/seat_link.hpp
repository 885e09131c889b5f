#pragma once
// What a seat (the web seat, node/web/) may do with a node, and all it may: know its aircraft and
// which may be piloted, fly one, read the world as one SeatSnapshot and the node's summary.
// Node implements it; a seat reaches nothing else of the node.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "config/weapons.hpp"
#include "dynamics/geodesy.hpp"
#include "node/io/json_text.hpp"
#include "node/live/seat_snapshot.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::node {

// One of the node's local aircraft, as a seat sees it.
struct SeatAircraft {
  pdu::EntityId id;            // its DIS entity ID
  std::uint64_t scene_id = 0;  // its id in SeatSnapshot::scene (render::EntitySnapshot::id)
  bool piloted = false;        // status 0 (piloted): a seat may fly it
};

// A pilot's stick and rudder, each in [-1, 1], and the throttle in [0, 1] (kept when not given).
struct PilotInput {
  double elevator = 0, aileron = 0, rudder = 0;
  std::optional<double> throttle;
};

// A part of the remote entities' history, in its order (by entity ID): `limit` records from
// the `offset`-th.
struct HistoryRange {
  std::size_t offset = 0;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
};

class SeatLink {
 public:
  virtual ~SeatLink() = default;

  // The local aircraft, in the fleet's order: aircraft i is entry i (and entity i of a snapshot).
  virtual std::vector<SeatAircraft> aircraft() const = 0;
  // Flies piloted aircraft i from the seat until release(i): its schedule is set aside.
  virtual void fly(std::size_t i, const PilotInput& input) = 0;
  // Aircraft i back on its schedule (or its trim).
  virtual void release(std::size_t i) = 0;
  // Aircraft i fires `weapon` at the next frame (a missile at what its seeker locks on).
  virtual void fire(std::size_t i, config::Weapon weapon) = 0;

  // Frames run so far: a snapshot taken again before the next one shows the same world.
  virtual std::uint64_t frames() const = 0;
  // The world now, stamped unix_s, into `world` (its storage reused, so that a snapshot handed
  // back allocates nothing): every local aircraft (the first piloted one the camera's) and
  // every remote entity where dead reckoning puts it, in full those `detail` asks for.
  virtual void snapshot(double unix_s, const SeatDetail& detail, SeatSnapshot& world) = 0;
  // The exercise's tangent plane: the snapshot's NED frame.
  virtual const dyn::TangentPlane& plane() const = 0;

  // What summary.json holds, as of unix_s, with the `remote` part of the remote history.
  virtual Json summary(double unix_s, HistoryRange remote = {}) const = 0;
  // Remote entities in the history (summary's "remote", whole).
  virtual std::size_t history_size() const = 0;
};

}  // namespace disnode::node
