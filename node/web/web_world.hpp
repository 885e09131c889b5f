#pragma once
// The web seat's JSON of the world: a SeatSnapshot (node/live/seat_snapshot.hpp, taken on the
// frame loop in one cheap pass) turned into the JSON of /api/entities and the WebSocket's updates,
// and the live map's bytes of /api/map, on the seat's serialising thread, never on the frame
// loop. docs/web.md describes the JSON and the bytes.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dynamics/geodesy.hpp"
#include "node/io/json_text.hpp"
#include "node/live/seat_snapshot.hpp"

namespace disnode::node {

// Heading as the HUD shows it: degrees in [0, 360).
double heading_0_360_deg(double psi_rad);

// Where the world's first local aircraft is (the origin when there is none): the centre that
// the nearest entities are counted from.
Eigen::Vector3d first_aircraft_ned_m(const SeatSnapshot& world);

// The `count` entities of `indices` (into the world's full entities) nearest `point_ned_m`,
// nearest first (of two as near, the first in the world's order).
std::vector<std::size_t> nearest(const SeatSnapshot& world, std::vector<std::size_t> indices,
                                 const Eigen::Vector3d& point_ned_m, std::size_t count);

// Entities (indices into the world) that one WebSocket update carries, at most `limit`: every
// local aircraft and those with the given snapshot ids (the pages' selections), in the world's
// order, then the remote entities nearest the first local aircraft (the origin when there is
// none), nearest first.
std::vector<std::size_t> entities_shown(const SeatSnapshot& world,
                                        const std::vector<std::uint64_t>& selected,
                                        std::size_t limit);

// The SeatDetail radius for the next update's snapshot: a quarter beyond the farthest of the
// nearest entities of `shown` (entities_shown's, at most `limit`), so that the next snapshot still
// holds in full every one the update needs; infinite (the whole world) when `shown` had room left.
double detail_radius_m(const SeatSnapshot& world, const std::vector<std::size_t>& shown,
                       std::size_t limit);

// What GET /api/entities asks for (docs/web.md): the entities whose marking or
// "site:application:entity" holds `search` (ASCII case ignored), of them the `near` nearest
// `at` (the first local aircraft when not given), then `limit` of those from the `offset`-th.
struct EntityQuery {
  std::optional<std::string> search;
  std::optional<std::size_t> near;
  std::optional<Eigen::Vector3d> at;
  std::size_t offset = 0;
  std::size_t limit = std::numeric_limits<std::size_t>::max();
};

// The entities (indices into a whole world) that `query` lists, in the order it lists them:
// the world's, or nearest first with `near`.
std::vector<std::size_t> entities_listed(const SeatSnapshot& world, const EntityQuery& query);

// The JSON array of /api/entities (docs/web.md) of the entities at `indices`, in that order.
Json entities_json(const SeatSnapshot& world, const dyn::TangentPlane& plane,
                   const std::vector<std::size_t>& indices);

// The JSON array of the WebSocket update's "explosions" (docs/web.md): each detonation still
// drawn, where and how long ago.
Json explosions_json(const SeatSnapshot& world);

// Every index of the world, in order.
std::vector<std::size_t> all_entities(const SeatSnapshot& world);

// The body of GET /api/map (docs/web.md): every entity's place, little-endian. A header of
// kMapHeaderBytes ("DMAP", the count N as uint32, the snapshot's UNIX time as float64), then
// columns of N values each, kMapBytesPerEntity an entity in all: north, east, down (float32, m);
// site, application, entity (uint16); force and flags (uint8: kMapLocal, kMapMissile).
std::string map_bytes(const SeatSnapshot& world);
inline constexpr std::size_t kMapHeaderBytes = 16;
inline constexpr std::size_t kMapBytesPerEntity = 20;
inline constexpr std::uint8_t kMapLocal = 1, kMapMissile = 2;

}  // namespace disnode::node
