#pragma once
// `disnode fly`: simulate an exercise's aircraft offline, as fast as possible, into a CSV.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dynamics/fleet.hpp"
#include "dynamics/model.hpp"
#include "node/live/local_flight.hpp"
#include "node/live/test_input.hpp"

namespace disnode::node {

// The longest --duration of any command and the latest snapshot --at, s (about 116 days), and
// the durations every --duration takes (the command line's checks and the Python module's).
inline constexpr double kMaxDurationS = 1e7;
inline constexpr config::Range kDurationRangeS{.low = 0, .high = kMaxDurationS, .low_open = true};
// The most frames `disnode fly` computes (--duration times --rate).
inline constexpr double kMaxFlyFrames = 1e9;

struct FlyOptions {
  std::filesystem::path input;  // exercise (.toml) or aircraft data file (.dat)
  double duration_s = 60.0;
  double rate_hz = 60.0;
  std::optional<std::filesystem::path> controls;  // replaces every piloted aircraft's schedule
  dyn::OrientationMethod orientation = dyn::OrientationMethod::quaternion;
  bool renormalise = false;  // scale the quaternion to unit length after each step, besides (8.13)
  std::filesystem::path out = "-";            // CSV; "-" is standard output
  std::optional<std::filesystem::path> pdus;  // pcap of the ESPDUs the send policy emits
  int dis_version = 7;
  std::vector<TestInput> test_inputs;         // added to every piloted aircraft's controls
  std::optional<std::filesystem::path> plot;  // PNG time histories into this directory
  bool plot_linear = false;                   // with the linear model's response over them
};

// The frame rates `disnode fly` takes, Hz.
inline constexpr config::Range kFlyRateRangeHz{.low = 1e-3, .high = 1e5};

// What an offline flight hands out, one call per row of `disnode fly`'s CSV: the time (s) and
// one aircraft's snapshot then.
using FlightRowSink = std::function<void(double t_s, const dyn::Snapshot& aircraft)>;

// An offline flight ready to fly: the exercise loaded (its warnings printed on stderr), the
// number of frames checked, every aircraft added to the fleet (piloted ones trimmed) with its
// controls. The CSV of `disnode fly` and the arrays of the Python module's fly() are both what
// run() hands out. Throws InputError (config::ParseError, UsageError, dyn::ScriptError).
class OfflineFlight {
 public:
  explicit OfflineFlight(const FlyOptions& options);
  OfflineFlight(const OfflineFlight&) = delete;
  OfflineFlight& operator=(const OfflineFlight&) = delete;

  // The rows run() hands out: one per aircraft per frame, the initial frame included.
  std::size_t rows() const;

  // Flies the whole duration, handing each row to `row` frame by frame, in the fleet's order
  // within a frame; prints on stderr what `disnode fly` reports while flying (an aircraft that
  // reached the ground or left the model's envelope) and writes the --pdus pcap. Returns one
  // line per aircraft frozen on the way ("aircraft 2 frozen: ..."), none when all flew.
  std::vector<std::string> run(const FlightRowSink& row);

 private:
  FlyOptions options_;
  config::Exercise exercise_;
  LocalFlight flight_;  // points into exercise_
  long frames_ = 0;
};

// `disnode fly`: the rows of an OfflineFlight into a CSV, then the plots; returns the process
// exit status (1 when an aircraft froze). Throws on bad input (see main.cpp).
int fly(const FlyOptions& options);

}  // namespace disnode::node
