#include "config/aircraft_file.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <utility>

#include "config/text.hpp"
#include "dynamics/units.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::config {
namespace {

// US customary to SI, exact by definition
constexpr double kNewtonsPerPound = 4.4482216152605;                     // lbf
constexpr double kKilogramsPerSlug = kNewtonsPerPound / kMetresPerFoot;  // lbf s^2 / ft
constexpr double kWattsPerHorsepower = 550.0 * kNewtonsPerPound * kMetresPerFoot;

constexpr int kMaxType = std::numeric_limits<int>::max();
constexpr double kMaxDeflectionRad = 1.5708;  // about pi/2: a larger limit is a unit mistake

constexpr std::string_view kFlightHeader = "flight record";
constexpr std::string_view kSpecificationHeader = "specification record";

// the record a header line opens, if it is one ("Flight Record", any case and spacing)
enum class Header { none, flight, specification };

Header header_of(std::string_view text) {
  const auto words = split_whitespace(text);
  if (words.size() != 2) return Header::none;
  const std::string joined = std::string(words[0]) + " " + std::string(words[1]);
  if (equals_ignoring_case(joined, kFlightHeader)) return Header::flight;
  if (equals_ignoring_case(joined, kSpecificationHeader)) return Header::specification;
  return Header::none;
}

// the text between a line's first '/' and the next one (or the end of the line), trimmed
std::string_view first_label(std::string_view label_part) {
  return trim(label_part.substr(0, label_part.find('/')));
}

// One line of a record: its numbers (the text before the first '/'), the names they go by in
// messages, and the label text after the '/'.
struct FieldLine {
  SourceLocation where;
  std::vector<std::string_view> tokens;
  std::vector<std::string_view> names;
  std::string_view label;

  double number(std::size_t i, const Range& range = {}) const {
    return expect_number(tokens[i], range, where, names[i]);
  }
  // number i in `range`, times a unit's factor to SI, which must stay finite
  double converted(std::size_t i, const Range& range, double factor) const {
    const double value = number(i, range) * factor;
    if (!std::isfinite(value)) {
      fail_expected(where, names[i], range.describe() + " that stays finite in SI units",
                    in_quotes(tokens[i]));
    }
    return value;
  }
  long long integer(std::size_t i, long long low, long long high) const {
    return expect_integer(tokens[i], low, high, where, names[i]);
  }
};

// Reads one aircraft data file record by record.
class Parser {
 public:
  Parser(std::string_view text, const std::filesystem::path& path) : lines_(text), path_(path) {}

  AircraftFile parse();

 private:
  std::optional<Line> peek();
  std::optional<Line> take();
  SourceLocation at(int line) const { return {path_, line}; }

  FieldLine split(const Line& line) const;
  FieldLine field(std::string_view record, int header_line, std::string_view names);

  void parse_flight(int header_line);
  void parse_specification(int header_line);
  void parse_extension(const FieldLine& line, Specification& specification,
                       std::map<std::string, int>& seen);

  LineReader lines_;
  std::optional<Line> pending_;
  const std::filesystem::path& path_;
  AircraftFile file_;
};

std::optional<Line> Parser::peek() {
  if (!pending_) pending_ = lines_.next();
  return pending_;
}

std::optional<Line> Parser::take() {
  auto line = peek();
  pending_.reset();
  return line;
}

FieldLine Parser::split(const Line& line) const {
  const auto slash = line.text.find('/');
  FieldLine fields;
  fields.where = at(line.number);
  fields.tokens = split_whitespace(line.text.substr(0, slash));
  if (slash != std::string_view::npos) fields.label = line.text.substr(slash + 1);
  return fields;
}

// the next line of a record, which must hold one number per name in `names`
FieldLine Parser::field(std::string_view record, int header_line, std::string_view names) {
  const auto line = peek();
  if (!line || header_of(line->text) != Header::none) {
    const int where = line ? line->number : lines_.line_number();
    throw ParseError(at(where), std::string(record) + " of line " + std::to_string(header_line) +
                                    " ends before its " + std::string(names) + " line");
  }
  take();

  FieldLine fields = split(*line);
  fields.names = split_whitespace(names);
  if (fields.tokens.size() != fields.names.size()) {
    const std::size_t n = fields.names.size();
    fail_expected(fields.where, names,
                  std::to_string(n) + (n == 1 ? " number" : " numbers") + " before the /label/",
                  std::to_string(fields.tokens.size()));
  }
  // the format labels every line (Fig. 14); a line without one is cut short or not this format
  if (trim(fields.label).empty()) {
    fail_expected(fields.where, names, "a /label/ after the numbers",
                  in_quotes(line->text) + " (no label)");
  }
  return fields;
}

AircraftFile Parser::parse() {
  file_.path = path_;
  while (const auto line = take()) {
    switch (header_of(line->text)) {
      case Header::flight:
        parse_flight(line->number);
        break;
      case Header::specification:
        parse_specification(line->number);
        break;
      case Header::none:
        fail_expected(at(line->number), "record header",
                      "'Flight Record' or 'Specification Record'", in_quotes(line->text));
    }
  }
  if (file_.flights.empty() && file_.specifications.empty()) {
    throw ParseError(at(0), "expected at least one 'Flight Record' or 'Specification Record'");
  }
  return std::move(file_);
}

void Parser::parse_flight(int header_line) {
  constexpr std::string_view kRecord = "Flight Record";
  const auto next = [&](std::string_view name) { return field(kRecord, header_line, name); };

  FlightRecord record;
  dyn::InitialState& s = record.initial;

  // identity
  const FieldLine id = next("id");
  s.id = static_cast<int>(id.integer(0, pdu::kMinIdNumber, pdu::kMaxIdNumber));
  record.id_location = id.where;
  const FieldLine type = next("type");
  s.type = static_cast<int>(type.integer(0, 0, kMaxType));
  record.type_location = type.where;

  // speed and SGI position: x east, y up, z south (0 - x: no negative zero for a 0 field)
  const double airspeed_mps = next("airspeed").converted(0, at_least(0), kMetresPerFoot);
  const double posx_m = next("posx").converted(0, {}, kMetresPerFoot);
  const double altitude_m = next("altitude").converted(0, {}, kMetresPerFoot);
  const double posz_m = next("posz").converted(0, {}, kMetresPerFoot);
  s.velocity_body_mps = {airspeed_mps, 0, 0};
  s.position_ned_m = {0.0 - posz_m, posx_m, 0.0 - altitude_m};

  // attitude and turn, angles in degrees
  s.heading_rad = next("heading").converted(0, {}, kRadPerDeg);
  s.bank_rad = next("bank").number(0, strictly_within(-90, 90)) * kRadPerDeg;
  s.roll_rad = s.bank_rad;
  s.load_factor = next("gforce").number(0, at_least(1));

  // status: 0 piloted, 1 level turn, 2 g-controlled turn
  const FieldLine status = next("status");
  const auto code = parse_integer(status.tokens[0]);
  if (!code || *code < 0 || *code > 2) {
    fail_expected(status.where, "status", "0 (piloted), 1 (level turn) or 2 (g-controlled turn)",
                  in_quotes(status.tokens[0]));
  }
  s.status = static_cast<dyn::FlightStatus>(*code);

  file_.flights.push_back(std::move(record));
}

void Parser::parse_specification(int header_line) {
  constexpr std::string_view kRecord = "Specification Record";
  const auto next = [&](std::string_view name) { return field(kRecord, header_line, name); };

  Specification specification;
  dyn::AircraftSpec& a = specification.spec;

  // type and name: "4 /type aircraft A4/" names the type "A4"
  const FieldLine type = next("type");
  a.type = static_cast<int>(type.integer(0, 0, kMaxType));
  specification.location = type.where;
  std::string_view name = first_label(type.label);
  if (name.size() >= 13 && equals_ignoring_case(name.substr(0, 13), "type aircraft")) {
    name = trim(name.substr(13));
  }
  specification.name = name.empty() ? "type " + std::to_string(a.type) : std::string(name);

  // engine kind: 1 jet, 0 propeller
  const bool jet = next("jet_or_prop").integer(0, 0, 1) == 1;
  a.propulsion = jet ? dyn::Propulsion::jet : dyn::Propulsion::propeller;

  // geometry and mass
  a.span_m = next("b").converted(0, above(0), kMetresPerFoot);
  a.area_m2 = next("S").converted(0, above(0), kMetresPerFoot * kMetresPerFoot);
  a.chord_m = next("c").converted(0, above(0), kMetresPerFoot);
  a.mass_kg = next("m").converted(0, above(0), kKilogramsPerSlug);
  constexpr double kInertia = kKilogramsPerSlug * kMetresPerFoot * kMetresPerFoot;
  a.ixx_kgm2 = next("Ix").converted(0, above(0), kInertia);
  a.iyy_kgm2 = next("Iy").converted(0, above(0), kInertia);
  a.izz_kgm2 = next("Iz").converted(0, above(0), kInertia);
  const FieldLine ixz_line = next("Ixz");
  a.ixz_kgm2 = ixz_line.converted(0, {}, kInertia);

  // the inertia matrix [Ix 0 -Ixz; 0 Iy 0; -Ixz 0 Iz] is positive definite iff Ix Iz > Ixz^2,
  // the determinant D of (3.25), which must also be finite for the model to divide by it
  const double determinant = a.ixx_kgm2 * a.izz_kgm2 - a.ixz_kgm2 * a.ixz_kgm2;
  if (!std::isfinite(determinant) || determinant <= 0) {
    throw ParseError(ixz_line.where, "Ixz: inertia matrix not positive definite: Ix*Iz - Ixz^2 = " +
                                         format_number(determinant / (kInertia * kInertia)) +
                                         " slug^2 ft^4, expected a finite number > 0");
  }

  // engine: thrust in lbf; the second figure is shaft horsepower for a propeller
  a.max_thrust_n = next("max_thrust").converted(0, at_least(0), kNewtonsPerPound);
  const FieldLine mil = next("mil_thrust_or_horsepower");
  if (jet) {
    a.mil_thrust_n = mil.converted(0, at_least(0), kNewtonsPerPound);
  } else {
    a.power_w = mil.converted(0, at_least(0), kWattsPerHorsepower);
  }

  // stability derivatives, per radian, in the paper's order (3.3)-(3.11)
  dyn::AeroCoefficients& k = a.aero;
  const FieldLine drag = next("CDo CDa");
  k.cd0 = drag.number(0);
  k.cd_alpha = drag.number(1);
  const FieldLine lift = next("CLo CLa CLq CLda CLde");
  k.cl0 = lift.number(0);
  k.cl_alpha = lift.number(1);
  k.cl_q = lift.number(2);
  k.cl_alpha_dot = lift.number(3);
  k.cl_elevator = lift.number(4);
  const FieldLine pitch = next("CMo CMq CMa CMda CMde");
  k.cm0 = pitch.number(0);
  k.cm_q = pitch.number(1);
  k.cm_alpha = pitch.number(2);
  k.cm_alpha_dot = pitch.number(3);
  k.cm_elevator = pitch.number(4);
  const FieldLine side = next("CYb CYdr");
  k.cy_beta = side.number(0);
  k.cy_rudder = side.number(1);
  const FieldLine roll = next("CLb CLp CLr CLda CLdr");  // rolling moment, despite the L
  k.croll_beta = roll.number(0);
  k.croll_p = roll.number(1);
  k.croll_r = roll.number(2);
  k.croll_aileron = roll.number(3);
  k.croll_rudder = roll.number(4);
  const FieldLine yaw = next("CNb CNp CNr CNda CNdr");
  k.cn_beta = yaw.number(0);
  k.cn_p = yaw.number(1);
  k.cn_r = yaw.number(2);
  k.cn_aileron = yaw.number(3);
  k.cn_rudder = yaw.number(4);

  // surface limits in radians; a negative limit is a magnitude
  const FieldLine limits = next("rudder_limit aileron_limit elevator_limit");
  const Range magnitude = within(-kMaxDeflectionRad, kMaxDeflectionRad);
  a.rudder_limit_rad = std::abs(limits.number(0, magnitude));
  a.aileron_limit_rad = std::abs(limits.number(1, magnitude));
  a.elevator_limit_rad = std::abs(limits.number(2, magnitude));

  // optional extension lines, each known by its label, until the next record
  std::map<std::string, int> seen;
  while (const auto line = peek()) {
    if (header_of(line->text) != Header::none) break;
    take();
    parse_extension(split(*line), specification, seen);
  }

  file_.specifications.push_back(std::move(specification));
}

// One optional line of a specification record: its values and the label naming it; `names`
// names the values in messages (the label itself when there is one value).
struct Extension {
  std::string_view label;
  void (*apply)(const FieldLine& line, Specification& specification);
  std::string_view names = {};
};

constexpr Extension kExtensions[] = {
    {"entity type",
     [](const FieldLine& line, Specification& s) {
       const auto type = pdu::parse_entity_type(line.tokens[0]);
       if (!type) {
         fail_expected(line.where, "entity type", kEntityTypeForm, in_quotes(line.tokens[0]));
       }
       s.entity_type = *type;
     }},
    {"spool rate", [](const FieldLine& line,
                      Specification& s) { s.spec.spool_rate_per_s = line.number(0, above(0)); }},
    {"max rpm",
     [](const FieldLine& line, Specification& s) { s.spec.max_rpm = line.number(0, above(0)); }},
    {"propeller efficiency",
     [](const FieldLine& line, Specification& s) {
       s.spec.propeller_efficiency = line.number(0, Range{.low = 0, .high = 1, .low_open = true});
     }},
    {"propeller diameter",
     [](const FieldLine& line, Specification& s) {
       s.spec.propeller_diameter_m = line.converted(0, at_least(0), kMetresPerFoot);
     }},
    {"timestep factor",
     [](const FieldLine& line, Specification& s) {
       // sub-steps per ft/s of airspeed in the file, per m/s inside: n = factor * Vt
       s.spec.timestep_factor = line.converted(0, above(0), 1 / kMetresPerFoot);
     }},
    {"CDde",
     [](const FieldLine& line, Specification& s) { s.spec.aero.cd_elevator = line.number(0); }},
    {"speed derivatives",
     [](const FieldLine& line, Specification& s) {
       // CLu CDu Cmu, per unit of Vt / Vref, and Vref in ft/s
       dyn::AeroCoefficients& k = s.spec.aero;
       k.cl_u = line.number(0);
       k.cd_u = line.number(1);
       k.cm_u = line.number(2);
       k.speed_reference_mps = line.converted(3, above(0), kMetresPerFoot);
     },
     "CLu CDu Cmu reference_airspeed"},
    {"gun",
     [](const FieldLine& line, Specification& s) {
       s.weapons.gun = GunSpec{.rounds = static_cast<int>(line.integer(0, 1, 100000)),
                               .rate_rpm = line.number(1, above(0)),
                               .muzzle_speed_mps = line.converted(2, above(0), kMetresPerFoot),
                               .range_m = line.converted(3, above(0), kMetresPerFoot)};
     },
     "rounds rate_rpm muzzle_speed range"},
    {"missile",
     [](const FieldLine& line, Specification& s) {
       const auto type = pdu::parse_entity_type(line.tokens[1]);
       if (!type || type->kind != pdu::kMunitionKind) {
         fail_expected(line.where, "entity_type",
                       "a munition's " + std::string(kEntityTypeForm) + " with kind 2",
                       in_quotes(line.tokens[1]));
       }
       MissileSpec m{.count = static_cast<int>(line.integer(0, 1, 1000)),
                     .entity_type = *type,
                     .speed_mps = line.converted(2, above(0), kMetresPerFoot),
                     .turn_limit_g = line.number(3, above(0)),
                     .fuze_m = line.converted(4, above(0), kMetresPerFoot),
                     .flight_time_s = line.number(5, above(0)),
                     .kill_radius_m = line.converted(6, above(0), kMetresPerFoot),
                     .damage_radius_m = line.converted(7, above(0), kMetresPerFoot),
                     .seeker_half_angle_rad =
                         line.number(8, Range{.low = 0, .high = 90, .low_open = true}) * kRadPerDeg,
                     .seeker_range_m = line.converted(9, above(0), kMetresPerFoot)};
       if (m.damage_radius_m < m.kill_radius_m) {
         fail_expected(line.where, "damage_radius",
                       "at least the kill_radius (" + std::string(line.tokens[6]) + " ft)",
                       in_quotes(line.tokens[7]));
       }
       s.weapons.missile = m;
     },
     "count entity_type speed turn_limit_g fuze_distance flight_time kill_radius damage_radius "
     "seeker_half_angle_deg seeker_range"},
};

void Parser::parse_extension(const FieldLine& line, Specification& specification,
                             std::map<std::string, int>& seen) {
  // find the line's kind by its label
  const std::string_view label = first_label(line.label);
  const Extension* extension = nullptr;
  for (const Extension& candidate : kExtensions) {
    if (equals_ignoring_case(label, candidate.label)) extension = &candidate;
  }
  if (extension == nullptr) {
    std::vector<std::string> known;
    for (const Extension& candidate : kExtensions) known.push_back(in_quotes(candidate.label, '/'));
    fail_expected(line.where, "specification extension", "a line labelled " + join(known, ", "),
                  line.label.empty() ? std::string("a line without a /label/")
                                     : "'/" + printable(label) + "/'");
  }

  // each kind once per record, with its count of values
  const auto [first, inserted] = seen.emplace(std::string(extension->label), line.where.line);
  if (!inserted) {
    throw ParseError(line.where, "duplicate /" + std::string(extension->label) +
                                     "/ line in this specification record (first at line " +
                                     std::to_string(first->second) + ")");
  }
  FieldLine named = line;
  named.names =
      extension->names.empty() ? std::vector{extension->label} : split_whitespace(extension->names);
  if (line.tokens.size() != named.names.size()) {
    const std::size_t n = named.names.size();
    fail_expected(line.where, extension->label,
                  std::to_string(n) + (n == 1 ? " value" : " values") + " before the /label/",
                  std::to_string(line.tokens.size()));
  }
  extension->apply(named, specification);
}

// rejects a specification type or a flight id given twice
void check_unique(const std::vector<Specification>& specifications,
                  const std::vector<FlightRecord>& flights) {
  std::map<int, const SourceLocation*> types;
  for (const Specification& s : specifications) {
    const auto [first, inserted] = types.emplace(s.spec.type, &s.location);
    if (!inserted) {
      throw ParseError(s.location, "type: duplicate specification type " +
                                       std::to_string(s.spec.type) + " (first defined at " +
                                       to_string(*first->second) + ")");
    }
  }
  std::map<int, const SourceLocation*> ids;
  for (const FlightRecord& f : flights) {
    const auto [first, inserted] = ids.emplace(f.initial.id, &f.id_location);
    if (!inserted) {
      throw ParseError(f.id_location, "id: duplicate flight id " + std::to_string(f.initial.id) +
                                          " (first at " + to_string(*first->second) + ")");
    }
  }
}

}  // namespace

AircraftFile parse_aircraft_file(std::string_view text, const std::filesystem::path& path) {
  AircraftFile file = Parser(text, path).parse();
  check_unique(file.specifications, file.flights);
  return file;
}

AircraftFile load_aircraft_file(const std::filesystem::path& path) {
  return parse_aircraft_file(read_text_file(path), path);
}

const Specification* find_specification(const std::vector<Specification>& specifications,
                                        int type) {
  for (const Specification& s : specifications) {
    if (s.spec.type == type) return &s;
  }
  return nullptr;
}

AircraftCatalog resolve_types(std::vector<AircraftFile> files) {
  // gather everything, then check it once as a whole
  AircraftCatalog catalog;
  for (AircraftFile& file : files) {
    for (Specification& s : file.specifications) catalog.specifications.push_back(s);
  }
  for (const AircraftFile& file : files) {
    for (const FlightRecord& f : file.flights) catalog.flights.push_back(f);
  }
  check_unique(catalog.specifications, catalog.flights);

  // each flight's type: any file's specification, else its own file's only one
  std::size_t index = 0;
  for (const AircraftFile& file : files) {
    for (std::size_t i = 0; i < file.flights.size(); ++i, ++index) {
      FlightRecord& flight = catalog.flights[index];
      const int type = flight.initial.type;
      if (find_specification(catalog.specifications, type) != nullptr) continue;

      std::string missing = "type: no specification defines type " + std::to_string(type);
      if (file.specifications.size() == 1) {
        const Specification& only = file.specifications.front();
        flight.initial.type = only.spec.type;
        catalog.warnings.push_back(to_string(flight.type_location) + ": " + missing +
                                   "; the flight record flies its file's only specification, " +
                                   "type " + std::to_string(only.spec.type) + " (" +
                                   printable(only.name) + ")");
        continue;
      }
      std::vector<std::string> known;
      for (const Specification& s : catalog.specifications) {
        known.push_back(std::to_string(s.spec.type));
      }
      throw ParseError(flight.type_location,
                       missing + (known.empty() ? " (no specification is loaded)"
                                                : " (loaded types: " + join(known, ", ") + ")"));
    }
  }
  return catalog;
}

}  // namespace disnode::config
