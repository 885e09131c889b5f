#pragma once
// `disnode snapshot`: one frame of an offline run of an exercise, at a simulated time.

#include <filesystem>
#include <optional>

#include "render/snapshot.hpp"

namespace disnode::config {
struct Exercise;
}

namespace disnode::node {

class LocalFlight;

struct SnapshotOptions {
  std::filesystem::path exercise;
  double at_s = 0.0;                 // simulated time of the frame
  std::optional<render::View> view;  // default_view(the exercise) when not given
  int width = 640, height = 480;
  std::filesystem::path out;  // PNG
  double trail_s = 30.0;      // trail behind each aircraft, s; 0 = none
  double rate_hz = 60.0;      // frame rate of the offline run
};

// Flies the exercise offline up to at_s and writes the frame; returns the exit status. Throws on
// bad input (see main.cpp).
int snapshot(const SnapshotOptions& options);

// What the node sees of the exercise, flown offline at rate_hz, at simulated time at_s (the
// nearest frame): its aircraft, with trail_s of trail (0: none), framed for view. Throws
// UsageError when the view cannot be drawn from these aircraft (check_view, or none at all
// outside the map).
render::WorldSnapshot world_at(const config::Exercise& exercise, render::View view, double at_s,
                               double trail_s, double rate_hz);

// Throws UsageError when `view` cannot be drawn from these aircraft: the cockpit needs a
// piloted one, the other views at least one.
void check_view(render::View view, const LocalFlight& flight);
// The same for aircraft of which `piloted` says whether one is piloted.
void check_view(render::View view, bool piloted);

// The view of a command line that names none: the cockpit where a local aircraft is piloted,
// else the chase view where there is a local aircraft, else the map.
render::View default_view(const config::Exercise& exercise);

}  // namespace disnode::node
