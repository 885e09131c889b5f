#pragma once
// `disnode inspect`: a live monitor of an exercise. One line per datagram (an Entity State PDU
// decoded, another PDU type by its header, a malformed one with the reason), as text or JSON
// lines, and a rate summary each second; a total when it stops.

#include <cstddef>
#include <optional>

#include "node/net/transport_settings.hpp"

namespace disnode::node {

struct InspectOptions {
  TransportSettings network;         // multicast group, port and interface to listen on
  bool json = false;                 // JSON lines instead of text
  std::optional<double> duration_s;  // stop after this long, s; without it, at SIGINT/SIGTERM
  std::optional<int> exercise_id;    // show only this exercise (0..255): others count as foreign
};

// Distinct entity IDs the total remembers; past it the count stops growing.
inline constexpr std::size_t kInspectMaxEntities = 100'000;

// Monitors the exercise on standard output until the duration ends or a stop signal; returns the
// exit status. Throws TransportError on bad network settings.
int inspect(const InspectOptions& options);

}  // namespace disnode::node
