#include "node/tools/workbench.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>

#include "config/aircraft_file.hpp"
#include "config/exercise.hpp"
#include "dynamics/format.hpp"
#include "dynamics/units.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// a coupling (relative eigenvalue change) below this lets the two sets be solved apart
constexpr double kNegligibleCoupling = 1e-6;

bool is_data_file(const fs::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".dat";
}

// trims one specification at a condition; `origin` says where the condition came from, in a
// failure's message
TrimmedAircraft trimmed(const fs::path& file, const config::Specification& spec,
                        std::optional<int> id, double airspeed_mps, double altitude_m,
                        double heading_rad, double flight_path_rad,
                        const std::string& origin = "") {
  TrimmedAircraft t;
  t.file = file;
  t.name = spec.name;
  t.type = spec.spec.type;
  t.id = id;
  t.airframe = dyn::make_airframe(spec.spec);
  t.airspeed_mps = airspeed_mps;
  t.altitude_m = altitude_m;
  t.heading_rad = heading_rad;
  t.flight_path_rad = flight_path_rad;
  const std::string description = file.string() + " " +
                                  (id ? "aircraft " + std::to_string(*id) + " " : "") + "(type " +
                                  std::to_string(t.type) + ")" + origin;
  t.trim = dyn::trim_level_flight(t.airframe, airspeed_mps, {0, 0, -altitude_m}, heading_rad,
                                  description, flight_path_rad);
  return t;
}

// the types of these specifications, "4, 10"
std::string types_of(const std::vector<config::Specification>& specs) {
  std::string out;
  for (const config::Specification& s : specs) {
    out += (out.empty() ? "" : ", ") + std::to_string(s.spec.type);
  }
  return out;
}

// thrust (N) of a trimmed aircraft with its engine at an rpm
double thrust_at(const TrimmedAircraft& a, double rpm) {
  dyn::State s = a.trim.state;
  s.rpm = rpm;
  const dyn::FrameInputs in = dyn::frame_inputs(a.airframe, a.trim.controls, a.altitude_m);
  return dyn::evaluate(a.airframe, in, dyn::OrientationMethod::quaternion, s).thrust_n;
}

// "A4 (a4.dat, type 4)" or "A4 (mixed.toml aircraft 1, type 4)"
std::string label_of(const TrimmedAircraft& a) {
  return a.name + " (" + a.file.filename().string() +
         (a.id ? " aircraft " + std::to_string(*a.id) : "") + ", type " + std::to_string(a.type) +
         ")";
}

// a number for JSON, null when it does not apply
Json json_of(const std::optional<double>& x) {
  return x ? Json(*x) : Json(nullptr);
}

// the trim of an aircraft and its margins to the limits, as JSON
Json trim_json(const TrimmedAircraft& a) {
  const dyn::Trim& t = a.trim;
  const dyn::Airframe& af = a.airframe;
  const double thrust_n = thrust_at(a, t.state.rpm), max_thrust_n = thrust_at(a, af.max_rpm);
  Json j;
  j["alpha_deg"] = t.alpha_rad * kDegPerRad;
  j["pitch_deg"] = t.pitch_rad * kDegPerRad;
  j["flight_path_deg"] = a.flight_path_rad * kDegPerRad;
  j["elevator_deg"] = t.elevator_rad * kDegPerRad;
  j["elevator_stick"] = t.controls.elevator;
  j["throttle"] = t.controls.throttle;
  j["thrust_n"] = thrust_n;
  j["rpm"] = t.state.rpm;
  j["limits"] = {{"alpha_deg", dyn::kTrimAlphaLimitRad * kDegPerRad},
                 {"elevator_deg", af.elevator_limit_rad * kDegPerRad},
                 {"aileron_deg", af.aileron_limit_rad * kDegPerRad},
                 {"rudder_deg", af.rudder_limit_rad * kDegPerRad},
                 {"throttle", 1.0},
                 {"thrust_n", max_thrust_n}};
  j["margins"] = {{"alpha_deg", (dyn::kTrimAlphaLimitRad - std::abs(t.alpha_rad)) * kDegPerRad},
                  {"elevator_deg", (af.elevator_limit_rad - std::abs(t.elevator_rad)) * kDegPerRad},
                  {"aileron_deg", af.aileron_limit_rad * kDegPerRad},
                  {"rudder_deg", af.rudder_limit_rad * kDegPerRad},
                  {"throttle", 1 - t.controls.throttle},
                  {"thrust_n", max_thrust_n - thrust_n}};
  j["newton_iterations"] = t.iterations;
  j["residual_mps2"] = t.residual_mps2;
  return j;
}

// the aircraft's file, type and condition, as JSON
Json aircraft_json(const TrimmedAircraft& a) {
  Json j;
  j["file"] = a.file.string();
  j["name"] = a.name;
  j["type"] = a.type;
  j["id"] = a.id ? Json(*a.id) : Json(nullptr);
  j["airspeed_mps"] = a.airspeed_mps;
  j["altitude_m"] = a.altitude_m;
  j["heading_deg"] = a.heading_rad * kDegPerRad;
  j["trim"] = trim_json(a);
  return j;
}

// a matrix as JSON rows
template <class M>
Json matrix_json(const M& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    rows.push_back(row);
  }
  return rows;
}

// one mode as JSON
Json mode_json(const dyn::Mode& m) {
  Json j;
  j["name"] = m.name;
  j["set"] = m.longitudinal ? "longitudinal" : "lateral-directional";
  j["eigenvalue"] = {m.eigenvalue.real(), m.eigenvalue.imag()};
  j["omega_n_radps"] = json_of(m.figures.omega_n_radps);
  j["zeta"] = json_of(m.figures.zeta);
  j["period_s"] = json_of(m.figures.period_s);
  j["time_constant_s"] = json_of(m.figures.time_constant_s);
  j["time_to_half_s"] = json_of(m.figures.time_to_half_s);
  j["time_to_double_s"] = json_of(m.figures.time_to_double_s);
  return j;
}

constexpr const char* kStateNames[] = {"u", "w", "q", "theta", "altitude", "rpm",
                                       "v", "p", "r", "phi",   "psi"};
constexpr const char* kInputNames[] = {"elevator", "aileron", "rudder", "throttle"};

// a table: a label column, then one column per aircraft
class Table {
 public:
  explicit Table(std::size_t columns) : columns_(columns) {}
  void row(const std::string& label, const std::vector<std::string>& cells) {
    std::printf("%-30s", label.c_str());
    for (std::size_t i = 0; i < columns_; ++i) {
      std::printf("  %-24s", i < cells.size() ? cells[i].c_str() : "");
    }
    std::printf("\n");
  }

 private:
  std::size_t columns_;
};

// a figure the analysis may not have, "-" without it
std::string format_figure(const char* fmt, const std::optional<double>& x) {
  return x ? format_number(fmt, *x) : "-";
}

// the trim rows of a table, one cell per aircraft
void trim_rows(Table& table, const std::vector<TrimmedAircraft>& aircraft) {
  const auto cells = [&](auto f) {
    std::vector<std::string> out;
    for (const TrimmedAircraft& a : aircraft) out.push_back(f(a, trim_json(a)));
    return out;
  };
  const auto value_and_margin = [&](const char* fmt, const char* key, double scale) {
    return cells([=](const TrimmedAircraft&, const Json& j) {
      return format_number(fmt, j[key].get<double>() * scale) + " (" +
             format_number(fmt, j["margins"][key].get<double>() * scale) + ")";
    });
  };
  table.row("airspeed m/s", cells([](const TrimmedAircraft& a, const Json&) {
              return format_number("%.1f", a.airspeed_mps);
            }));
  table.row("altitude m", cells([](const TrimmedAircraft& a, const Json&) {
              return format_number("%.0f", a.altitude_m);
            }));
  table.row("flight path deg", cells([](const TrimmedAircraft& a, const Json&) {
              return format_number("%.2f", a.flight_path_rad * kDegPerRad);
            }));
  table.row("alpha deg (margin)", value_and_margin("%.2f", "alpha_deg", 1));
  table.row("pitch deg", cells([](const TrimmedAircraft&, const Json& j) {
              return format_number("%.2f", j["pitch_deg"].get<double>());
            }));
  table.row("elevator deg (margin)", value_and_margin("%.2f", "elevator_deg", 1));
  table.row("elevator stick", cells([](const TrimmedAircraft&, const Json& j) {
              return format_number("%.3f", j["elevator_stick"].get<double>());
            }));
  table.row("throttle (margin)", value_and_margin("%.3f", "throttle", 1));
  table.row("thrust kN (margin)", value_and_margin("%.2f", "thrust_n", 1e-3));
  table.row("rpm", cells([](const TrimmedAircraft&, const Json& j) {
              return format_number("%.0f", j["rpm"].get<double>());
            }));
}

// the header row: each aircraft's name, file and type
void name_rows(Table& table, const std::vector<TrimmedAircraft>& aircraft) {
  std::vector<std::string> names, files;
  for (const TrimmedAircraft& a : aircraft) {
    names.push_back(a.name + (a.id ? " (aircraft " + std::to_string(*a.id) + ")" : ""));
    files.push_back(a.file.filename().string() + ", type " + std::to_string(a.type));
  }
  table.row("", names);
  table.row("", files);
}

// an eigenvalue as text, "-1.169 +3.217i"
std::string eigenvalue_text(std::complex<double> lambda) {
  if (lambda.imag() == 0) return format_number("%.4g", lambda.real());
  return format_number("%.4g", lambda.real()) + format_number(" %+.4gi", lambda.imag());
}

// prints A and B of one aircraft with the names of their rows and columns
void print_matrices(const TrimmedAircraft& a, const dyn::LinearModel& m) {
  std::printf("\n%s: A (rows d/dt of, columns per unit of)\n%-9s", label_of(a).c_str(), "");
  for (const char* name : kStateNames) std::printf(" %11s", name);
  for (int i = 0; i < dyn::kLinearStates; ++i) {
    std::printf("\n%-9s", kStateNames[i]);
    for (int k = 0; k < dyn::kLinearStates; ++k) std::printf(" %11.4g", m.a(i, k));
  }
  std::printf("\n%s: B (inputs in rad, throttle 0..1)\n%-9s", label_of(a).c_str(), "");
  for (const char* name : kInputNames) std::printf(" %11s", name);
  for (int i = 0; i < dyn::kLinearStates; ++i) {
    std::printf("\n%-9s", kStateNames[i]);
    for (int k = 0; k < dyn::kLinearInputs; ++k) std::printf(" %11.4g", m.b(i, k));
  }
  std::printf("\n");
}

}  // namespace

std::vector<TrimmedAircraft> trimmed_aircraft(const fs::path& input,
                                              const ConditionOptions& condition) {
  // a data file: its specification at the options' condition
  if (is_data_file(input)) {
    const config::AircraftFile file = config::load_aircraft_file(input);
    const config::Specification* spec = nullptr;
    if (condition.type) {
      spec = config::find_specification(file.specifications, *condition.type);
      if (spec == nullptr) {
        throw UsageError(input.string() + ": --type " + std::to_string(*condition.type) +
                         ": the file holds no specification of that type (it holds " +
                         types_of(file.specifications) + ")");
      }
    } else if (file.specifications.size() == 1) {
      spec = &file.specifications[0];
    } else {
      throw UsageError(input.string() + ": the file holds " +
                       (file.specifications.empty()
                            ? "no specification"
                            : "specifications of types " + types_of(file.specifications) +
                                  ": choose one with --type"));
    }
    // the condition of the file's first flight record that flies it, as the loader pairs them
    double airspeed_mps = kDefaultAirspeedMps, altitude_m = kDefaultAltitudeM, heading_rad = 0;
    std::string origin;
    const int type = spec->spec.type;
    for (const config::FlightRecord& flight : config::resolve_types({file}).flights) {
      if (flight.initial.type != type) continue;
      airspeed_mps = flight.initial.velocity_body_mps.norm();
      altitude_m = -flight.initial.position_ned_m[2];
      heading_rad = flight.initial.heading_rad;
      if (!condition.airspeed_mps || !condition.altitude_m) {
        origin = " at its flight record's condition (line " +
                 std::to_string(flight.id_location.line) +
                 "; --airspeed and --altitude choose another)";
      }
      break;
    }
    return {trimmed(input, *spec, std::nullopt, condition.airspeed_mps.value_or(airspeed_mps),
                    condition.altitude_m.value_or(altitude_m), heading_rad,
                    condition.flight_path_deg / kDegPerRad, origin)};
  }

  // an exercise: each piloted aircraft (of the type asked for) where it starts
  return piloted_aircraft(config::load_exercise(input), condition);
}

std::vector<TrimmedAircraft> piloted_aircraft(const config::Exercise& exercise,
                                              const ConditionOptions& condition) {
  const double flight_path_rad = condition.flight_path_deg / kDegPerRad;
  std::vector<TrimmedAircraft> out;
  for (const config::AircraftSetup& setup : exercise.aircraft) {
    const dyn::InitialState& s = setup.initial;
    if (s.status != dyn::FlightStatus::piloted) continue;
    if (condition.type && s.type != *condition.type) continue;
    out.push_back(trimmed(exercise.path, *exercise.find_specification(s.type), s.id,
                          condition.airspeed_mps.value_or(s.velocity_body_mps.norm()),
                          condition.altitude_m.value_or(-s.position_ned_m[2]), s.heading_rad,
                          flight_path_rad));
  }
  if (out.empty()) {
    throw UsageError(exercise.path.string() + ": no piloted aircraft" +
                     (condition.type ? " of type " + std::to_string(*condition.type) : "") +
                     " to trim (status 0)");
  }
  return out;
}

Json trim_report(const std::vector<TrimmedAircraft>& aircraft) {
  Json all = Json::array();
  for (const TrimmedAircraft& a : aircraft) all.push_back(aircraft_json(a));
  return Json{{"aircraft", all}};
}

Json modes_report(const std::vector<TrimmedAircraft>& aircraft,
                  const std::vector<dyn::ModeAnalysis>& analyses, bool matrices) {
  Json all = Json::array();
  for (std::size_t i = 0; i < aircraft.size(); ++i) {
    Json j = aircraft_json(aircraft[i]);
    const dyn::ModeAnalysis& m = analyses[i];
    j["linearisation"] = {{"step_change", m.step_change},
                          {"coupling", m.coupling},
                          {"sets_split", m.coupling < kNegligibleCoupling}};
    Json modes_json = Json::array();
    for (const dyn::Mode& mode : m.modes) modes_json.push_back(mode_json(mode));
    j["modes"] = modes_json;
    if (matrices) {
      j["states"] = kStateNames;
      j["inputs"] = kInputNames;
      j["a"] = matrix_json(m.model.a);
      j["b"] = matrix_json(m.model.b);
    }
    all.push_back(j);
  }
  return Json{{"aircraft", all}};
}

int trim(const TrimOptions& options) {
  const std::vector<TrimmedAircraft> aircraft = trimmed_aircraft(options.input, options.condition);
  if (options.json) {
    std::printf("%s\n", trim_report(aircraft).dump(2).c_str());
    return 0;
  }
  Table table(aircraft.size());
  name_rows(table, aircraft);
  trim_rows(table, aircraft);
  std::printf(
      "margins: to the model's alpha range, the elevator's deflection limit, full "
      "throttle and the thrust at full throttle\n");
  return 0;
}

int modes(const ModesOptions& options) {
  // every aircraft of every file, trimmed and analysed
  std::vector<TrimmedAircraft> aircraft;
  for (const fs::path& input : options.inputs) {
    for (TrimmedAircraft& a : trimmed_aircraft(input, options.condition)) {
      aircraft.push_back(std::move(a));
    }
  }
  std::vector<dyn::ModeAnalysis> analyses;
  for (const TrimmedAircraft& a : aircraft) {
    analyses.push_back(dyn::analyse_modes(a.airframe, a.trim));
  }

  if (options.json) {
    std::printf("%s\n", modes_report(aircraft, analyses, options.matrices).dump(2).c_str());
    return 0;
  }

  // the trims, then each mode's figures, one column per aircraft
  Table table(aircraft.size());
  name_rows(table, aircraft);
  trim_rows(table, aircraft);
  const auto per_aircraft = [&](auto f) {
    std::vector<std::string> out;
    for (const dyn::ModeAnalysis& m : analyses) out.push_back(f(m));
    return out;
  };
  table.row("step change (h vs h/2)", per_aircraft([](const dyn::ModeAnalysis& m) {
              return format_number("%.1e", m.step_change);
            }));
  table.row("lon/lat coupling", per_aircraft([](const dyn::ModeAnalysis& m) {
              return format_number("%.1e", m.coupling) +
                     (m.coupling < kNegligibleCoupling ? " (split)" : " (coupled)");
            }));
  for (const char* name : dyn::kModeNames) {
    const auto figure = [&](auto f) {
      return per_aircraft([&](const dyn::ModeAnalysis& m) -> std::string {
        for (const dyn::Mode& mode : m.modes) {
          if (mode.name == name) return f(mode);
        }
        return "(none)";
      });
    };
    std::printf("\n");
    table.row(std::string(name) + ": eigenvalue 1/s",
              figure([](const dyn::Mode& m) { return eigenvalue_text(m.eigenvalue); }));
    table.row("  omega_n rad/s", figure([](const dyn::Mode& m) {
                return format_figure("%.4g", m.figures.omega_n_radps);
              }));
    table.row("  zeta",
              figure([](const dyn::Mode& m) { return format_figure("%.4g", m.figures.zeta); }));
    table.row("  period s",
              figure([](const dyn::Mode& m) { return format_figure("%.4g", m.figures.period_s); }));
    table.row("  time constant s", figure([](const dyn::Mode& m) {
                return format_figure("%.4g", m.figures.time_constant_s);
              }));
    table.row("  time to half s", figure([](const dyn::Mode& m) {
                return format_figure("%.4g", m.figures.time_to_half_s);
              }));
    table.row("  time to double s", figure([](const dyn::Mode& m) {
                return format_figure("%.4g", m.figures.time_to_double_s);
              }));
  }
  std::printf(
      "\nstep change: largest relative change of an eigenvalue when the difference step is "
      "halved;\ncoupling: when the longitudinal (u w q theta altitude rpm) and lateral (v p r phi "
      "psi) sets are solved apart\n");
  if (options.matrices) {
    for (std::size_t i = 0; i < aircraft.size(); ++i)
      print_matrices(aircraft[i], analyses[i].model);
  }
  return 0;
}

}  // namespace disnode::node
