// disnode.load, trim, modes, fly and Fleet: the exercise and aircraft files, the workbench and
// the offline flight of the program (node/tools/fly.hpp, node/tools/workbench.hpp,
// node/live/local_flight.hpp).

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cassert>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "config/exercise.hpp"
#include "dynamics/fleet.hpp"
#include "node/live/local_flight.hpp"
#include "node/live/test_input.hpp"
#include "node/tools/fly.hpp"
#include "node/tools/workbench.hpp"
#include "python/bindings.hpp"

namespace disnode::python {
namespace {

namespace py = pybind11;
namespace fs = std::filesystem;
using py::literals::operator""_a;

// a JSON value of the workbench as Python objects: dict, list, str, int, float, bool, None
py::object to_python(const nlohmann::ordered_json& j) {
  using Type = nlohmann::ordered_json::value_t;
  switch (j.type()) {
    case Type::null:
      return py::none();
    case Type::boolean:
      return py::bool_(j.get<bool>());
    case Type::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Type::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Type::number_float:
      return py::float_(j.get<double>());
    case Type::string:
      return py::str(j.get<std::string>());
    case Type::array: {
      py::list list;
      for (const auto& item : j) list.append(to_python(item));
      return list;
    }
    case Type::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return dict;
    }
    default:  // binary and discarded values: the workbench writes neither
      assert(false);
      return py::none();
  }
}

// a control's value, checked as a controls file's cell is (config/controls.hpp)
double control(const char* name, double value) {
  const bool throttle = std::string_view(name) == "throttle";
  check_argument(name, value, throttle ? config::within(0, 1) : config::within(-1, 1), "");
  return value;
}

// the orientation method an argument names
dyn::OrientationMethod orientation_method(const std::string& name) {
  if (name == "quaternion") return dyn::OrientationMethod::quaternion;
  if (name == "euler") return dyn::OrientationMethod::euler;
  throw InputError("orientation: expected quaternion or euler, got " + config::in_quotes(name));
}

// the flight condition of trim() and modes(), checked as the command line checks it
node::ConditionOptions condition(std::optional<int> type, std::optional<double> airspeed_mps,
                                 std::optional<double> altitude_m, double flight_path_deg) {
  if (airspeed_mps) check_argument("airspeed", *airspeed_mps, node::kAirspeedRangeMps, "m/s");
  if (altitude_m) check_argument("altitude", *altitude_m, node::kAltitudeRangeM, "m");
  check_argument("flight_path_deg", flight_path_deg, node::kFlightPathRangeDeg, "deg");
  return {.type = type,
          .airspeed_mps = airspeed_mps,
          .altitude_m = altitude_m,
          .flight_path_deg = flight_path_deg};
}

// `disnode fly`'s CSV as arrays: the rows of the same OfflineFlight, column by column
py::dict fly(const fs::path& input, double duration_s, double rate_hz,
             const std::optional<fs::path>& controls, const std::string& orientation,
             bool renormalise, const std::vector<std::string>& inputs) {
  check_argument("duration", duration_s, node::kDurationRangeS, "s");
  check_argument("rate", rate_hz, node::kFlyRateRangeHz, "Hz");
  node::FlyOptions options;
  options.input = input;
  options.duration_s = duration_s;
  options.rate_hz = rate_hz;
  options.controls = controls;
  options.orientation = orientation_method(orientation);
  options.renormalise = renormalise;
  for (const std::string& spec : inputs)
    options.test_inputs.push_back(node::parse_test_input(spec));
  node::OfflineFlight flight(options);

  // what the arrays will take, checked before any is made
  const std::size_t columns_count = 2 + node::kStateColumns.size();
  const double result_bytes =
      static_cast<double>(flight.rows()) * static_cast<double>(columns_count) * sizeof(double);
  if (result_bytes > static_cast<double>(kMaxResultBytes)) {
    throw InputError("duration " + config::format_number(duration_s) + " s at rate " +
                     config::format_number(rate_hz) +
                     " Hz: " + result_too_large(flight.rows(), columns_count, result_bytes) +
                     ": fly a shorter duration or at a lower rate, or write the CSV with "
                     "`disnode fly`");
  }

  // one array per column, one element per row
  const auto rows = static_cast<py::ssize_t>(flight.rows());
  py::array_t<double> t(rows);
  py::array_t<std::int64_t> id(rows);
  std::vector<py::array_t<double>> columns;
  std::vector<double*> column_data;
  for (std::size_t c = 0; c < node::kStateColumns.size(); ++c) {
    columns.emplace_back(rows);
    column_data.push_back(columns.back().mutable_data());
  }
  double* const t_data = t.mutable_data();
  std::int64_t* const id_data = id.mutable_data();

  // the flight, without the interpreter's lock: the rows go straight into the arrays
  std::vector<std::string> frozen;
  {
    py::gil_scoped_release unlocked;
    py::ssize_t k = 0;
    frozen = flight.run([&](double t_s, const dyn::Snapshot& s) {
      assert(k < rows);
      t_data[k] = t_s;
      id_data[k] = s.id;
      for (std::size_t c = 0; c < node::kStateColumns.size(); ++c) {
        column_data[c][k] = node::kStateColumns[c].value(s);
      }
      ++k;
    });
    assert(k == rows);
  }
  for (const std::string& line : frozen) {
    if (PyErr_WarnEx(PyExc_RuntimeWarning, line.c_str(), 1) != 0) throw py::error_already_set();
  }

  py::dict out;
  out["t"] = t;
  out["id"] = id;
  for (std::size_t c = 0; c < node::kStateColumns.size(); ++c) {
    out[py::str(std::string(node::kStateColumns[c].name))] = columns[c];
  }
  return out;
}

// The aircraft of an exercise in a fleet, stepped by the caller: node::LocalFlight, which holds
// pointers into the exercise it keeps.
class Fleet {
 public:
  Fleet(std::shared_ptr<const config::Exercise> exercise, dyn::OrientationMethod method,
        const std::optional<fs::path>& controls, bool renormalise)
      : exercise_(std::move(exercise)),
        flight_(*exercise_, method, controls, {.renormalise_quaternion = renormalise}) {}

  std::size_t size() const { return flight_.fleet().size(); }
  node::LocalFlight& flight() { return flight_; }
  const node::LocalFlight& flight() const { return flight_; }
  const std::shared_ptr<const config::Exercise>& exercise() const { return exercise_; }

  // the index i, or IndexError
  std::size_t index(std::size_t i) const {
    if (i >= size()) {
      throw py::index_error("aircraft index " + std::to_string(i) + ": the fleet has " +
                            std::to_string(size()) + " aircraft");
    }
    return i;
  }

 private:
  std::shared_ptr<const config::Exercise> exercise_;
  node::LocalFlight flight_;
};

// the name of a flight status or touchdown, as the Python side sees it
const char* status_name(dyn::FlightStatus status) {
  switch (status) {
    case dyn::FlightStatus::piloted:
      return "piloted";
    case dyn::FlightStatus::level_turn:
      return "level_turn";
    case dyn::FlightStatus::g_turn:
      return "g_turn";
  }
  return "";
}
const char* touchdown_name(dyn::Touchdown touchdown) {
  switch (touchdown) {
    case dyn::Touchdown::none:
      return "none";
    case dyn::Touchdown::landed:
      return "landed";
    case dyn::Touchdown::crashed:
      return "crashed";
  }
  return "";
}

void add_files(py::module_& m) {
  py::class_<config::GeodeticOrigin>(m, "GeodeticOrigin",
                                     "Where the exercise's NED frame has its origin, WGS-84.")
      .def_readonly("latitude_deg", &config::GeodeticOrigin::latitude_deg)
      .def_readonly("longitude_deg", &config::GeodeticOrigin::longitude_deg)
      .def_readonly("altitude_m", &config::GeodeticOrigin::altitude_m);

  py::class_<config::Specification>(m, "Specification",
                                    "One aircraft specification of a data file.")
      .def_readonly("name", &config::Specification::name)
      .def_property_readonly("type", [](const config::Specification& s) { return s.spec.type; })
      .def_property_readonly("entity_type",
                             [](const config::Specification& s) { return s.entity_type; })
      .def_property_readonly("mass_kg",
                             [](const config::Specification& s) { return s.spec.mass_kg; })
      .def_property_readonly("span_m", [](const config::Specification& s) { return s.spec.span_m; })
      .def_property_readonly("area_m2",
                             [](const config::Specification& s) { return s.spec.area_m2; })
      .def("__repr__", [](const config::Specification& s) {
        return "<disnode.Specification " + s.name + " type " + std::to_string(s.spec.type) + ">";
      });

  py::class_<config::AircraftSetup>(m, "AircraftSetup",
                                    "How one aircraft of an exercise starts (SI, NED, radians).")
      .def_property_readonly("id", [](const config::AircraftSetup& a) { return a.initial.id; })
      .def_property_readonly("type", [](const config::AircraftSetup& a) { return a.initial.type; })
      .def_property_readonly(
          "status", [](const config::AircraftSetup& a) { return status_name(a.initial.status); },
          "piloted, level_turn or g_turn")
      .def_property_readonly("position_ned_m",
                             [](const config::AircraftSetup& a) {
                               return read_only_array(a.initial.position_ned_m.data(), 3);
                             })
      .def_property_readonly("velocity_body_mps",
                             [](const config::AircraftSetup& a) {
                               return read_only_array(a.initial.velocity_body_mps.data(), 3);
                             })
      .def_property_readonly("heading_rad",
                             [](const config::AircraftSetup& a) { return a.initial.heading_rad; })
      .def_readonly("marking", &config::AircraftSetup::marking)
      .def_readonly("entity_type", &config::AircraftSetup::entity_type)
      .def_readonly("force_id", &config::AircraftSetup::force_id)
      .def_property_readonly("controls_path", [](const config::AircraftSetup& a) {
        return a.controls_path.empty() ? std::optional<fs::path>() : a.controls_path;
      });

  py::class_<config::Exercise, std::shared_ptr<config::Exercise>>(
      m, "Exercise", "A loaded exercise (.toml) or aircraft data file (.dat): disnode.load(path).")
      .def_readonly("path", &config::Exercise::path)
      .def_readonly("origin", &config::Exercise::origin)
      .def_readonly("specifications", &config::Exercise::specifications)
      .def_readonly("aircraft", &config::Exercise::aircraft)
      .def_readonly("warnings", &config::Exercise::warnings)
      .def_property_readonly("exercise_id",
                             [](const config::Exercise& e) { return e.network.exercise_id; })
      .def_property_readonly("site", [](const config::Exercise& e) { return e.network.site; })
      .def_property_readonly("application",
                             [](const config::Exercise& e) { return e.network.application; })
      .def_property_readonly("dis_version",
                             [](const config::Exercise& e) { return e.network.dis_version; })
      .def("__repr__", [](const config::Exercise& e) {
        return "<disnode.Exercise " + e.path.string() + ": " + std::to_string(e.aircraft.size()) +
               " aircraft>";
      });

  m.def(
      "load",
      [](const fs::path& path) {
        return std::make_shared<config::Exercise>(config::load_exercise(path));
      },
      "path"_a,
      "Loads an exercise file (.toml) or an aircraft data file (.dat); raises InputError naming "
      "the file and line, as `disnode` does. Warnings are in .warnings.");
}

void add_workbench(py::module_& m) {
  m.def(
      "trim",
      [](const fs::path& input, std::optional<int> type, std::optional<double> airspeed,
         std::optional<double> altitude, double flight_path_deg) {
        const node::ConditionOptions c = condition(type, airspeed, altitude, flight_path_deg);
        return to_python(node::trim_report(node::trimmed_aircraft(input, c))["aircraft"]);
      },
      "path"_a, py::kw_only(), "type"_a = py::none(), "airspeed"_a = py::none(),
      "altitude"_a = py::none(), "flight_path_deg"_a = 0.0,
      "`disnode trim --json`'s aircraft as a list of dicts: each piloted aircraft of an "
      "exercise, or a data file's specification (type= where it holds several), trimmed for "
      "steady straight flight at airspeed (m/s), altitude (m) and flight_path_deg; raises "
      "InputError where no trim exists, naming the limit.");

  m.def(
      "modes",
      [](const fs::path& input, std::optional<int> type, std::optional<double> airspeed,
         std::optional<double> altitude) {
        const std::vector<node::TrimmedAircraft> aircraft =
            node::trimmed_aircraft(input, condition(type, airspeed, altitude, 0));
        std::vector<dyn::ModeAnalysis> analyses;
        for (const node::TrimmedAircraft& a : aircraft) {
          analyses.push_back(dyn::analyse_modes(a.airframe, a.trim));
        }
        // the report, with A and B as arrays and each eigenvalue a complex number
        py::list out = to_python(node::modes_report(aircraft, analyses, true)["aircraft"]);
        for (std::size_t i = 0; i < aircraft.size(); ++i) {
          py::dict entry = out[i];
          entry["a"] = py::cast(Eigen::MatrixXd(analyses[i].model.a));
          entry["b"] = py::cast(Eigen::MatrixXd(analyses[i].model.b));
          py::list modes = entry["modes"];
          for (std::size_t k = 0; k < analyses[i].modes.size(); ++k) {
            py::dict mode = modes[k];
            mode["eigenvalue"] = py::cast(analyses[i].modes[k].eigenvalue);
          }
        }
        return out;
      },
      "path"_a, py::kw_only(), "type"_a = py::none(), "airspeed"_a = py::none(),
      "altitude"_a = py::none(),
      "`disnode modes --json --matrices`'s aircraft as a list of dicts: the trim, the full "
      "model linearised about it (a, b: NumPy arrays over the states and inputs named in "
      "'states' and 'inputs') and its named modes (eigenvalue a complex, 1/s).");
}

void add_fly(py::module_& m) {
  m.def("fly", &fly, "path"_a, "duration"_a = 60.0, "rate"_a = 60.0, py::kw_only(),
        "controls"_a = py::none(), "orientation"_a = "quaternion",
        "renormalise"_a.none(false) = false, "inputs"_a = std::vector<std::string>{},
        "Flies an exercise or aircraft file offline as `disnode fly` does (the same code) and "
        "returns a dict from each column name of its CSV (t, id, x_n ... throttle) to a NumPy "
        "array, one element per aircraft per frame in the CSV's row order. duration in s, rate "
        "in Hz; controls: a controls CSV for every piloted aircraft; orientation: quaternion or "
        "euler; inputs: test inputs as --input takes them (doublet:elevator:0.1:1:1). What the "
        "program reports on stderr goes to stderr; an aircraft frozen is a RuntimeWarning.");
}

void add_fleet(py::module_& m) {
  py::class_<dyn::Controls> controls_class(
      m, "Controls",
      "Pilot inputs: elevator, aileron, rudder -1..1 (stick), throttle 0..1; a value outside "
      "is an InputError, as in a controls file.");
  controls_class.def(py::init([](double elevator, double aileron, double rudder, double throttle) {
                       return dyn::Controls{control("elevator", elevator),
                                            control("aileron", aileron), control("rudder", rudder),
                                            control("throttle", throttle)};
                     }),
                     "elevator"_a = 0.0, "aileron"_a = 0.0, "rudder"_a = 0.0, "throttle"_a = 0.0);
  for (auto [name, member] :
       {std::pair{"elevator", &dyn::Controls::elevator},
        std::pair{"aileron", &dyn::Controls::aileron}, std::pair{"rudder", &dyn::Controls::rudder},
        std::pair{"throttle", &dyn::Controls::throttle}}) {
    controls_class.def_property(
        name, [member = member](const dyn::Controls& c) { return c.*member; },
        [name = name, member = member](dyn::Controls& c, double value) {
          c.*member = control(name, value);
        });
  }
  controls_class.def("__repr__", [](const dyn::Controls& c) {
    return "Controls(elevator=" + config::format_number(c.elevator) +
           ", aileron=" + config::format_number(c.aileron) +
           ", rudder=" + config::format_number(c.rudder) +
           ", throttle=" + config::format_number(c.throttle) + ")";
  });

  py::class_<dyn::Snapshot>(m, "Snapshot",
                            "What one aircraft is doing: the CSV's columns and more (SI, the "
                            "exercise's NED frame, radians; attitude the body-to-NED quaternion "
                            "q0..q3).")
      .def_readonly("id", &dyn::Snapshot::id)
      .def_readonly("position_ned_m", &dyn::Snapshot::position_ned_m)
      .def_readonly("velocity_body_mps", &dyn::Snapshot::velocity_body_mps)
      .def_readonly("body_rates_rps", &dyn::Snapshot::body_rates_rps)
      .def_readonly("attitude", &dyn::Snapshot::attitude)
      .def_property_readonly("psi_rad", [](const dyn::Snapshot& s) { return s.euler.psi_rad; })
      .def_property_readonly("theta_rad", [](const dyn::Snapshot& s) { return s.euler.theta_rad; })
      .def_property_readonly("phi_rad", [](const dyn::Snapshot& s) { return s.euler.phi_rad; })
      .def_readonly("alpha_rad", &dyn::Snapshot::alpha_rad)
      .def_readonly("beta_rad", &dyn::Snapshot::beta_rad)
      .def_readonly("airspeed_mps", &dyn::Snapshot::airspeed_mps)
      .def_readonly("rpm", &dyn::Snapshot::rpm)
      .def_readonly("thrust_n", &dyn::Snapshot::thrust_n)
      .def_readonly("elevator_rad", &dyn::Snapshot::elevator_rad)
      .def_readonly("aileron_rad", &dyn::Snapshot::aileron_rad)
      .def_readonly("rudder_rad", &dyn::Snapshot::rudder_rad)
      .def_readonly("throttle", &dyn::Snapshot::throttle)
      .def_readonly("velocity_ned_mps", &dyn::Snapshot::velocity_ned_mps)
      .def_readonly("acceleration_ned_mps2", &dyn::Snapshot::acceleration_ned_mps2)
      .def_readonly("frozen", &dyn::Snapshot::frozen)
      .def_property_readonly(
          "touchdown", [](const dyn::Snapshot& s) { return touchdown_name(s.touchdown); },
          "none, landed or crashed")
      .def(
          "columns",
          [](const dyn::Snapshot& s) {
            py::dict row;
            row["id"] = s.id;
            for (const node::StateColumn& column : node::kStateColumns) {
              row[py::str(std::string(column.name))] = column.value(s);
            }
            return row;
          },
          "The CSV's columns after t, as a dict.");

  py::class_<Fleet>(m, "Fleet",
                    "The aircraft of an exercise, flown frame by frame: piloted ones trimmed at "
                    "the start and flying their controls schedule when apply_controls is called, "
                    "autonomous ones their script.")
      .def(py::init([](const fs::path& path, const std::string& orientation,
                       const std::optional<fs::path>& controls, bool renormalise) {
             return Fleet(std::make_shared<config::Exercise>(config::load_exercise(path)),
                          orientation_method(orientation), controls, renormalise);
           }),
           "path"_a, py::kw_only(), "orientation"_a = "quaternion", "controls"_a = py::none(),
           "renormalise"_a.none(false) = false)
      .def(py::init([](std::shared_ptr<config::Exercise> exercise, const std::string& orientation,
                       const std::optional<fs::path>& controls, bool renormalise) {
             return Fleet(std::move(exercise), orientation_method(orientation), controls,
                          renormalise);
           }),
           "exercise"_a.none(false), py::kw_only(), "orientation"_a = "quaternion",
           "controls"_a = py::none(), "renormalise"_a.none(false) = false)
      // lambdas of references, not member pointers: pybind11 passes None as a null `this`
      .def("__len__", [](const Fleet& f) { return f.size(); })
      .def_property_readonly("exercise", [](const Fleet& f) { return f.exercise(); })
      .def_property_readonly(
          "time_s", [](const Fleet& f) { return f.flight().fleet().time_s(); },
          "Simulated time since the fleet was made, s.")
      .def(
          "advance",
          [](Fleet& f, double dt_s) {
            check_argument("dt_s", dt_s, config::Range{.low = 0, .high = 1e3, .low_open = true},
                           "s");
            f.flight().fleet().advance(dt_s);
          },
          "dt_s"_a, "Advances every aircraft by one frame of dt_s seconds.")
      .def(
          "apply_controls", [](Fleet& f, double t_s) { f.flight().apply_controls(t_s); }, "t_s"_a,
          "Sets each piloted aircraft's controls to its schedule's at t_s (as `disnode fly` "
          "does before each frame); one without a schedule keeps its controls.")
      .def(
          "snapshot",
          [](const Fleet& f, std::size_t i) { return f.flight().fleet().snapshot(f.index(i)); },
          "i"_a, "Aircraft i (in the exercise's order) now.")
      .def(
          "controls",
          [](const Fleet& f, std::size_t i) { return f.flight().fleet().controls(f.index(i)); },
          "i"_a, "The controls aircraft i flies with.")
      .def(
          "trim_controls",
          [](const Fleet& f, std::size_t i) { return f.flight().trim_controls(f.index(i)); }, "i"_a,
          "The controls aircraft i was trimmed with.")
      .def(
          "set_controls",
          [](Fleet& f, std::size_t i, const dyn::Controls& c) {
            f.flight().fleet().set_controls(f.index(i), c);
          },
          "i"_a, "controls"_a, "Sets aircraft i's controls.")
      .def(
          "freeze_reason",
          [](const Fleet& f, std::size_t i) -> std::optional<std::string> {
            const char* reason = f.flight().fleet().freeze_reason(f.index(i));
            return reason ? std::optional<std::string>(reason) : std::nullopt;
          },
          "i"_a, "Why aircraft i was frozen, or None while it flies.");
}

}  // namespace

void add_flight(py::module_& m) {
  add_files(m);
  add_workbench(m);
  add_fly(m);
  add_fleet(m);
}

}  // namespace disnode::python
