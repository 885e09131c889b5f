#pragma once
// The world at one frame as a seat gets it (SeatLink::snapshot): what the renderer draws
// (render::WorldSnapshot, the one picture of the world: each entity's place and attitude in the
// exercise's NED frame, the camera, the HUD) and, for each of those entities, the facts the web
// seat serialises as JSON (docs/web.md). WorldView builds both in one pass; the renderer reads
// `scene`, node/web/web_world.hpp writes the JSON.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/fleet.hpp"
#include "pdu/entity_state.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// What is known of one entity beyond its place and attitude (render::EntitySnapshot's).
struct EntityFacts {
  pdu::EntityId id;
  std::string marking;  // the DIS marking's bytes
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

// The world at one frame for a seat: entity k is scene.entities[k], its facts facts[k]. The node's
// local aircraft in the exercise come first, in its fleet's order, then the remote entities, then
// the node's missiles.
struct SeatSnapshot {
  double unix_s = 0;
  render::WorldSnapshot scene;
  std::vector<EntityFacts> facts;
};

}  // namespace disnode::node
