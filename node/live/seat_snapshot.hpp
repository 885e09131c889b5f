#pragma once
// The world at one frame as a seat gets it (SeatLink::snapshot): every entity's place in brief
// (what the live map draws), and in full the entities a SeatDetail asks for: what the renderer
// draws of them (render::WorldSnapshot, the one picture of the world: each entity's place and
// attitude in the exercise's NED frame, the camera, the HUD) and the facts the web seat serialises
// as JSON (docs/web.md). WorldView builds it in one pass over the entity table; the renderer reads
// `scene` of a whole snapshot, node/web/web_world.hpp writes the JSON and the map's bytes.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dynamics/fleet.hpp"
#include "pdu/entity_state.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// What is known of one entity beyond its place and attitude (render::EntitySnapshot's).
struct EntityFacts {
  pdu::EntityId id;
  pdu::Marking marking;
  pdu::EntityType entity_type;
  std::uint8_t dr_algorithm = 0;
  bool local = false, piloted = false;
  std::optional<std::size_t> aircraft;  // a local aircraft's index in the node's fleet
  double speed_mps = 0;
  std::uint64_t pdus = 0;
  double last_heard_unix_s = 0;  // local aircraft: the snapshot's time
  // piloted aircraft only: controls now and at trim, and whether a seat flies it
  std::optional<dyn::Controls> controls, trim;
  bool live = false;
};

// Where one entity is, in brief: 24 bytes, so that the frame loop writes little for each of
// 100,000 entities.
struct EntityPlace {
  pdu::EntityId id;
  std::uint8_t force_id = 0;
  bool local = false, missile = false;        // flown by this node; a munition (entity kind 2)
  float north_m = 0, east_m = 0, down_m = 0;  // in the exercise's NED frame
};

// Which entities a snapshot holds in full (scene and facts): the node's own (aircraft and
// missiles) always, the remote ones within radius_m of the node's first aircraft in the exercise
// (every one when it has none) and those whose scene ids are in `ids`, wherever they are.
struct SeatDetail {
  double radius_m = std::numeric_limits<double>::infinity();
  std::vector<std::uint64_t> ids;

  friend bool operator==(const SeatDetail&, const SeatDetail&) = default;
};

// The world at one frame for a seat. places[j] is every entity, in brief: the node's local
// aircraft in the exercise first, in its fleet's order, then the remote entities, then the node's
// missiles. The ones held in full, in the same order, are scene.entities[k] with facts[k]; `whole`
// when that is every one (then entity k is places[k] too).
struct SeatSnapshot {
  double unix_s = 0;
  render::WorldSnapshot scene;
  std::vector<EntityFacts> facts;
  std::vector<EntityPlace> places;
  bool whole = true;
};

}  // namespace disnode::node
