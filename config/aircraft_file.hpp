#pragma once
// The aircraft data file of the NPSNET paper (Cooke et al. 1992, Fig. 14): flight records (how
// an aircraft starts) and specification records (what an aircraft is), in US customary units,
// converted here to SI and to the NED world frame once. docs/aircraft-format.md is the reference:
// every field, unit, extension line and rule.
//
// Frames: the file's posx, altitude, posz are SGI graphics coordinates (x east, y up, z south,
// right-handed); they map to NED as north = -posz, east = posx, down = -altitude.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config/parse_error.hpp"
#include "config/weapons.hpp"
#include "dynamics/aircraft.hpp"
#include "pdu/entity_type.hpp"

namespace disnode::config {

// Entity type of a specification whose record has no /entity type/ line: an air platform
// (kind 1, domain 2), country, category and the rest 0 ("other").
inline constexpr pdu::EntityType kDefaultEntityType{.kind = 1, .domain = 2};

// One specification record: the flight model's data and what the network announces.
struct Specification {
  dyn::AircraftSpec spec;
  pdu::EntityType entity_type = kDefaultEntityType;
  Weapons weapons;          // from the /gun/ and /missile/ lines; none without them
  std::string name;         // the type line's label less "type aircraft" ("A4"); else "type N"
  SourceLocation location;  // its type line
};

// One flight record, in SI and NED.
struct FlightRecord {
  dyn::InitialState initial;
  SourceLocation id_location;    // its id line
  SourceLocation type_location;  // its type line
};

// What one aircraft data file holds; flight types are as written and may name a specification
// of another file (see resolve_types).
struct AircraftFile {
  std::filesystem::path path;
  std::vector<Specification> specifications;
  std::vector<FlightRecord> flights;
};

// Parses the text of an aircraft data file; `path` names it in errors. Throws ParseError.
AircraftFile parse_aircraft_file(std::string_view text, const std::filesystem::path& path);

// Reads and parses one aircraft data file. Throws ParseError, also when it cannot be read.
AircraftFile load_aircraft_file(const std::filesystem::path& path);

// The specifications and flights of files loaded together (one exercise), every flight's type
// naming one of the specifications.
struct AircraftCatalog {
  std::vector<Specification> specifications;
  std::vector<FlightRecord> flights;
  std::vector<std::string> warnings;  // "FILE:LINE: ..." for each type the single-spec rule set
};

// The specification of this type among these, or nullptr.
const Specification* find_specification(const std::vector<Specification>& specifications, int type);

// Merges files flown together: rejects a specification type or flight id defined twice, then
// resolves each flight's type. A type no file defines is an error, unless the flight's own file
// holds exactly one specification: the flight then flies that one and a warning says so.
// Throws ParseError.
AircraftCatalog resolve_types(std::vector<AircraftFile> files);

}  // namespace disnode::config
