#pragma once
// The exercise file (TOML): which aircraft data files to load, how each aircraft starts and what
// it announces, and the network settings. docs/exercise-format.md lists every key, unit and
// default. load_exercise also takes a bare aircraft data file (.dat): all its flight records,
// the default origin and the default network.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/aircraft_file.hpp"
#include "config/parse_error.hpp"
#include "config/sweep.hpp"
#include "config/transport_settings.hpp"
#include "dynamics/aircraft.hpp"
#include "dynamics/send_policy.hpp"
#include "pdu/entity_type.hpp"
#include "pdu/header.hpp"

namespace disnode::config {

// Where the local NED frame's origin is on WGS-84; the default is the Naval Postgraduate School.
struct GeodeticOrigin {
  double latitude_deg = 36.597;
  double longitude_deg = -121.874;
  double altitude_m = 0.0;
};

// The most remote entities a node may be told to hold ([network] entity_limit): the table is
// allocated for them when the node starts.
inline constexpr std::size_t kMaxEntityLimit = 1'000'000;

// The [network] table: the sockets, the node's DIS identity, what it holds and its send rules.
// [network.area_of_interest]: the world cut into square cells on the exercise's tangent plane,
// the Entity State PDUs of the aircraft in each cell on a multicast group of the cell's, and each
// node listening to the cells around its own aircraft (docs/area-of-interest.md). Every node of
// an exercise must give the same table and the same [exercise] origin.
struct AreaOfInterest {
  double cell_m = 10000;    // side of a cell
  double radius_m = 20000;  // a node holds the group of each cell within this of an aircraft
  double margin_m = 2000;   // and leaves it only once the cell is beyond radius + margin
  std::uint32_t first_group = 0xEF020000;  // the groups' block, "239.2.0.0/16": its first
  int prefix_length = 16;                  // address (host order) and prefix length

  // Groups in the block: 2^(32 - prefix_length).
  std::uint64_t group_count() const { return std::uint64_t{1} << (32 - prefix_length); }
};

struct NetworkSettings {
  TransportSettings transport;       // mode, group, port, interface, ttl, ...
  std::uint8_t exercise_id = 1;      // 1..255
  std::uint16_t site = 1;            // 1..65533
  std::uint16_t application = 1;     // 1..65533
  std::uint8_t dis_version = 7;      // 6 or 7
  std::size_t entity_limit = 10000;  // remote entities held, 0..kMaxEntityLimit
  dyn::SendPolicy send_policy;  // thresholds, heartbeat, fixed rate; algorithm = the default DR
  std::optional<AreaOfInterest> area_of_interest;  // off (one group for everything) by default

  // dis_version as the wire names it.
  pdu::ProtocolVersion protocol_version() const {
    return dis_version == 6 ? pdu::ProtocolVersion::v6 : pdu::ProtocolVersion::v7;
  }
};

// One aircraft this node flies: how it starts and what it announces.
// One shot an aircraft takes at a given time: what the exercise file's `fire` list says.
struct FireOrder {
  double t_s = 0;  // from the start
  Weapon weapon = Weapon::missile;
  std::string target;  // the call sign (marking) aimed at; empty: the seeker's choice
};

struct AircraftSetup {
  dyn::InitialState initial;
  std::filesystem::path controls_path;  // piloted: the controls CSV; empty if none
  pdu::EntityType entity_type;          // its specification's unless the exercise sets one
  std::uint8_t force_id = 1;            // DIS force: 0 other, 1 friendly, 2 opposing, 3 neutral
  std::string marking;                  // call sign, at most 11 ASCII characters
  dyn::DrAlgorithm dr_algorithm = dyn::DrAlgorithm::rvb;  // from [network] unless set
  std::vector<FireOrder> fire;                            // in time order
  // held back: `disnode run` neither flies nor announces it until a Create Entity PDU adds it
  bool reserve = false;
};

// A loaded exercise, in SI units and the NED frame of `origin`.
struct Exercise {
  std::filesystem::path path;
  GeodeticOrigin origin;
  std::vector<Specification> specifications;
  std::vector<AircraftSetup> aircraft;  // the files' flight records in order, then added ones
  NetworkSettings network;
  std::optional<SweepAxes> sweep;     // a scenario file's [sweep] table (`disnode sweep`)
  std::vector<std::string> warnings;  // "FILE:LINE: ..." from the aircraft data files

  // The specification of this type, or nullptr.
  const Specification* find_specification(int type) const;
};

// Loads an exercise file (.toml) or a bare aircraft data file (.dat). Throws ParseError naming
// the file, the line and, in a TOML file, the key's path ("aircraft[2].airspeed_mps").
Exercise load_exercise(const std::filesystem::path& path);

// The dead-reckoning algorithm named "STATIC", "FPW", "RPW", "RVW", "FVW", "FPB", "RPB", "RVB"
// or "FVB", in any case; nullopt for anything else.
std::optional<dyn::DrAlgorithm> parse_dr_algorithm(std::string_view name);

}  // namespace disnode::config
