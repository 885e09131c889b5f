// The aerodynamics workbench: modes of the shipped aircraft named from their eigenvectors and
// against the Lanchester phugoid, `disnode trim` and `modes` as a user runs them (JSON, nulls,
// bad input), `fly --input`, and `disnode plot` writing PNGs of the size asked with curves in
// them, or saying how to install matplotlib.

#include "node/tools/workbench.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "config/aircraft_file.hpp"
#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dynamics/trim.hpp"
#include "dynamics/units.hpp"
#include "node/live/test_input.hpp"
#include "render/image.hpp"
#include "tests/node/command.hpp"

namespace disnode::node {
namespace {

namespace fs = std::filesystem;
using disnode::testing::run_disnode;

using disnode::testing::kConfig;

// each shipped aircraft at a condition it trims at: its data file's reference flight
struct Shipped {
  const char* file;
  double airspeed_mps, altitude_m;
};
constexpr Shipped kShipped[] = {
    {"a4.dat", 150, 1000}, {"navion.dat", 53.6, 457}, {"b747.dat", 205, 6096}};

const dyn::Mode& mode_named(const std::vector<dyn::Mode>& modes, const std::string& name) {
  for (const dyn::Mode& m : modes) {
    if (m.name == name) return m;
  }
  throw std::runtime_error("no mode " + name);
}

TEST(Workbench, EachModeOfEachShippedAircraftIsNamedOnceWhereItsEigenvectorShowsIt) {
  for (const Shipped& s : kShipped) {
    SCOPED_TRACE(s.file);
    const std::vector<TrimmedAircraft> aircraft = trimmed_aircraft(
        kConfig + "/aircraft/" + s.file,
        {.type = std::nullopt, .airspeed_mps = s.airspeed_mps, .altitude_m = s.altitude_m});
    ASSERT_EQ(aircraft.size(), 1u);
    const std::vector<dyn::Mode> modes =
        dyn::analyse_modes(aircraft[0].airframe, aircraft[0].trim).modes;

    // each name once
    std::multiset<std::string> names;
    for (const dyn::Mode& m : modes) names.insert(m.name);
    for (const char* name : dyn::kModeNames) EXPECT_EQ(names.count(name), 1u) << name;
    EXPECT_EQ(modes.size(), std::size(dyn::kModeNames));

    // the eigenvectors (angle-scaled magnitudes) show what the names say
    const auto mag = [&](const char* name, int k) {
      return std::abs(mode_named(modes, name).eigenvector[k]);
    };
    using namespace dyn;
    EXPECT_GT(mag("short period", kLw), 3 * mag("short period", kLu));  // alpha, not speed
    EXPECT_GT(mag("short period", kLq), 3 * mag("short period", kLu));
    EXPECT_GT(mag("phugoid", kLu), 3 * mag("phugoid", kLw));  // speed and pitch, not alpha
    EXPECT_GT(mag("phugoid", kLtheta), 3 * mag("phugoid", kLw));
    EXPECT_GT(mag("altitude", kLaltitude), 0.9);
    EXPECT_GT(mag("engine", kLrpm), 0.9);
    EXPECT_GT(mag("dutch roll", kLv), 0.1);  // sideslip and yaw rate
    EXPECT_GT(mag("dutch roll", kLr), 0.1);
    EXPECT_GT(mag("roll", kLphi), 5 * mag("roll", kLpsi));  // bank, hardly any heading
    EXPECT_GT(mag("spiral", kLpsi), mag("spiral", kLphi));  // heading more than bank
    EXPECT_GT(mag("heading", kLpsi), 0.999);
    for (const char* name : {"short period", "phugoid", "altitude", "engine"}) {
      EXPECT_TRUE(mode_named(modes, name).longitudinal) << name;
    }
    for (const char* name : {"dutch roll", "roll", "spiral", "heading"}) {
      EXPECT_FALSE(mode_named(modes, name).longitudinal) << name;
    }

    // oscillatory modes oscillate; the short period is far faster than the phugoid, whose
    // frequency is near Lanchester's sqrt(2) g / V (which neglects the change of drag and
    // thrust with speed: Nelson's own Navion figure, 0.21 rad/s at 176 ft/s, is 0.81 of it)
    EXPECT_GT(mode_named(modes, "short period").eigenvalue.imag(), 0);
    EXPECT_GT(mode_named(modes, "dutch roll").eigenvalue.imag(), 0);
    const double phugoid = *mode_named(modes, "phugoid").figures.omega_n_radps;
    EXPECT_GT(*mode_named(modes, "short period").figures.omega_n_radps, 5 * phugoid);
    EXPECT_NEAR(phugoid / (std::sqrt(2.0) * dyn::kGravityMps2 / s.airspeed_mps), 1, 0.2);
    EXPECT_GT(std::abs(mode_named(modes, "roll").eigenvalue),
              10 * std::abs(mode_named(modes, "spiral").eigenvalue));
  }
}

TEST(Workbench, TestInputsAreTheirShapes) {
  const TestInput doublet = parse_test_input("doublet:elevator:0.2:1:0.5");
  const TestInput step = parse_test_input("step:throttle:-0.1:2");
  const TestInput pulse = parse_test_input("pulse:rudder:0.3:1.5:1");
  const std::vector<TestInput> all{doublet, step, pulse, parse_test_input("pulse:aileron:1:0:1")};
  const auto at = [&](double t) { return test_input_offset(all, t); };
  EXPECT_EQ(at(0.99).elevator, 0);
  EXPECT_EQ(at(1.2).elevator, 0.2);
  EXPECT_EQ(at(1.7).elevator, -0.2);
  EXPECT_EQ(at(2.0).elevator, 0);
  EXPECT_EQ(at(1.99).throttle, 0);
  EXPECT_EQ(at(100).throttle, -0.1);
  EXPECT_EQ(at(1.4).rudder, 0);
  EXPECT_EQ(at(2.4).rudder, 0.3);
  EXPECT_EQ(at(2.6).rudder, 0);
  EXPECT_EQ(at(0.5).aileron, 1);
  EXPECT_EQ(at(1.0).aileron, 0);
}

// the one line a command printed, its exit status 2, naming what
void expect_bad_input(const std::string& args, const std::string& named) {
  const testing::CommandResult r = run_disnode(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
  EXPECT_EQ(r.output.rfind("error: ", 0), 0u) << args << "\n" << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(named), std::string::npos) << args << "\n" << r.output;
}

TEST(Workbench, BadInputExitsTwoWithOneLineNamingIt) {
  const std::string navion = kConfig + "/aircraft/navion.dat";
  expect_bad_input("trim " + navion + " --airspeed 150", "throttle");  // too fast for a Navion
  expect_bad_input("trim " + navion + " --airspeed 20", "angle of attack");  // too slow
  expect_bad_input("trim " + navion + " --airspeed 50 --flight-path-deg 10", "climb");
  expect_bad_input("modes " + navion + " --type 4", "--type 4");
  expect_bad_input("trim " + kConfig + "/exercises/node_b.toml", "no piloted aircraft");
  expect_bad_input("fly " + navion + " --input doublet:flap:0.1:1:1", "--input doublet:flap");
  expect_bad_input("fly " + navion + " --input step:elevator:2:1", "AMPLITUDE");
  expect_bad_input("fly " + navion + " --input pulse:elevator:0.1:1", "WIDTH_S");
  expect_bad_input("plot " + navion, "navion.dat:");
}

nlohmann::json json_of(const std::string& args) {
  const testing::CommandResult r = run_disnode(args);
  EXPECT_EQ(r.status, 0) << r.output;
  return nlohmann::json::parse(r.output, nullptr, false);
}

TEST(Workbench, ADataFileFliesItsOwnFlightRecordConditionByDefault) {
  constexpr double kConditionTol = 1e-9;
  for (const char* name : {"a4.dat", "navion.dat"}) {
    SCOPED_TRACE(name);
    const std::string path = kConfig + "/aircraft/" + name;
    // the oracle: the file's first flight record as the config library reads and pairs it, and
    // the trim at its condition, straight from the dynamics library
    const config::AircraftCatalog catalog =
        config::resolve_types({config::load_aircraft_file(path)});
    ASSERT_FALSE(catalog.flights.empty());
    const dyn::InitialState& record = catalog.flights[0].initial;
    const double airspeed_mps = record.velocity_body_mps.norm();
    const double altitude_m = -record.position_ned_m[2];
    const config::Specification* spec =
        config::find_specification(catalog.specifications, record.type);
    ASSERT_NE(spec, nullptr);
    std::optional<std::string> refused;  // why it cannot trim there, if it cannot
    try {
      dyn::trim_level_flight(dyn::make_airframe(spec->spec), airspeed_mps, {0, 0, -altitude_m},
                             record.heading_rad, "");
    } catch (const dyn::TrimError& e) {
      refused = std::string(e.what()).substr(2);  // past the empty description's ": "
    }

    for (const char* command : {"trim", "modes"}) {
      SCOPED_TRACE(command);
      const testing::CommandResult r = run_disnode(std::string(command) + " " + path + " --json");
      if (refused) {
        // the same refusal, saying where the condition came from
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find("at its flight record's condition (line "), std::string::npos)
            << r.output;
        EXPECT_NE(r.output.find(*refused), std::string::npos) << *refused << "\n" << r.output;
        continue;
      }
      ASSERT_EQ(r.status, 0) << r.output;
      const nlohmann::json j = nlohmann::json::parse(r.output, nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << r.output;
      const nlohmann::json& a = j["aircraft"][0];
      EXPECT_NEAR(a["airspeed_mps"].get<double>(), airspeed_mps, kConditionTol);
      EXPECT_NEAR(a["altitude_m"].get<double>(), altitude_m, kConditionTol);
      EXPECT_NEAR(a["heading_deg"].get<double>(), record.heading_rad * kDegPerRad, kConditionTol);
      EXPECT_EQ(a["trim"]["flight_path_deg"].get<double>(), 0.0);
    }
  }

  // modes takes --flight-path-deg as trim does, and trims at it
  const nlohmann::json climbing =
      json_of("modes " + kConfig + "/aircraft/a4.dat --airspeed 150 --flight-path-deg 2 --json");
  ASSERT_FALSE(climbing.is_discarded());
  const nlohmann::json& t = climbing["aircraft"][0]["trim"];
  EXPECT_NEAR(t["flight_path_deg"].get<double>(), 2, 1e-12);
  EXPECT_NEAR(t["pitch_deg"].get<double>() - t["alpha_deg"].get<double>(), 2, 1e-9);
}

TEST(Workbench, TrimJsonIsAnEquilibriumWithItsMargins) {
  const nlohmann::json j = json_of("trim " + kConfig +
                                   "/aircraft/navion.dat --airspeed 50 --altitude 500 "
                                   "--flight-path-deg 3 --json");
  const nlohmann::json& t = j["aircraft"][0]["trim"];
  EXPECT_NEAR(t["pitch_deg"].get<double>() - t["alpha_deg"].get<double>(), 3, 1e-12);
  EXPECT_LT(t["residual_mps2"].get<double>(), 1e-9);
  EXPECT_NEAR(t["margins"]["throttle"].get<double>(), 1 - t["throttle"].get<double>(), 1e-12);
  EXPECT_NEAR(t["margins"]["thrust_n"].get<double>(),
              t["limits"]["thrust_n"].get<double>() - t["thrust_n"].get<double>(), 1e-9);
  EXPECT_GT(t["margins"]["thrust_n"].get<double>(), 0);
  EXPECT_EQ(j["aircraft"][0]["airspeed_mps"], 50.0);
}

TEST(Workbench, ModesJsonHasEveryModeWithNullsWhereAFigureDoesNotApply) {
  const nlohmann::json j = json_of("modes " + kConfig + "/exercises/a4_solo.toml " + kConfig +
                                   "/aircraft/b747.dat --airspeed 200 --json --matrices");
  ASSERT_EQ(j["aircraft"].size(), 2u);
  for (const nlohmann::json& a : j["aircraft"]) {
    EXPECT_EQ(a["airspeed_mps"], 200.0);
    EXPECT_EQ(a["modes"].size(), std::size(dyn::kModeNames));
    EXPECT_EQ(a["a"].size(), 11u);
    EXPECT_EQ(a["b"][0].size(), 4u);
    EXPECT_LT(a["linearisation"]["step_change"].get<double>(), 1e-6);
    for (const nlohmann::json& m : a["modes"]) {
      const bool oscillatory = m["eigenvalue"][1].get<double>() != 0;
      EXPECT_EQ(m["period_s"].is_null(), !oscillatory) << m;
      EXPECT_EQ(m["zeta"].is_null(), !oscillatory) << m;
      // heading is neutral: neither; every other mode halves or doubles
      if (m["name"] == "heading") {
        EXPECT_TRUE(m["time_to_half_s"].is_null() && m["time_to_double_s"].is_null()) << m;
      } else {
        EXPECT_NE(m["time_to_half_s"].is_null(), m["time_to_double_s"].is_null()) << m;
      }
    }
  }
  EXPECT_EQ(j["aircraft"][0]["id"], 1);
  EXPECT_TRUE(j["aircraft"][1]["id"].is_null());
}

class PlotCommand : public disnode::testing::ScratchDirectoryTest {
 protected:
  PlotCommand() : ScratchDirectoryTest("plot_test") {}

  // DIR/a4.csv: a 1 s flight of a4_solo.toml
  fs::path flown_a4() const {
    const fs::path run = dir_ / "a4.csv";
    const testing::CommandResult r = run_disnode(
        "fly " + kConfig + "/exercises/a4_solo.toml --duration 1 --out " + run.string());
    EXPECT_EQ(r.status, 0) << r.output;
    return run;
  }
};

TEST_F(PlotCommand, FlyInputsMoveEveryPilotedAircraftsSurfacesOnTopOfTrim) {
  // mixed.toml: aircraft 1 piloted (through maneuver.csv, which holds its trim until 5 s), the
  // others scripted
  const fs::path run = dir_ / "mixed.csv";
  const testing::CommandResult r =
      run_disnode("fly " + kConfig +
                  "/exercises/mixed.toml --duration 3 --rate 10 --input "
                  "doublet:elevator:0.1:1:0.5 --input step:rudder:-0.2:2 --out " +
                  run.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(run);
  std::string line;
  std::getline(in, line);
  const double elevator_limit = 0.5236, rudder_limit = 0.2618;  // a4.dat
  double trim_elevator = 0;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> x;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) x.push_back(std::stod(cell));
    const double t = x[0], elevator = x[23], rudder = x[25];
    if (x[1] != 1) {
      EXPECT_EQ(elevator, 0) << line;  // scripted: no surfaces
      continue;
    }
    ++rows;
    if (t == 0) trim_elevator = elevator;
    const double doublet = t >= 1 - 1e-9 && t < 1.5 - 1e-9   ? 0.1
                           : t >= 1.5 - 1e-9 && t < 2 - 1e-9 ? -0.1
                                                             : 0;
    EXPECT_NEAR(elevator, trim_elevator + doublet * elevator_limit, 1e-9) << line;
    EXPECT_NEAR(rudder, t >= 2 - 1e-9 ? -0.2 * rudder_limit : 0, 1e-9) << line;
  }
  EXPECT_EQ(rows, 31u);
}

// pixels of a colour, not grey: the curves (axes, ticks and text are black and grey)
std::size_t coloured_pixels(const render::Image& image) {
  std::size_t count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const render::Rgba8 c = image.at(x, y);
      const int hi = std::max({c.r, c.g, c.b}), lo = std::min({c.r, c.g, c.b});
      count += hi - lo > 80 ? 1 : 0;
    }
  }
  return count;
}

// what the plotter says it drew beside a PNG (DIR/aircraft_<id>.json)
nlohmann::json drawn(const fs::path& dir, int id) {
  return nlohmann::json::parse(
      testing::read_file(dir / ("aircraft_" + std::to_string(id) + ".json")));
}

// every legend entry of a figure
std::vector<std::string> legend_entries(const nlohmann::json& figure) {
  std::vector<std::string> entries;
  for (const nlohmann::json& panel : figure["panels"]) {
    for (const nlohmann::json& entry : panel["legend"]) entries.push_back(entry);
  }
  return entries;
}

bool has(const std::vector<std::string>& items, const std::string& item) {
  return std::find(items.begin(), items.end(), item) != items.end();
}

TEST_F(PlotCommand, FlyPlotsAPngOfTheSizeAskedWithCurvesAndTheLinearOverlay) {
  const fs::path run = dir_ / "a4.csv";
  const std::string exercise = kConfig + "/exercises/a4_solo.toml";
  const testing::CommandResult fly =
      run_disnode("fly " + exercise + " --duration 6 --input doublet:elevator:0.05:1:0.5 --out " +
                  run.string());
  ASSERT_EQ(fly.status, 0) << fly.output;
  const testing::CommandResult r =
      run_disnode("plot " + run.string() + " --out " + (dir_ / "plots").string() +
                  " --size 640x720 --linear --exercise " + exercise);
  ASSERT_EQ(r.status, 0) << r.output;

  const render::Image png = render::read_png(dir_ / "plots" / "aircraft_1.png");
  EXPECT_EQ(png.width, 640);
  EXPECT_EQ(png.height, 720);
  EXPECT_GT(coloured_pixels(png), 6u * 300);  // curves, not a blank page nor empty axes
  // every panel has its curves, the linear ones dashed beside them (unlabelled)
  const nlohmann::json figure = drawn(dir_ / "plots", 1);
  EXPECT_EQ(figure["size"], nlohmann::json::array({640, 720}));
  EXPECT_EQ(figure["panels"].size(), 6u);
  EXPECT_NE(figure["title"].get<std::string>().find("linear model (dashed)"), std::string::npos);

  // the linear response starts at the trim and follows the doublet while it is small
  std::ifstream linear(dir_ / "plots" / "aircraft_1_linear.csv");
  std::string header;
  std::getline(linear, header);
  EXPECT_EQ(header, "t,alpha,beta,p,q,r,psi,theta,phi,altitude,vt");
  std::size_t rows = 0;
  for (std::string line; std::getline(linear, line);) ++rows;
  EXPECT_EQ(rows, 6u * 60 + 1);
}

TEST_F(PlotCommand, EachFigureSaysWhoFlewAndKeepsItsLegendsAndNumbersReadable) {
  const std::string exercise = kConfig + "/exercises/mixed.toml";
  const fs::path plots = dir_ / "plots";
  const testing::CommandResult r =
      run_disnode("fly " + exercise + " --duration 30 --plot " + plots.string());
  ASSERT_EQ(r.status, 0) << r.output;

  // each aircraft of the exercise, as the exercise file says it is
  const config::Exercise ex = config::load_exercise(exercise);
  ASSERT_GE(ex.aircraft.size(), 2u);
  bool saw_piloted = false, saw_scripted = false;
  for (const config::AircraftSetup& a : ex.aircraft) {
    SCOPED_TRACE(a.marking);
    const nlohmann::json figure = drawn(plots, a.initial.id);
    const std::string title = figure["title"];
    EXPECT_NE(title.find(a.marking), std::string::npos) << title;
    EXPECT_NE(title.find(ex.find_specification(a.initial.type)->name), std::string::npos) << title;
    EXPECT_NE(title.find("run.csv"), std::string::npos) << title;
    EXPECT_NE(title.find("mixed.toml"), std::string::npos) << title;

    // a scripted aircraft has no alpha, beta or controls to show, and the title says why
    const std::vector<std::string> entries = legend_entries(figure);
    const bool scripted = a.initial.status != dyn::FlightStatus::piloted;
    (scripted ? saw_scripted : saw_piloted) = true;
    EXPECT_EQ(title.find("scripted") != std::string::npos, scripted) << title;
    for (const char* name : {"alpha", "beta", "elevator", "aileron", "rudder", "throttle"}) {
      EXPECT_EQ(has(entries, name), !scripted) << name;
    }
    for (const char* name : {"pitch", "roll", "heading", "altitude", "airspeed"}) {
      EXPECT_TRUE(has(entries, name)) << name;
    }

    for (const nlohmann::json& panel : figure["panels"]) {
      SCOPED_TRACE(panel["legend"].dump());
      // the legend lies outside the traces
      EXPECT_FALSE(panel["legend_overlaps_traces"].get<bool>());
      // plain numbers: no offset ("+2.051e2") and no exponent on any axis
      for (const nlohmann::json& offset : panel["offset_texts"]) EXPECT_EQ(offset, "");
      for (const nlohmann::json& axis : panel["yticklabels"]) {
        for (const nlohmann::json& label : axis) {
          EXPECT_EQ(label.get<std::string>().find('e'), std::string::npos) << label;
        }
      }
      // heading on an axis of its own, so that pitch and roll keep theirs
      if (has(panel["legend"], "heading")) {
        EXPECT_EQ(panel["legend"].size(), 1u);
      }
      // time from the start of the run
      EXPECT_EQ(panel["x_range"][0], 0.0);
    }
  }
  EXPECT_TRUE(saw_piloted && saw_scripted);
}

TEST_F(PlotCommand, ANodeLogIsPlottedInTimeFromTheStartOfTheRun) {
  // local.csv of `disnode run --log` counts UNIX seconds: the same rows, shifted
  const fs::path flown = dir_ / "flown.csv";
  ASSERT_EQ(run_disnode("fly " + kConfig + "/exercises/a4_solo.toml --duration 10 --out " +
                        flown.string())
                .status,
            0);
  std::ifstream in(flown);
  std::ofstream out(dir_ / "local.csv");
  std::string line;
  std::getline(in, line);
  out << line << '\n';
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    out << config::format_number(1766275200.25 + std::stod(line.substr(0, comma)))
        << line.substr(comma) << '\n';
  }
  out.close();
  const testing::CommandResult r =
      run_disnode("plot " + (dir_ / "local.csv").string() + " --out " + (dir_ / "plots").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json figure = drawn(dir_ / "plots", 1);
  for (const nlohmann::json& panel : figure["panels"]) {
    for (const auto& [label, x] : panel["lines"].items()) {
      EXPECT_EQ(x[0], 0.0) << label;
      EXPECT_NEAR(x[1].get<double>(), 10.0, 1e-5) << label;
    }
    EXPECT_EQ(panel["offset_texts"].back(), "");
  }
  EXPECT_EQ(figure["xlabel"], "time from the start of the run, s");
}

TEST_F(PlotCommand, BadRunsAndSizesAreNamedInOneLine) {
  const fs::path run = flown_a4();
  const std::string text = testing::read_file(run);
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string row =
      text.substr(header.size(), text.find('\n', header.size()) + 1 - header.size());
  const std::string rest = row.substr(row.find(','));  // the row after t

  expect_bad_input("plot " + run.string() + " --size 1x1 --out " + dir_.string(),
                   "--size 1x1: expected at least 400x400");
  EXPECT_FALSE(fs::exists(dir_ / "aircraft_1.png"));

  // a cell that is no number, in a column the linear overlay does not read (p: the 9th)
  std::string bad_p = row;
  std::size_t at = 0;
  for (int comma = 0; comma < 8; ++comma) at = bad_p.find(',', at) + 1;
  bad_p.replace(at, bad_p.find(',', at) - at, "fast");
  file("bad_p.csv", header + row + bad_p);
  expect_bad_input("plot " + (dir_ / "bad_p.csv").string() + " --out " + dir_.string(),
                   "bad_p.csv:3: p: expected a number, got 'fast'");

  // an id that is no entity number
  file("negative.csv", header + "0,-5" + rest.substr(rest.find(',', 1)));
  expect_bad_input("plot " + (dir_ / "negative.csv").string() + " --out " + dir_.string(),
                   "negative.csv:2: id: expected an integer in 1..");
  expect_bad_input("plot " + (dir_ / "negative.csv").string() + " --out " + dir_.string(),
                   "got '-5'");

  // more aircraft than one plot draws: the message names --id, which draws one of them
  std::string many = header;
  for (int id = 1; id <= 301; ++id) {
    many += "0," + std::to_string(id) + rest.substr(rest.find(',', 1));
    many += "0.1," + std::to_string(id) + rest.substr(rest.find(',', 1));
  }
  file("many.csv", many);
  expect_bad_input("plot " + (dir_ / "many.csv").string() + " --out " + dir_.string(),
                   "holds 301 aircraft, more than the 20 plot draws at once: choose one with --id");
  const testing::CommandResult one = run_disnode("plot " + (dir_ / "many.csv").string() +
                                                 " --id 301 --out " + (dir_ / "one").string());
  EXPECT_EQ(one.status, 0) << one.output;
  EXPECT_TRUE(fs::exists(dir_ / "one" / "aircraft_301.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "one"), fs::directory_iterator()), 2);
}

// `disnode ARGS` with DISNODE_PYTHON set to a shell script of this text
testing::CommandResult run_with_python(const fs::path& dir, const std::string& script,
                                       const std::string& args) {
  const fs::path python = dir / "python";
  std::ofstream(python) << "#!/bin/sh\n" << script << "\n";
  fs::permissions(python, fs::perms::owner_all);
  const std::string command =
      "DISNODE_PYTHON=" + python.string() + " " DISNODE_BIN_DIR "/disnode " + args + " 2>&1";
  testing::CommandResult r;
  std::FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return r;
  char buffer[512];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, p)) > 0;)
    r.output.append(buffer, n);
  const int status = pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST_F(PlotCommand, WithoutMatplotlibItSaysHowToInstallIt) {
  const fs::path run = flown_a4();
  ASSERT_EQ(run_disnode("plot " + run.string() + " --out " + dir_.string()).status, 0);
  // python3 -S: without the site packages, where Debian puts matplotlib
  const testing::CommandResult r = run_with_python(
      dir_, "exec /usr/bin/python3 -S \"$@\"", "plot " + run.string() + " --out " + dir_.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("the plotter needs matplotlib"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("apt-get install python3-matplotlib"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST_F(PlotCommand, APythonThatFailsOtherwiseSaysWhatFailed) {
  const fs::path run = flown_a4();
  const std::string args = "plot " + run.string() + " --out " + dir_.string();
  // a Python that fails on its own, and one that cannot start
  testing::CommandResult r = run_with_python(dir_, "echo 'out of disk' >&2; exit 1", args);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("out of disk"), std::string::npos) << r.output;
  EXPECT_NE(
      r.output.find("the plotter failed: " + (dir_ / "python").string() + " exited with status 1"),
      std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("matplotlib"), std::string::npos) << r.output;

  r = run_with_python(dir_, "kill -KILL $$", args);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("the plotter did not run"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("matplotlib"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace disnode::node
