#pragma once
// The aerodynamics workbench: `disnode trim` (the steady flight condition and its margins) and
// `disnode modes` (the linear model about it and its named modes), as text or JSON.
//
// Given an exercise, each piloted aircraft at its initial airspeed, altitude and heading; given
// an aircraft data file, its specification (--type where it holds several) at the airspeed,
// altitude and heading of the file's first flight record of that type (at kDefaultAirspeedMps
// and kDefaultAltitudeM, heading 0, in a file with none); the options replace either.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/text.hpp"
#include "dynamics/linear_model.hpp"
#include "dynamics/model.hpp"
#include "dynamics/trim.hpp"

namespace disnode {
namespace config {
struct Exercise;
}

namespace node {

// The airspeeds (m/s), altitudes (m) and flight path angles (deg) a condition may ask for.
inline constexpr config::Range kAirspeedRangeMps{.low = 1, .high = 1000};
inline constexpr config::Range kAltitudeRangeM{.low = -500, .high = 20000};
inline constexpr config::Range kFlightPathRangeDeg{.low = -30, .high = 30};

// The condition of a data file's specification that no flight record of the file flies.
inline constexpr double kDefaultAirspeedMps = 150, kDefaultAltitudeM = 1000;

// What the command line says of the flight condition; unset means the file's or the default.
struct ConditionOptions {
  std::optional<int> type;  // the specification (or, in an exercise, the aircraft) of this type
  std::optional<double> airspeed_mps, altitude_m;
  double flight_path_deg = 0;
};

// One aircraft trimmed at its flight condition.
struct TrimmedAircraft {
  std::filesystem::path file;  // the file the specification came from
  std::string name;            // the specification's ("A4")
  int type = 0;
  std::optional<int> id;  // the exercise's aircraft id; none for a bare data file
  dyn::Airframe airframe;
  double airspeed_mps = 0, altitude_m = 0, heading_rad = 0, flight_path_rad = 0;
  dyn::Trim trim;
};

// Each piloted aircraft of an exercise (of condition.type, if set) trimmed where it starts, or
// at the condition's airspeed and altitude: as the fleet trims it. Throws dyn::TrimError.
std::vector<TrimmedAircraft> piloted_aircraft(const config::Exercise& exercise,
                                              const ConditionOptions& condition);

// The aircraft a file names at the options' condition, trimmed. Throws config::ParseError,
// UsageError (no such type, no piloted aircraft) or dyn::TrimError.
std::vector<TrimmedAircraft> trimmed_aircraft(const std::filesystem::path& input,
                                              const ConditionOptions& condition);

// What `disnode trim --json` prints: {"aircraft": [...]}, each aircraft's file, name, type, id,
// condition and trim with its limits and margins (degrees where the key says so).
nlohmann::ordered_json trim_report(const std::vector<TrimmedAircraft>& aircraft);

// What `disnode modes --json` prints: the trim report's aircraft, each with its linearisation's
// convergence, its modes and, with `matrices`, the state and input names and A and B.
nlohmann::ordered_json modes_report(const std::vector<TrimmedAircraft>& aircraft,
                                    const std::vector<dyn::ModeAnalysis>& analyses, bool matrices);

struct TrimOptions {
  std::filesystem::path input;  // exercise (.toml) or aircraft data file (.dat)
  ConditionOptions condition;
  bool json = false;
};

// Prints the trim of each aircraft; returns the exit status. Throws on bad input (main.cpp).
int trim(const TrimOptions& options);

struct ModesOptions {
  std::vector<std::filesystem::path> inputs;  // exercises and aircraft data files
  ConditionOptions condition;
  bool json = false;
  bool matrices = false;  // also print A and B
};

// Prints the modes of each aircraft side by side; returns the exit status. Throws on bad input.
int modes(const ModesOptions& options);

}  // namespace node
}  // namespace disnode
