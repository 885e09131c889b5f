#pragma once
// The web seat's picture of the world: taken on the frame loop in one cheap pass (positions
// already in the exercise's NED frame, the other facts copied as plain values), then turned into
// the JSON of /api/entities and the WebSocket's updates on the seat's serialising thread, never on
// the frame loop. docs/web.md describes the JSON.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/fleet.hpp"
#include "dynamics/geodesy.hpp"
#include "node/io/json_text.hpp"
#include "pdu/entity_state.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// What the JSON says of one entity beyond its place and attitude (render::EntitySnapshot's).
struct EntityFacts {
  pdu::EntityId id;
  std::string marking;  // the DIS marking's bytes
  pdu::EntityType entity_type;
  std::uint8_t dr_algorithm = 0;
  bool local = false, piloted = false;
  double speed_mps = 0;
  std::uint64_t pdus = 0;
  double last_heard_unix_s = 0;  // local aircraft: the snapshot's time
  // piloted aircraft only: controls now and at trim, and whether a page flies it
  std::optional<dyn::Controls> controls, trim;
  bool live = false;
};

// The world at one frame: the renderer's snapshot and, for entity k, facts[k].
struct SeatWorld {
  double unix_s = 0;
  render::WorldSnapshot world;
  std::vector<EntityFacts> facts;
};

// Heading as the HUD shows it: degrees in [0, 360).
double heading_0_360_deg(double psi_rad);

// Entities (indices into the world) that one WebSocket update carries, at most `limit`: every
// local aircraft and those with the given snapshot ids (the pages' selections), in the world's
// order, then the remote entities nearest the first local aircraft (the origin when there is
// none), nearest first.
std::vector<std::size_t> entities_shown(const SeatWorld& world,
                                        const std::vector<std::uint64_t>& selected,
                                        std::size_t limit);

// The JSON array of /api/entities (docs/web.md) of the entities at `indices`, in that order.
Json entities_json(const SeatWorld& world, const dyn::TangentPlane& plane,
                   const std::vector<std::size_t>& indices);

// Every index of the world, in order.
std::vector<std::size_t> all_entities(const SeatWorld& world);

}  // namespace disnode::node
