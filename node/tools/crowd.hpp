#pragma once
// `disnode crowd`: a node whose aircraft are a crowd, for loading a battlefield from one machine.
// The exercise's own aircraft give way to `count` scripted ones (the paper's autonomous flight:
// level and climbing turns) of its first specification, spread at random over a square of the
// tangent plane; the node then runs as `disnode run` does, an ordinary node on the wire, but for
// listening: with an area of interest it joins no cell's group (it is heard, and needs to hear
// nothing but simulation management, on the exercise's group).

#include <cstddef>
#include <cstdint>

#include "config/exercise.hpp"

namespace disnode::node {

struct CrowdOptions {
  std::size_t count = 1000;  // aircraft, 1..65533 (entity numbers 1..count)
  double area_km = 100;      // the side of the square, centred on the origin
  std::uint64_t seed = 1;    // the same seed, the same crowd
};

// Replaces the exercise's aircraft by the crowd: each of its first specification's type, a
// level turn (status 1) or a climbing turn (status 2, climbing at 1 to 4 deg) banked 5 to 30 deg
// either way, at 120 to 250 m/s, 1,000 to 6,000 m up, heading anywhere, marked "CROWD n", of
// force 1 or 2 in turn. Throws UsageError when the exercise has no specification.
void make_crowd(config::Exercise& exercise, const CrowdOptions& options);

}  // namespace disnode::node
