#pragma once
// `disnode crowd`: a node whose aircraft are a crowd, for loading a battlefield from one machine.
// The exercise's own aircraft give way to `count` scripted ones (the paper's autonomous flight:
// level and climbing turns) of its first specification, spread at random over a square of the
// tangent plane; the node then runs as `disnode run` does, an ordinary node on the wire, but for
// listening: with an area of interest it joins no cell's group (it is heard, and needs to hear
// nothing but simulation management, on the exercise's group). A sweep's [sweep.crowd] adds the
// same crowd beside a scenario's own aircraft.

#include "config/exercise.hpp"

namespace disnode::node {

// The crowd's aircraft after the exercise's own, numbered on from the highest id: each of its
// first specification's type, a level turn (status 1) or a climbing turn (status 2, climbing at 1
// to 4 deg) banked 5 to 30 deg either way, at 120 to 250 m/s, 1,000 to 6,000 m up, heading
// anywhere, marked "CROWD n" (n from 1), of force 1 or 2 in turn. Throws UsageError when the
// exercise has no specification.
void append_crowd(config::Exercise& exercise, const config::Crowd& crowd);

// `disnode crowd`: the exercise's aircraft replaced by the crowd, ids 1 to count.
void make_crowd(config::Exercise& exercise, const config::Crowd& crowd);

}  // namespace disnode::node
