#include "node/tools/plot.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dynamics/error.hpp"
#include "dynamics/linear_model.hpp"
#include "node/io/child_process.hpp"
#include "node/io/csv_writer.hpp"
#include "node/io/usage_error.hpp"
#include "node/tools/plot_run.py.hpp"  // generated from node/plot_run.py
#include "node/tools/workbench.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::node {
namespace {

namespace fs = std::filesystem;

// the columns of a run that the linear overlay reads, by aircraft id
constexpr const char* kColumns[] = {"t",        "id",      "alpha",  "vt",
                                    "elevator", "aileron", "rudder", "throttle"};
struct Run {
  std::map<int, std::vector<std::array<double, std::size(kColumns)>>> rows;
};

// reads a run's CSV: the header must hold kColumns; every cell a number, every id an entity
// number
Run read_run(const fs::path& path) {
  const std::string text = config::read_text_file(path);
  config::LineReader lines(text);
  const std::optional<config::Line> header = lines.next();
  if (!header) throw config::ParseError({path, 0}, "expected the CSV of disnode fly, got nothing");

  // where each column is
  const std::vector<std::string_view> names = config::split_at(header->text, ',');
  std::array<std::size_t, std::size(kColumns)> index{};
  for (std::size_t k = 0; k < std::size(kColumns); ++k) {
    const auto at = std::find(names.begin(), names.end(), kColumns[k]);
    if (at == names.end()) {
      throw config::ParseError(
          {path, header->number},
          std::string("expected the header of disnode fly: no column '") + kColumns[k] + "'");
    }
    index[k] = static_cast<std::size_t>(at - names.begin());
  }

  // the rows
  Run run;
  while (const std::optional<config::Line> line = lines.next()) {
    const std::vector<std::string_view> cells = config::split_at(line->text, ',');
    if (cells.size() != names.size()) {
      throw config::ParseError({path, line->number}, "expected " + std::to_string(names.size()) +
                                                         " cells, got " +
                                                         std::to_string(cells.size()));
    }
    const config::SourceLocation where{path, line->number};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      config::expect_number(cells[c], {}, where, names[c]);
    }
    std::array<double, std::size(kColumns)> row{};
    for (std::size_t k = 0; k < std::size(kColumns); ++k) {
      row[k] = k == 1 ? static_cast<double>(config::expect_integer(
                            cells[index[k]], pdu::kMinIdNumber, pdu::kMaxIdNumber, where, "id"))
                      : config::expect_number(cells[index[k]], {}, where, kColumns[k]);
    }
    run.rows[static_cast<int>(row[1])].push_back(row);
  }
  return run;
}

// the linear model's response to the controls of one aircraft's rows, as columns of the run
void write_linear(const TrimmedAircraft& a,
                  const std::vector<std::array<double, std::size(kColumns)>>& rows,
                  const fs::path& run_path, const fs::path& out) {
  // the run must start from this trim
  const dyn::Trim& trim = a.trim;
  const double alpha0 = rows[0][2], vt0 = rows[0][3];
  if (std::abs(alpha0 - trim.alpha_rad) > 1e-6 || std::abs(vt0 - a.airspeed_mps) > 1e-6) {
    throw UsageError(run_path.string() + ": aircraft " + std::to_string(*a.id) +
                     " did not start from the trim of " + a.file.string() + " (alpha " +
                     config::format_number(alpha0) + " rad, not " +
                     config::format_number(trim.alpha_rad) + "): was the run flown from it?");
  }
  if (rows.size() < 2) return;

  // the controls of each frame, held over it, as deviations from the trim
  std::vector<dyn::InputVector> du;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const auto& r = rows[k];
    du.push_back({r[4] - trim.elevator_rad, r[5], r[6], r[7] - trim.controls.throttle});
  }
  const double dt_s = rows[1][0] - rows[0][0];
  const dyn::LinearModel model = dyn::linearise(a.airframe, trim);
  const std::vector<dyn::StateVector> x = dyn::simulate(model, du, dt_s);

  // the run's variables, to first order in the deviations
  const double u0 = trim.state.velocity_body_mps[0], w0 = trim.state.velocity_body_mps[2];
  CsvWriter csv(out, "t,alpha,beta,p,q,r,psi,theta,phi,altitude,vt");
  for (std::size_t k = 0; k < x.size(); ++k) {
    const dyn::StateVector& d = x[k];
    csv.field(rows[k][0]);
    csv.field(trim.alpha_rad + (u0 * d[dyn::kLw] - w0 * d[dyn::kLu]) / (u0 * u0 + w0 * w0));
    csv.field(d[dyn::kLv] / u0);
    csv.field(d[dyn::kLp]);
    csv.field(d[dyn::kLq]);
    csv.field(d[dyn::kLr]);
    csv.field(trim.state.euler.psi_rad + d[dyn::kLpsi]);
    csv.field(trim.pitch_rad + d[dyn::kLtheta]);
    csv.field(d[dyn::kLphi]);
    csv.field(a.altitude_m + d[dyn::kLaltitude]);
    csv.field(a.airspeed_mps + (u0 * d[dyn::kLu] + w0 * d[dyn::kLw]) / a.airspeed_mps);
    csv.end_row();
  }
  csv.flush();
}

// what the plot says of each aircraft of the run that the exercise flies: its marking, type,
// whether it is scripted, and the file; a UsageError for an aircraft the exercise does not have
nlohmann::json about_aircraft(const Run& run, const config::Exercise& exercise,
                              const fs::path& run_path) {
  nlohmann::json about = nlohmann::json::object();
  for (const auto& [id, rows] : run.rows) {
    const auto a = std::find_if(exercise.aircraft.begin(), exercise.aircraft.end(),
                                [id = id](const auto& x) { return x.initial.id == id; });
    if (a == exercise.aircraft.end()) {
      throw UsageError("--exercise " + exercise.path.string() + " has no aircraft " +
                       std::to_string(id) + ", which " + run_path.string() +
                       " flies: was the run flown from it?");
    }
    const config::Specification* spec = exercise.find_specification(a->initial.type);
    about[std::to_string(id)] = {
        {"marking", a->marking},
        {"type", spec ? spec->name : "type " + std::to_string(a->initial.type)},
        {"scripted", a->initial.status != dyn::FlightStatus::piloted},
        {"exercise", exercise.path.string()}};
  }
  return about;
}

}  // namespace

int plot(const PlotOptions& options) {
  // the run, checked here so that bad input is named with its line
  if (options.width < kMinPlotWidth || options.height < kMinPlotHeight) {
    throw UsageError("--size " + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + ": expected at least " +
                     std::to_string(kMinPlotWidth) + "x" + std::to_string(kMinPlotHeight) +
                     " pixels for a plot");
  }
  const Run run = read_run(options.run);
  if (run.rows.empty()) throw UsageError(options.run.string() + ": the run has no rows");
  if (options.id && run.rows.count(*options.id) == 0) {
    throw UsageError("--id " + std::to_string(*options.id) + ": " + options.run.string() +
                     " has no rows of that aircraft");
  }
  if (!options.id && run.rows.size() > kMaxPlottedAircraft) {
    throw UsageError(options.run.string() + " holds " + std::to_string(run.rows.size()) +
                     " aircraft, more than the " + std::to_string(kMaxPlottedAircraft) +
                     " plot draws at once: choose one with --id N");
  }
  if (options.linear && !options.exercise) {
    throw UsageError("--linear needs --exercise FILE, the exercise or aircraft file that " +
                     options.run.string() + " was flown from");
  }
  std::error_code error;
  fs::create_directories(options.out, error);
  if (error || !fs::is_directory(options.out)) {
    throw UsageError("--out " + options.out.string() + ": cannot make the directory");
  }

  std::vector<std::string> args{
      options.run.string(), "--out", options.out.string(), "--size",
      std::to_string(options.width) + "x" + std::to_string(options.height)};
  if (options.id) args.insert(args.end(), {"--id", std::to_string(*options.id)});

  // who each aircraft is, from the exercise it was flown from
  std::optional<config::Exercise> exercise;
  if (options.exercise) {
    exercise = config::load_exercise(*options.exercise);
    args.insert(args.end(), {"--about", about_aircraft(run, *exercise, options.run).dump()});
  }

  // the linear model of each piloted aircraft plotted, about the trim it was flown from
  if (options.linear) {
    const bool any_piloted =
        std::any_of(exercise->aircraft.begin(), exercise->aircraft.end(),
                    [](const auto& a) { return a.initial.status == dyn::FlightStatus::piloted; });
    if (!any_piloted) {
      throw UsageError("--linear: " + options.exercise->string() +
                       " flies no piloted aircraft, and only those have a linear model");
    }
    for (const TrimmedAircraft& a : piloted_aircraft(*exercise, {})) {
      const auto rows = run.rows.find(*a.id);
      if (rows == run.rows.end() || (options.id && *a.id != *options.id)) continue;
      const fs::path out = options.out / ("aircraft_" + std::to_string(*a.id) + "_linear.csv");
      write_linear(a, rows->second, options.run, out);
      args.insert(args.end(), {"--linear", std::to_string(*a.id) + "=" + out.string()});
    }
  }
  run_python_script("the plotter", kPlotScript, args);
  return 0;
}

}  // namespace disnode::node
