#pragma once
// The web seat's JSON of the world: a SeatSnapshot (node/live/seat_snapshot.hpp, taken on the
// frame loop in one cheap pass) turned into the JSON of /api/entities and the WebSocket's updates
// on the seat's serialising thread, never on the frame loop. docs/web.md describes the JSON.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/geodesy.hpp"
#include "node/io/json_text.hpp"
#include "node/live/seat_snapshot.hpp"

namespace disnode::node {

// Heading as the HUD shows it: degrees in [0, 360).
double heading_0_360_deg(double psi_rad);

// Entities (indices into the world) that one WebSocket update carries, at most `limit`: every
// local aircraft and those with the given snapshot ids (the pages' selections), in the world's
// order, then the remote entities nearest the first local aircraft (the origin when there is
// none), nearest first.
std::vector<std::size_t> entities_shown(const SeatSnapshot& world,
                                        const std::vector<std::uint64_t>& selected,
                                        std::size_t limit);

// The JSON array of /api/entities (docs/web.md) of the entities at `indices`, in that order.
Json entities_json(const SeatSnapshot& world, const dyn::TangentPlane& plane,
                   const std::vector<std::size_t>& indices);

// The JSON array of the WebSocket update's "explosions" (docs/web.md): each detonation still
// drawn, where and how long ago.
Json explosions_json(const SeatSnapshot& world);

// Every index of the world, in order.
std::vector<std::size_t> all_entities(const SeatSnapshot& world);

}  // namespace disnode::node
