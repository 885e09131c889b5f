#include "config/exercise.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <limits>
#include <utility>

#include <toml++/toml.h>

#include "config/text.hpp"
#include "dynamics/units.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::config {
namespace {

constexpr long long kMinId = pdu::kMinIdNumber;
constexpr long long kMaxId = pdu::kMaxIdNumber;
constexpr std::size_t kMaxMarkingChars = 11;
constexpr long long kUnbounded = std::numeric_limits<long long>::max();

// how a message shows a TOML value: the value itself for scalars, the kind for the rest
std::string describe(const toml::node& node) {
  if (const auto* v = node.as_integer()) return std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) {
    // a float shows as one: 1.0, not 1
    std::string text = format_number(v->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = node.as_string()) return in_quotes(v->get(), '"');
  if (node.is_table()) return "a table";
  if (node.is_array()) return "an array";
  return "a date or time";
}

// a TOML integer or float as a double
std::optional<double> number_of(const toml::node& node) {
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_integer()) return static_cast<double>(v->get());
  return std::nullopt;
}

// A string of a TOML array, with where it is for messages.
struct Text {
  std::string value;
  std::string path;  // "network.peers[1]"
  SourceLocation where;
};

// Reads the keys of one TOML table, each at most once, and rejects the keys nobody asked for.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const std::filesystem::path& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  // The key's value, nullptr if absent; asking marks the key known.
  const toml::node* get(std::string_view key);
  // Whether the table has the key (asking marks it known).
  bool has(std::string_view key) { return get(key) != nullptr; }

  // Each accessor returns nullopt when the key is absent, throws ParseError on a wrong type or
  // a value out of range.
  std::optional<double> number(std::string_view key, const Range& range = {});
  std::optional<long long> integer(std::string_view key, long long low, long long high);
  std::optional<bool> boolean(std::string_view key);
  std::optional<std::string> string(std::string_view key);
  std::optional<Eigen::Vector3d> vector3(std::string_view key, const std::array<Range, 3>& ranges);
  std::optional<Eigen::Vector3d> vector3(std::string_view key, const Range& range = {}) {
    return vector3(key, {range, range, range});
  }
  std::optional<std::vector<Text>> strings(std::string_view key);
  std::optional<TableReader> table(std::string_view key);
  // An array of tables (inline or not), each read by its own reader.
  std::optional<std::vector<TableReader>> tables(std::string_view key);
  // A number in range, or a non-empty list of them (an axis of a sweep).
  std::optional<std::vector<double>> numbers(std::string_view key, const Range& range);

  // "PATH.KEY: expected WHAT, got GOT" at the key's line (the table's line if it is absent).
  [[noreturn]] void fail(std::string_view key, std::string_view what, std::string_view got) const;
  // Fails naming the value the key holds.
  [[noreturn]] void fail_value(std::string_view key, std::string_view what) const;

  // Where the key's value is, or the table if the key is absent.
  SourceLocation where(std::string_view key) const;
  // "aircraft[2].airspeed_mps".
  std::string path_of(std::string_view key) const;
  // "aircraft[2]".
  const std::string& path() const { return path_; }
  // "network.peers[1]".
  std::string element_path(std::string_view key, std::size_t index) const {
    return path_of(key) + "[" + std::to_string(index) + "]";
  }

  // Rejects every key of the table that no accessor asked for.
  void finish() const;

 private:
  SourceLocation location(const toml::node& node) const {
    return {file_, static_cast<int>(node.source().begin.line)};
  }

  const toml::table& table_;
  std::string path_;
  const std::filesystem::path& file_;
  std::vector<std::string> asked_;
};

const toml::node* TableReader::get(std::string_view key) {
  if (std::find(asked_.begin(), asked_.end(), key) == asked_.end()) asked_.emplace_back(key);
  return table_.get(key);
}

SourceLocation TableReader::where(std::string_view key) const {
  const toml::node* node = table_.get(key);
  return location(node != nullptr ? *node : static_cast<const toml::node&>(table_));
}

std::string TableReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, std::string_view what, std::string_view got) const {
  fail_expected(where(key), path_of(key), what, got);
}

void TableReader::fail_value(std::string_view key, std::string_view what) const {
  const toml::node* node = table_.get(key);
  fail(key, what, node != nullptr ? describe(*node) : "nothing (the key is missing)");
}

std::optional<double> TableReader::number(std::string_view key, const Range& range) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto value = number_of(*node);
  if (!value || !range.contains(*value)) fail_value(key, range.describe());
  return value;
}

std::optional<long long> TableReader::integer(std::string_view key, long long low, long long high) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* v = node->as_integer();
  if (v == nullptr || v->get() < low || v->get() > high) {
    fail_value(key, describe_integer(low, high));
  }
  return v->get();
}

std::optional<bool> TableReader::boolean(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* v = node->as_boolean();
  if (v == nullptr) fail_value(key, "true or false");
  return v->get();
}

std::optional<std::string> TableReader::string(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* v = node->as_string();
  if (v == nullptr) fail_value(key, "a string");
  return v->get();
}

std::optional<Eigen::Vector3d> TableReader::vector3(std::string_view key,
                                                    const std::array<Range, 3>& ranges) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr || array->size() != 3) fail_value(key, "an array of 3 numbers");
  Eigen::Vector3d vector;
  for (std::size_t i = 0; i < 3; ++i) {
    const toml::node& element = *array->get(i);
    const auto value = number_of(element);
    if (!value || !ranges[i].contains(*value)) {
      fail_expected(location(element), element_path(key, i), ranges[i].describe(),
                    describe(element));
    }
    vector[static_cast<Eigen::Index>(i)] = *value;
  }
  return vector;
}

std::optional<std::vector<Text>> TableReader::strings(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) fail_value(key, "an array of strings");
  std::vector<Text> texts;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    Text text;
    text.path = element_path(key, i);
    text.where = location(element);
    const auto* v = element.as_string();
    if (v == nullptr) fail_expected(text.where, text.path, "a string", describe(element));
    text.value = v->get();
    texts.push_back(std::move(text));
  }
  return texts;
}

std::optional<TableReader> TableReader::table(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* table = node->as_table();
  if (table == nullptr) fail_value(key, "a table");
  return TableReader(*table, path_of(key), file_);
}

std::optional<std::vector<TableReader>> TableReader::tables(std::string_view key) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables()) fail_value(key, "an array of tables");
  std::vector<TableReader> tables;
  for (std::size_t i = 0; i < array->size(); ++i) {
    tables.emplace_back(*array->get(i)->as_table(), element_path(key, i), file_);
  }
  return tables;
}

std::optional<std::vector<double>> TableReader::numbers(std::string_view key, const Range& range) {
  const toml::node* node = get(key);
  if (node == nullptr) return std::nullopt;
  const auto* array = node->as_array();
  if (array == nullptr) return std::vector<double>{*number(key, range)};
  const std::string wording = range.describe() + " or a non-empty list of them";
  if (array->empty()) fail(key, wording, "an empty list");
  std::vector<double> values;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const auto value = number_of(element);
    if (!value || !range.contains(*value)) {
      fail_expected(location(element), element_path(key, i), range.describe(), describe(element));
    }
    values.push_back(*value);
  }
  return values;
}

void TableReader::finish() const {
  for (const auto& [key, node] : table_) {
    if (std::find(asked_.begin(), asked_.end(), key.str()) != asked_.end()) continue;
    throw ParseError(location(node), printable(path_of(key.str())) +
                                         ": unknown key; expected one of " + join(asked_, ", "));
  }
}

// What the tables fill, and what [[aircraft]] set that is settled only at the end (it depends
// on the final type and on [network]).
struct Context {
  const std::filesystem::path& file;
  Exercise exercise;
  struct Pending {
    std::optional<pdu::EntityType> entity_type;
    std::optional<dyn::DrAlgorithm> dr_algorithm;
    std::string set_by;  // "aircraft[2]" once an [[aircraft]] table named this id
  };
  std::vector<Pending> pending;  // one per aircraft

  // A file the exercise names, relative to the exercise file's folder unless absolute; a
  // ParseError at `where` (its key `key_path`) if there is no such file.
  std::filesystem::path existing_file(const std::string& text, const SourceLocation& where,
                                      const std::string& key_path, std::string_view what) const {
    const std::filesystem::path given(text);
    const std::filesystem::path path =
        (given.is_absolute() ? given : file.parent_path() / given).lexically_normal();
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (!std::filesystem::is_regular_file(status)) {
      const bool exists = std::filesystem::exists(status);
      fail_expected(where, key_path, what,
                    in_quotes(text, '"') +
                        (exists ? " (not a regular file: " : " (no such file: ") +
                        printable(path.string(), 4 * kMaxShownChars) + ")");
    }
    return path;
  }
};

// the loaded specification types, for messages: "4, 10, 747"
std::string known_types(const Exercise& exercise) {
  std::vector<std::string> types;
  for (const Specification& s : exercise.specifications) {
    types.push_back(std::to_string(s.spec.type));
  }
  return types.empty() ? "none" : join(types, ", ");
}

// the dead-reckoning algorithm a key names, if the table has the key
std::optional<dyn::DrAlgorithm> read_dr_algorithm(TableReader& table) {
  const auto name = table.string("dr_algorithm");
  if (!name) return std::nullopt;
  const auto algorithm = parse_dr_algorithm(*name);
  if (!algorithm) {
    table.fail_value("dr_algorithm", "STATIC, FPW, RPW, RVW, FVW, FPB, RPB, RVB or FVB");
  }
  return algorithm;
}

// the flight records of loaded aircraft files become the exercise's first aircraft
void adopt(AircraftCatalog catalog, Context& context) {
  Exercise& e = context.exercise;
  e.specifications = std::move(catalog.specifications);
  e.warnings = std::move(catalog.warnings);
  for (FlightRecord& flight : catalog.flights) {
    AircraftSetup setup;
    setup.initial = std::move(flight.initial);
    e.aircraft.push_back(std::move(setup));
    context.pending.emplace_back();
  }
}

// [exercise]: aircraft files and origin
void read_exercise(TableReader& table, Context& context) {
  if (auto origin = table.table("origin")) {
    GeodeticOrigin& o = context.exercise.origin;
    o.latitude_deg = origin->number("latitude_deg", within(-90, 90)).value_or(o.latitude_deg);
    o.longitude_deg = origin->number("longitude_deg", within(-180, 180)).value_or(o.longitude_deg);
    o.altitude_m = origin->number("altitude_m").value_or(o.altitude_m);
    origin->finish();
  }

  std::vector<AircraftFile> files;
  for (const Text& name : table.strings("aircraft_files").value_or(std::vector<Text>{})) {
    files.push_back(load_aircraft_file(
        context.existing_file(name.value, name.where, name.path, "an aircraft data file")));
  }
  adopt(resolve_types(std::move(files)), context);
}

// "a.b.c.d" as a number (host order), or nullopt
std::optional<std::uint32_t> dotted_quad(std::string_view text) {
  const std::vector<std::string_view> parts = split_at(text, '.');
  if (parts.size() != 4) return std::nullopt;
  std::uint32_t address = 0;
  for (const std::string_view part : parts) {
    if (part.empty() || part.size() > 3 || part.find_first_not_of("0123456789") != part.npos) {
      return std::nullopt;
    }
    const int n = std::stoi(std::string(part));
    if (n > 255) return std::nullopt;
    address = address << 8 | static_cast<std::uint32_t>(n);
  }
  return address;
}

// [network.area_of_interest]
AreaOfInterest read_area_of_interest(TableReader& table, const TransportSettings& transport) {
  AreaOfInterest a;
  a.cell_m = table.number("cell_m", above(0)).value_or(a.cell_m);
  a.radius_m = table.number("radius_m", at_least(0)).value_or(a.radius_m);
  a.margin_m = table.number("margin_m", at_least(0)).value_or(a.margin_m);
  if (const auto groups = table.string("groups")) {
    // a block of multicast groups, a.b.c.d/n, whole: its address the block's first, none of it
    // in 224.0.0.0/24 (local network control, never forwarded nor snooped)
    const std::vector<std::string_view> parts = split_at(*groups, '/');
    const std::optional<std::uint32_t> first =
        parts.size() == 2 ? dotted_quad(parts[0]) : std::nullopt;
    const bool length_ok = parts.size() == 2 && !parts[1].empty() && parts[1].size() <= 2 &&
                           parts[1].find_first_not_of("0123456789") == parts[1].npos;
    const int length = length_ok ? std::stoi(std::string(parts[1])) : -1;
    const std::uint64_t count = length >= 4 && length <= 32 ? std::uint64_t{1} << (32 - length) : 0;
    const bool whole = first && count > 0 && (*first & (count - 1)) == 0;
    const bool multicast = first && (*first >> 28) == 0xE && (*first + count - 1) >> 28 == 0xE;
    const bool control = first && *first <= 0xE00000FF;
    if (!whole || !multicast || control) {
      table.fail_value("groups",
                       "a block of multicast groups \"a.b.c.d/n\" (a.b.c.d its first address, "
                       "inside 224.0.0.0/4 and above 224.0.0.255), such as \"239.2.0.0/16\"");
    }
    a.first_group = *first;
    a.prefix_length = length;
  }
  const std::optional<std::uint32_t> main = dotted_quad(transport.group);
  if (main && *main >= a.first_group && *main - a.first_group < a.group_count()) {
    table.fail("groups", "a block without the exercise's group " + transport.group,
               in_quotes(transport.group, '"') + " inside it");
  }
  return a;
}

// [network]: transport, DIS identity, send policy, area of interest
void read_network(TableReader& table, Context& context) {
  NetworkSettings& n = context.exercise.network;
  TransportSettings& t = n.transport;

  // transport
  if (const auto mode = table.string("mode")) {
    const auto found = std::find_if(kTransportModeNames.begin(), kTransportModeNames.end(),
                                    [&](const auto& m) { return m.first == *mode; });
    if (found == kTransportModeNames.end()) {
      table.fail_value("mode", "\"multicast\", \"broadcast\" or \"unicast\"");
    }
    t.mode = found->second;
  }
  const auto read_address = [&](std::string_view key, std::string& target) {
    if (auto text = table.string(key)) {
      if (text->empty()) table.fail_value(key, "an address");
      target = std::move(*text);
    }
  };
  read_address("group", t.group);
  read_address("interface", t.interface);
  t.port = static_cast<int>(table.integer("port", 1, 65535).value_or(t.port));
  t.ttl = static_cast<int>(table.integer("ttl", 0, 255).value_or(t.ttl));
  t.loop = table.boolean("loop").value_or(t.loop);
  if (auto peers = table.strings("peers")) {
    for (Text& peer : *peers) {
      if (!split_host_port(peer.value)) {
        fail_expected(peer.where, peer.path, "\"address:port\" with a port in 1..65535",
                      in_quotes(peer.value, '\"'));
      }
      t.peers.push_back(std::move(peer.value));
    }
  }
  if (t.mode == TransportMode::unicast && t.peers.empty()) {
    table.fail("peers", "at least one \"address:port\" with mode = \"unicast\"", "none");
  }
  if (t.mode != TransportMode::unicast && !t.peers.empty()) {
    table.fail("peers", "no peers unless mode = \"unicast\"",
               std::to_string(t.peers.size()) + " peers");
  }

  // DIS identity
  n.exercise_id =
      static_cast<std::uint8_t>(table.integer("exercise_id", 1, 255).value_or(n.exercise_id));
  n.site = static_cast<std::uint16_t>(table.integer("site", kMinId, kMaxId).value_or(n.site));
  n.application = static_cast<std::uint16_t>(
      table.integer("application", kMinId, kMaxId).value_or(n.application));
  if (const auto version = table.integer("dis_version", 6, 7)) {
    n.dis_version = static_cast<std::uint8_t>(*version);
  }
  n.entity_limit = static_cast<std::size_t>(
      table.integer("entity_limit", 0, static_cast<long long>(kMaxEntityLimit))
          .value_or(static_cast<long long>(n.entity_limit)));
  t.receive_buffer_bytes = static_cast<std::size_t>(
      table.integer("receive_buffer_bytes", 1, std::numeric_limits<int>::max())
          .value_or(static_cast<long long>(t.receive_buffer_bytes)));

  // send policy: 0 switches a rule off
  dyn::SendPolicy& p = n.send_policy;
  p.algorithm = read_dr_algorithm(table).value_or(p.algorithm);
  const Range off_or_positive = at_least(0);
  p.position_threshold_m =
      table.number("position_threshold_m", off_or_positive).value_or(p.position_threshold_m);
  p.orientation_threshold_deg = table.number("orientation_threshold_deg", off_or_positive)
                                    .value_or(p.orientation_threshold_deg);
  p.rate_change_threshold_dps = table.number("rate_change_threshold_dps", off_or_positive)
                                    .value_or(p.rate_change_threshold_dps);
  p.heartbeat_s = table.number("heartbeat_s", off_or_positive).value_or(p.heartbeat_s);
  p.fixed_rate_hz = table.number("fixed_rate_hz", off_or_positive).value_or(p.fixed_rate_hz);

  if (auto aoi = table.table("area_of_interest")) {
    if (t.mode != TransportMode::multicast) {
      table.fail("area_of_interest", "mode = \"multicast\" (the cells are multicast groups)",
                 t.mode == TransportMode::broadcast ? "mode \"broadcast\"" : "mode \"unicast\"");
    }
    n.area_of_interest = read_area_of_interest(*aoi, t);
    aoi->finish();
  }
}

// [[aircraft]]: changes the flight record with its id, or adds an aircraft
void read_aircraft(TableReader& table, Context& context) {
  Exercise& e = context.exercise;

  // the aircraft this table is about
  const auto id = table.integer("id", kMinId, kMaxId);
  if (!id) table.fail_value("id", describe_integer(kMinId, kMaxId));
  auto setup = std::find_if(e.aircraft.begin(), e.aircraft.end(),
                            [&](const AircraftSetup& a) { return a.initial.id == *id; });
  const bool added = setup == e.aircraft.end();
  if (added) {
    AircraftSetup added_setup;
    added_setup.initial.id = static_cast<int>(*id);
    e.aircraft.push_back(std::move(added_setup));
    context.pending.emplace_back();
    setup = e.aircraft.end() - 1;
  }
  Context::Pending& pending = context.pending[static_cast<std::size_t>(setup - e.aircraft.begin())];
  if (!pending.set_by.empty()) {
    table.fail("id", "an id no other [[aircraft]] table has",
               std::to_string(*id) + " (also in " + pending.set_by + ")");
  }
  pending.set_by = table.path();
  dyn::InitialState& s = setup->initial;

  // type: a loaded specification; an added aircraft must name one
  const std::string type_wording = "the type of a loaded specification (" + known_types(e) + ")";
  if (const auto type = table.integer("type", 0, std::numeric_limits<int>::max())) {
    if (e.find_specification(static_cast<int>(*type)) == nullptr) {
      table.fail_value("type", type_wording);
    }
    s.type = static_cast<int>(*type);
  } else if (added) {
    table.fail_value("type",
                     type_wording + ", since no flight record has id " + std::to_string(*id));
  }

  // status
  if (const auto status = table.integer("status", 0, 2)) {
    s.status = static_cast<dyn::FlightStatus>(*status);
  }

  // position and velocity, NED and body axes
  s.position_ned_m = table.vector3("position_ned_m").value_or(s.position_ned_m);
  const auto airspeed = table.number("airspeed_mps", at_least(0));
  const auto body_velocity = table.vector3("body_velocity_mps");
  if (airspeed && body_velocity) {
    table.fail("body_velocity_mps", "airspeed_mps or body_velocity_mps, not both", "both keys");
  }
  if (airspeed) s.velocity_body_mps = {*airspeed, 0, 0};
  if (body_velocity) s.velocity_body_mps = *body_velocity;

  // attitude: heading, pitch, roll (3-2-1) in degrees; body rates in deg/s
  if (const auto attitude = table.vector3("attitude_deg", {Range{}, within(-90, 90), Range{}})) {
    s.heading_rad = (*attitude)[0] * kRadPerDeg;
    s.pitch_rad = (*attitude)[1] * kRadPerDeg;
    s.roll_rad = (*attitude)[2] * kRadPerDeg;
  }
  if (const auto rates = table.vector3("body_rates_dps")) {
    s.body_rates_rps = *rates * kRadPerDeg;
  }

  // autonomous turns; the bank is also the initial roll unless attitude_deg gives one
  if (const auto bank = table.number("bank_deg", strictly_within(-90, 90))) {
    s.bank_rad = *bank * kRadPerDeg;
    if (!table.has("attitude_deg")) s.roll_rad = s.bank_rad;
  }
  s.load_factor = table.number("load_factor", at_least(1)).value_or(s.load_factor);

  // piloted: trim and controls
  s.trim = table.boolean("trim").value_or(s.trim);
  if (const auto controls = table.string("controls")) {
    if (s.status != dyn::FlightStatus::piloted) {
      table.fail("controls", "a controls file only for a piloted aircraft (status 0)",
                 "status " + std::to_string(static_cast<int>(s.status)));
    }
    setup->controls_path = context.existing_file(*controls, table.where("controls"),
                                                 table.path_of("controls"), "a controls CSV file");
  }

  // what the aircraft announces
  if (const auto text = table.string("entity_type")) {
    pending.entity_type = pdu::parse_entity_type(*text);
    if (!pending.entity_type) {
      table.fail_value("entity_type", in_quotes(kEntityTypeForm, '"'));
    }
  }
  setup->force_id =
      static_cast<std::uint8_t>(table.integer("force_id", 0, 255).value_or(setup->force_id));
  if (auto marking = table.string("marking")) {
    const bool printable = std::all_of(marking->begin(), marking->end(),
                                       [](char c) { return c >= 0x20 && c <= 0x7e; });
    if (!printable || marking->size() > kMaxMarkingChars) {
      table.fail_value("marking", "at most 11 printable ASCII characters");
    }
    setup->marking = std::move(*marking);
  }
  pending.dr_algorithm = read_dr_algorithm(table);
  setup->reserve = table.boolean("reserve").value_or(false);

  // what it fires, when, at whom
  if (auto orders = table.tables("fire")) {
    for (TableReader& order : *orders) {
      FireOrder o;
      const auto t = order.number("t_s", at_least(0));
      if (!t) order.fail_value("t_s", "a time >= 0 (s from the start)");
      o.t_s = *t;
      const auto word = order.string("weapon");
      const std::optional<Weapon> weapon = word ? parse_weapon(*word) : std::nullopt;
      if (!weapon) order.fail_value("weapon", "\"gun\" or \"missile\"");
      o.weapon = *weapon;
      o.target = order.string("target").value_or("");
      order.finish();
      setup->fire.push_back(std::move(o));
    }
    std::sort(setup->fire.begin(), setup->fire.end(),
              [](const FireOrder& a, const FireOrder& b) { return a.t_s < b.t_s; });
  }
}

// [sweep]: the axes of a network-load experiment; thresholds default to [network]'s
void read_sweep(TableReader& table, Context& context) {
  SweepAxes s;
  s.line = table.where("").line;
  s.duration_line = table.where("duration_s").line;
  s.duration_s = table.number("duration_s", above(0)).value_or(s.duration_s);
  s.rate_hz = table.number("rate_hz", within(1, 1000)).value_or(s.rate_hz);
  s.seed = static_cast<std::uint64_t>(table.integer("seed", 0, kUnbounded).value_or(1));
  s.heartbeat_stagger = table.boolean("heartbeat_stagger").value_or(false);
  if (s.duration_s * s.rate_hz < 1) {
    table.fail("duration_s", "at least one frame (duration_s * rate_hz >= 1)",
               format_number(s.duration_s) + " s at " + format_number(s.rate_hz) + " Hz");
  }

  // dr_algorithm: a name or a list of names
  if (const toml::node* node = table.get("dr_algorithm")) {
    const std::string names = "STATIC, FPW, RPW, RVW, FVW, FPB, RPB, RVB or FVB";
    if (node->is_array()) {
      const auto texts = *table.strings("dr_algorithm");
      if (texts.empty()) table.fail("dr_algorithm", names + " or a list of them", "an empty list");
      for (const Text& text : texts) {
        const auto algorithm = parse_dr_algorithm(text.value);
        if (!algorithm) fail_expected(text.where, text.path, names, in_quotes(text.value, '"'));
        s.dr_algorithm.push_back(*algorithm);
      }
    } else {
      s.dr_algorithm.push_back(*read_dr_algorithm(table));
    }
  }

  // send rules (0 switches one off) and the simulated network
  const dyn::SendPolicy& p = context.exercise.network.send_policy;
  const Range off_or_positive = at_least(0);
  const auto axis = [&](std::string_view key, const Range& range, std::vector<double>& target,
                        double fallback) {
    target = table.numbers(key, range).value_or(std::vector<double>{fallback});
  };
  axis("position_threshold_m", off_or_positive, s.position_threshold_m, p.position_threshold_m);
  axis("orientation_threshold_deg", off_or_positive, s.orientation_threshold_deg,
       p.orientation_threshold_deg);
  axis("rate_change_threshold_dps", off_or_positive, s.rate_change_threshold_dps,
       p.rate_change_threshold_dps);
  axis("heartbeat_s", off_or_positive, s.heartbeat_s, p.heartbeat_s);
  axis("fixed_rate_hz", within(0, 1000), s.fixed_rate_hz, p.fixed_rate_hz);
  axis("loss", within(0, 1), s.loss, 0.0);
  axis("latency_ms", within(0, 60000), s.latency_ms, 0.0);
  axis("jitter_ms", within(0, 60000), s.jitter_ms, 0.0);
  axis("duplicate", within(0, 1), s.duplicate, 0.0);
  axis("reorder", within(0, 1), s.reorder, 0.0);
  // area of interest: [network.area_of_interest]'s cells and radius unless given (0: off)
  const std::optional<AreaOfInterest>& area = context.exercise.network.area_of_interest;
  axis("aoi_cell_m", off_or_positive, s.aoi_cell_m, area ? area->cell_m : 0.0);
  axis("aoi_radius_m", off_or_positive, s.aoi_radius_m, area.value_or(AreaOfInterest{}).radius_m);
  if (auto crowd = table.table("crowd")) {
    Crowd& c = s.crowd.emplace();
    c.count = static_cast<std::size_t>(crowd->integer("count", 1, kMaxCrowd).value_or(c.count));
    c.area_km = crowd->number("area_km", within(0.001, 20000)).value_or(c.area_km);
    c.seed = static_cast<std::uint64_t>(crowd->integer("seed", 0, kUnbounded).value_or(1));
    crowd->finish();
  }
  context.exercise.sweep = std::move(s);
}

// One top-level table and its reader, in reading order: [[aircraft]] needs the files of
// [exercise]. A new table is one reader and one row here.
struct TopLevelTable {
  std::string_view name;
  bool array;  // [[name]]: an array of tables
  void (*read)(TableReader& table, Context& context);
};

constexpr TopLevelTable kTables[] = {
    {"exercise", false, read_exercise},
    {"network", false, read_network},
    {"aircraft", true, read_aircraft},
    {"sweep", false, read_sweep},
};

// what [[aircraft]] left to the end: entity types from the specification, DR from [network]
void settle(Context& context) {
  Exercise& e = context.exercise;
  for (std::size_t i = 0; i < e.aircraft.size(); ++i) {
    AircraftSetup& setup = e.aircraft[i];
    const Context::Pending& pending = context.pending[i];
    const Specification* specification = e.find_specification(setup.initial.type);
    assert(specification != nullptr && "types are checked as they are read");
    setup.entity_type = pending.entity_type.value_or(specification->entity_type);
    setup.dr_algorithm = pending.dr_algorithm.value_or(e.network.send_policy.algorithm);
  }
}

Exercise read_toml(const std::filesystem::path& path) {
  // parse
  const std::string text = read_text_file(path);
  toml::table root;
  try {
    root = toml::parse(text, path.string());
  } catch (const toml::parse_error& error) {
    throw ParseError({path, static_cast<int>(error.source().begin.line)},
                     "invalid TOML: " + printable(error.description(), 4 * kMaxShownChars));
  }
  Context context{path, Exercise{}, {}};
  context.exercise.path = path;

  // each known table in order
  TableReader top(root, "", path);
  for (const TopLevelTable& entry : kTables) {
    const toml::node* node = top.get(entry.name);
    if (node == nullptr) continue;
    const std::string wording = entry.array
                                    ? "an array of tables [[" + std::string(entry.name) + "]]"
                                    : "a table [" + std::string(entry.name) + "]";
    if (!entry.array) {
      if (!node->is_table()) top.fail_value(entry.name, wording);
      TableReader table(*node->as_table(), std::string(entry.name), path);
      entry.read(table, context);
      table.finish();
      continue;
    }
    const auto* array = node->as_array();
    if (array == nullptr || !array->is_array_of_tables()) top.fail_value(entry.name, wording);
    for (std::size_t i = 0; i < array->size(); ++i) {
      TableReader table(*array->get(i)->as_table(), top.element_path(entry.name, i), path);
      entry.read(table, context);
      table.finish();
    }
  }
  top.finish();

  settle(context);
  return std::move(context.exercise);
}

Exercise read_aircraft_file(const std::filesystem::path& path) {
  Context context{path, Exercise{}, {}};
  context.exercise.path = path;
  std::vector<AircraftFile> files;
  files.push_back(load_aircraft_file(path));
  adopt(resolve_types(std::move(files)), context);
  settle(context);
  return std::move(context.exercise);
}

}  // namespace

const Specification* Exercise::find_specification(int type) const {
  return config::find_specification(specifications, type);
}

std::optional<dyn::DrAlgorithm> parse_dr_algorithm(std::string_view name) {
  for (const dyn::DrAlgorithm algorithm : dyn::kDrAlgorithms) {
    if (equals_ignoring_case(name, dyn::to_string(algorithm))) return algorithm;
  }
  return std::nullopt;
}

Exercise load_exercise(const std::filesystem::path& path) {
  const std::string extension = path.extension().string();
  if (equals_ignoring_case(extension, ".toml")) return read_toml(path);
  if (equals_ignoring_case(extension, ".dat")) return read_aircraft_file(path);
  throw ParseError({path, 0}, "expected an exercise file (.toml) or an aircraft data file (.dat)");
}

}  // namespace disnode::config
