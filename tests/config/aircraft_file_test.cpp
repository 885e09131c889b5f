#include "config/aircraft_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "dynamics/units.hpp"
#include "test_files.hpp"
#include "tests/config/imperial_units.hpp"

namespace disnode::config {
namespace {

using testing::expect_error;
using testing::first_lines;
using testing::parse_error_of;
using testing::replace_line;

// unit factors written out here from their definitions, not taken from the parser
using testing::kPound;
using testing::kSlug;
using testing::kSlugFoot2;
constexpr double kHorsepower = 745.6998716;  // W, to 10 digits
constexpr double kRelTol = 1e-8;             // the file's factors carry 10 digits
constexpr double kExact = 1e-12;

void expect_rel(double actual, double expected) {
  EXPECT_NEAR(actual, expected, kRelTol * std::abs(expected)) << "expected " << expected;
}

// Fig. 14 of the paper as model.md quotes it, verbatim (line numbers in the comments).
constexpr std::string_view kPaperFigure = R"(Flight Record
1         /id number/
1         /type aircraft/
200.0     /airspeed/
-950.0    /posx/
300.0     /altitude/
0.0       /posz/
0.0       /heading/
0.0       /initial angle of bank/
3.0       /initial gforce/
1         /status:0-piloted,1-levelturn,2-g controlled turn/
Specification Record
4         /type aircraft A4/
1         /jet or prop jet:1 prop:0/
27.5      /b/
260.0     /S/
10.8      /c/
546.0     /m/
8090.0    /Ix/
25900.0   /Iy/
29200.0   /Iz/
1300.0    /Ixz/
0000.0    /max thrust/
8000.0    /mil thrust or horsepower/
0.03 0.3                       /CDo /CDa
0.28 3.45 0.0 0.72 0.36        /CLo /CLa /CLq /CLda /CLde
0.0 -3.6 -0.38 -1.1 -0.5       /CMo /CMq /CMa /CMda /CMde
-0.98 0.17                     /CYb /CYdr
-0.12 -0.26 0.14 0.08 -0.105   /CLb /CLp /CLr /CLda /CLdr
0.25 0.022 -0.35 0.06 0.032    /CNb /CNp /CNr /CNda /CNdr
0.2618 -0.5236 0.5236          /deflection limits of rud, ail, elevator (radians)/
)";

// line numbers of kPaperFigure
constexpr int kAirspeedLine = 4;
constexpr int kTypeLine = 3;
constexpr int kStatusLine = 11;
constexpr int kSpecHeaderLine = 12;
constexpr int kSpecTypeLine = 13;
constexpr int kMassLine = 18;
constexpr int kIyLine = 20;
constexpr int kIxzLine = 22;
constexpr int kLiftLine = 26;
constexpr int kLimitsLine = 31;

// a specification record of type `type`, the paper's numbers
std::string specification(int type) {
  return replace_line(std::string(kPaperFigure.substr(kPaperFigure.find("Specification"))), 2,
                      std::to_string(type) + " /type aircraft/");
}

class AircraftFileTest : public testing::TempDirTest {};

TEST_F(AircraftFileTest, PaperFigureSpecificationInSi) {
  const AircraftFile file = parse_aircraft_file(kPaperFigure, "paper.dat");
  ASSERT_EQ(file.specifications.size(), 1u);
  const Specification& s = file.specifications[0];
  const dyn::AircraftSpec& a = s.spec;

  // identity
  EXPECT_EQ(a.type, 4);
  EXPECT_EQ(s.name, "A4");
  EXPECT_EQ(s.entity_type, (pdu::EntityType{.kind = 1, .domain = 2}));
  EXPECT_EQ(s.location.line, kSpecTypeLine);
  EXPECT_EQ(a.propulsion, dyn::Propulsion::jet);

  // geometry, mass, inertia
  expect_rel(a.span_m, 27.5 * kMetresPerFoot);
  expect_rel(a.area_m2, 260.0 * kMetresPerFoot * kMetresPerFoot);
  expect_rel(a.chord_m, 10.8 * kMetresPerFoot);
  expect_rel(a.mass_kg, 546.0 * kSlug);
  expect_rel(a.ixx_kgm2, 8090.0 * kSlugFoot2);
  expect_rel(a.iyy_kgm2, 25900.0 * kSlugFoot2);
  expect_rel(a.izz_kgm2, 29200.0 * kSlugFoot2);
  expect_rel(a.ixz_kgm2, 1300.0 * kSlugFoot2);

  // engine
  EXPECT_EQ(a.max_thrust_n, 0.0);
  expect_rel(a.mil_thrust_n, 8000.0 * kPound);
  EXPECT_EQ(a.power_w, 0.0);

  // derivatives are dimensionless: exactly the printed numbers, CMq before CMa
  const dyn::AeroCoefficients& k = a.aero;
  EXPECT_EQ(k.cd0, 0.03);
  EXPECT_EQ(k.cd_alpha, 0.3);
  EXPECT_EQ(k.cd_elevator, 0.0);
  EXPECT_EQ(k.cl0, 0.28);
  EXPECT_EQ(k.cl_alpha, 3.45);
  EXPECT_EQ(k.cl_q, 0.0);
  EXPECT_EQ(k.cl_alpha_dot, 0.72);
  EXPECT_EQ(k.cl_elevator, 0.36);
  EXPECT_EQ(k.cm0, 0.0);
  EXPECT_EQ(k.cm_q, -3.6);
  EXPECT_EQ(k.cm_alpha, -0.38);
  EXPECT_EQ(k.cm_alpha_dot, -1.1);
  EXPECT_EQ(k.cm_elevator, -0.5);
  EXPECT_EQ(k.cy_beta, -0.98);
  EXPECT_EQ(k.cy_rudder, 0.17);
  EXPECT_EQ(k.croll_beta, -0.12);
  EXPECT_EQ(k.croll_p, -0.26);
  EXPECT_EQ(k.croll_r, 0.14);
  EXPECT_EQ(k.croll_aileron, 0.08);
  EXPECT_EQ(k.croll_rudder, -0.105);
  EXPECT_EQ(k.cn_beta, 0.25);
  EXPECT_EQ(k.cn_p, 0.022);
  EXPECT_EQ(k.cn_r, -0.35);
  EXPECT_EQ(k.cn_aileron, 0.06);
  EXPECT_EQ(k.cn_rudder, 0.032);

  // limits are magnitudes in radians: rudder, aileron (printed negative), elevator
  EXPECT_EQ(a.rudder_limit_rad, 0.2618);
  EXPECT_EQ(a.aileron_limit_rad, 0.5236);
  EXPECT_EQ(a.elevator_limit_rad, 0.5236);

  // no extension lines: the model's defaults stay
  const dyn::AircraftSpec defaults;
  EXPECT_EQ(a.spool_rate_per_s, defaults.spool_rate_per_s);
  EXPECT_EQ(a.timestep_factor, defaults.timestep_factor);
}

TEST_F(AircraftFileTest, PaperFigureFlightRecordInNed) {
  const AircraftFile file = parse_aircraft_file(kPaperFigure, "paper.dat");
  ASSERT_EQ(file.flights.size(), 1u);
  const FlightRecord& f = file.flights[0];
  const dyn::InitialState& s = f.initial;

  EXPECT_EQ(s.id, 1);
  EXPECT_EQ(s.type, 1);  // as written: resolve_types settles it
  EXPECT_EQ(f.type_location.line, kTypeLine);
  EXPECT_EQ(s.status, dyn::FlightStatus::level_turn);

  // SGI (x east, y up, z south) to NED: posx -950 ft east, altitude 300 ft up, posz 0
  EXPECT_NEAR(s.position_ned_m.x(), 0.0, kExact);
  expect_rel(s.position_ned_m.y(), -950.0 * kMetresPerFoot);
  expect_rel(s.position_ned_m.z(), -300.0 * kMetresPerFoot);
  expect_rel(s.velocity_body_mps.x(), 200.0 * kMetresPerFoot);
  EXPECT_EQ(s.velocity_body_mps.y(), 0.0);
  EXPECT_EQ(s.velocity_body_mps.z(), 0.0);
  EXPECT_EQ(s.heading_rad, 0.0);
  EXPECT_EQ(s.pitch_rad, 0.0);
  EXPECT_EQ(s.bank_rad, 0.0);
  EXPECT_EQ(s.roll_rad, 0.0);
  EXPECT_EQ(s.load_factor, 3.0);
}

TEST_F(AircraftFileTest, NorthAndAnglesFromSgiAxes) {
  // posz -1000 ft is 1000 ft north; heading and bank are degrees, bank is also the roll
  std::string text = replace_line(kPaperFigure, 7, "-1000 /posz/");
  text = replace_line(text, 8, "90 /heading/");
  text = replace_line(text, 9, "-30 /bank/");
  const dyn::InitialState s = parse_aircraft_file(text, "a.dat").flights[0].initial;
  expect_rel(s.position_ned_m.x(), 1000.0 * kMetresPerFoot);
  expect_rel(s.heading_rad, std::numbers::pi / 2);
  expect_rel(s.bank_rad, -std::numbers::pi / 6);
  EXPECT_EQ(s.roll_rad, s.bank_rad);
}

TEST_F(AircraftFileTest, ScannedFigureWithTabsAndCrLfParses) {
  // the scan's own bytes: tabs between number and label, a trailing tab after the headers,
  // the Cyrillic misreading of Iy, and Windows line ends
  std::string text = replace_line(kPaperFigure, 1, "Flight Record\t");
  text = replace_line(text, kSpecHeaderLine, "Specification Record\t");
  text = replace_line(text, kIyLine, "25900.0\t/\xD0\xA2\xD1\x83/");
  text = replace_line(text, kAirspeedLine, "200.0\t/airspeed/");
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);

  const AircraftFile file = parse_aircraft_file(crlf, "scan.dat");
  const AircraftFile reference = parse_aircraft_file(kPaperFigure, "paper.dat");
  EXPECT_EQ(file.specifications[0].spec.iyy_kgm2, reference.specifications[0].spec.iyy_kgm2);
  EXPECT_EQ(file.flights[0].initial.velocity_body_mps,
            reference.flights[0].initial.velocity_body_mps);
}

TEST_F(AircraftFileTest, SingleSpecificationRuleWarnsAndFliesIt) {
  std::vector<AircraftFile> files;
  files.push_back(parse_aircraft_file(kPaperFigure, "paper.dat"));
  const AircraftCatalog catalog = resolve_types(std::move(files));
  ASSERT_EQ(catalog.flights.size(), 1u);
  EXPECT_EQ(catalog.flights[0].initial.type, 4);
  ASSERT_EQ(catalog.warnings.size(), 1u);
  const std::string& warning = catalog.warnings[0];
  EXPECT_EQ(warning.rfind("paper.dat:3: ", 0), 0u) << warning;
  EXPECT_NE(warning.find("type 1"), std::string::npos) << warning;
  EXPECT_NE(warning.find("type 4 (A4)"), std::string::npos) << warning;
  ASSERT_NE(find_specification(catalog.specifications, 4), nullptr);
  EXPECT_EQ(find_specification(catalog.specifications, 1), nullptr);
}

TEST_F(AircraftFileTest, MatchingTypeGivesNoWarning) {
  std::vector<AircraftFile> files;
  files.push_back(parse_aircraft_file(replace_line(kPaperFigure, kTypeLine, "4 /type/"), "a.dat"));
  const AircraftCatalog catalog = resolve_types(std::move(files));
  EXPECT_TRUE(catalog.warnings.empty());
  EXPECT_EQ(catalog.flights[0].initial.type, 4);
}

TEST_F(AircraftFileTest, UnmatchedTypeWithTwoSpecificationsIsAnError) {
  const std::string text = std::string(kPaperFigure) + specification(7);
  std::vector<AircraftFile> files;
  files.push_back(parse_aircraft_file(text, "two.dat"));
  const ParseError error = parse_error_of([&] { resolve_types(std::move(files)); });
  expect_error(error, "two.dat", kTypeLine, {"type", "no specification defines type 1", "4, 7"});
}

TEST_F(AircraftFileTest, UnmatchedTypeWithNoSpecificationIsAnError) {
  std::vector<AircraftFile> files;
  files.push_back(parse_aircraft_file(first_lines(kPaperFigure, kStatusLine), "flights.dat"));
  const ParseError error = parse_error_of([&] { resolve_types(std::move(files)); });
  expect_error(error, "flights.dat", kTypeLine, {"no specification defines type 1"});
}

TEST_F(AircraftFileTest, FlightsUseSpecificationsOfOtherFiles) {
  // flights.dat names type 7, which only types.dat defines; two flights share it
  std::string flights = replace_line(first_lines(kPaperFigure, kStatusLine), kTypeLine, "7 /t/");
  flights += replace_line(flights, 2, "2 /id/");
  std::vector<AircraftFile> files;
  files.push_back(parse_aircraft_file(flights, "flights.dat"));
  files.push_back(parse_aircraft_file(specification(4) + specification(7), "types.dat"));
  const AircraftCatalog catalog = resolve_types(std::move(files));
  EXPECT_TRUE(catalog.warnings.empty());
  ASSERT_EQ(catalog.flights.size(), 2u);
  EXPECT_EQ(catalog.flights[0].initial.type, 7);
  EXPECT_EQ(catalog.flights[1].initial.type, 7);
  EXPECT_EQ(catalog.flights[1].initial.id, 2);
  EXPECT_EQ(catalog.specifications.size(), 2u);
}

TEST_F(AircraftFileTest, DuplicatesAcrossFilesAreErrors) {
  {
    std::vector<AircraftFile> files;
    files.push_back(parse_aircraft_file(specification(4), "a.dat"));
    files.push_back(parse_aircraft_file(specification(4), "b.dat"));
    const ParseError error = parse_error_of([&] { resolve_types(std::move(files)); });
    expect_error(error, "b.dat", 2, {"duplicate specification type 4", "a.dat:2"});
  }
  {
    std::vector<AircraftFile> files;
    files.push_back(parse_aircraft_file(kPaperFigure, "a.dat"));
    files.push_back(parse_aircraft_file(first_lines(kPaperFigure, kStatusLine), "b.dat"));
    const ParseError error = parse_error_of([&] { resolve_types(std::move(files)); });
    expect_error(error, "b.dat", 2, {"duplicate flight id 1", "a.dat:2"});
  }
}

TEST_F(AircraftFileTest, ExtensionLinesCommentsAndBlankLines) {
  const std::string text = "# a comment citing a source\n\n" + std::string(kPaperFigure) +
                           "   # after the limits\n"
                           "1.2.225.2.1.0   /entity type/\n"
                           "0.5             /spool rate/\n"
                           "12000           /max rpm/\n"
                           "0.85            /propeller efficiency/\n"
                           "7.5             /propeller diameter/\n"
                           "0.01            /timestep factor/\n"
                           "0.1             /CDde/\n"
                           "0.13 0.0 -0.02 600  /Speed Derivatives/\n"
                           "\n";
  const Specification s = parse_aircraft_file(text, "x.dat").specifications[0];
  EXPECT_EQ(s.entity_type, (pdu::EntityType{1, 2, 225, 2, 1, 0, 0}));
  EXPECT_EQ(s.spec.spool_rate_per_s, 0.5);
  EXPECT_EQ(s.spec.max_rpm, 12000.0);
  EXPECT_EQ(s.spec.propeller_efficiency, 0.85);
  expect_rel(s.spec.propeller_diameter_m, 7.5 * kMetresPerFoot);
  // per ft/s in the file, per m/s inside
  expect_rel(s.spec.timestep_factor, 0.01 / kMetresPerFoot);
  EXPECT_EQ(s.spec.aero.cd_elevator, 0.1);
  // CLu, CDu, Cmu as written; the reference airspeed from ft/s
  EXPECT_EQ(s.spec.aero.cl_u, 0.13);
  EXPECT_EQ(s.spec.aero.cd_u, 0.0);
  EXPECT_EQ(s.spec.aero.cm_u, -0.02);
  expect_rel(s.spec.aero.speed_reference_mps, 600 * kMetresPerFoot);
}

TEST_F(AircraftFileTest, NoSpeedDerivativesWithoutTheirLine) {
  const dyn::AeroCoefficients k =
      parse_aircraft_file(kPaperFigure, "x.dat").specifications[0].spec.aero;
  EXPECT_EQ(k.cl_u, 0.0);
  EXPECT_EQ(k.cd_u, 0.0);
  EXPECT_EQ(k.cm_u, 0.0);
  EXPECT_EQ(k.speed_reference_mps, 0.0);
}

TEST_F(AircraftFileTest, PropellerPowerInWatts) {
  const std::string text = replace_line(replace_line(kPaperFigure, 14, "0 /prop/"), 24, "205 /hp/");
  const dyn::AircraftSpec a = parse_aircraft_file(text, "p.dat").specifications[0].spec;
  EXPECT_EQ(a.propulsion, dyn::Propulsion::propeller);
  expect_rel(a.power_w, 205.0 * kHorsepower);
  EXPECT_EQ(a.mil_thrust_n, 0.0);
}

TEST_F(AircraftFileTest, SpecificationNameFromItsLabel) {
  EXPECT_EQ(parse_aircraft_file(specification(9), "n.dat").specifications[0].name, "type 9");
  const std::string named =
      replace_line(kPaperFigure, kSpecTypeLine, "4 /type aircraft  Skyhawk A-4 /");
  EXPECT_EQ(parse_aircraft_file(named, "n.dat").specifications[0].name, "Skyhawk A-4");
}

TEST_F(AircraftFileTest, LoadsFromDiskAndNamesMissingFiles) {
  const auto path = write("a4.dat", kPaperFigure);
  EXPECT_EQ(load_aircraft_file(path).path, path);
  const ParseError error = parse_error_of([&] { load_aircraft_file(dir_ / "missing.dat"); });
  expect_error(error, dir_ / "missing.dat", 0, {"cannot open"});
}

// one bad edit of the paper's figure and the error it must give
struct BadEdit {
  const char* what;
  int line;              // line replaced
  const char* text;      // its new text
  int error_line;        // where the error points
  const char* expected;  // a piece of the message
};

class AircraftFileErrorTest : public ::testing::TestWithParam<BadEdit> {};

TEST_P(AircraftFileErrorTest, NamesFileLineAndExpectation) {
  const BadEdit& edit = GetParam();
  const std::string text = replace_line(kPaperFigure, edit.line, edit.text);
  const ParseError error = parse_error_of([&] { parse_aircraft_file(text, "bad.dat"); });
  expect_error(error, "bad.dat", edit.error_line, {edit.expected});
}

INSTANTIATE_TEST_SUITE_P(
    Edits, AircraftFileErrorTest,
    ::testing::Values(
        BadEdit{"not a number", kAirspeedLine, "2OO.0 /airspeed/", kAirspeedLine,
                "airspeed: expected a number >= 0, got '2OO.0'"},
        BadEdit{"nan", kAirspeedLine, "nan /airspeed/", kAirspeedLine, "got 'nan'"},
        BadEdit{"inf", 5, "inf /posx/", 5, "posx: expected a number, got 'inf'"},
        BadEdit{"negative airspeed", kAirspeedLine, "-1 /airspeed/", kAirspeedLine, ">= 0"},
        BadEdit{"no number", kAirspeedLine, "/airspeed/", kAirspeedLine,
                "airspeed: expected 1 number before the /label/, got 0"},
        BadEdit{"two numbers", kAirspeedLine, "200 10 /airspeed/", kAirspeedLine, "got 2"},
        BadEdit{"id zero", 2, "0 /id/", 2, "id: expected an integer in 1..65533, got '0'"},
        BadEdit{"id too big", 2, "65535 /id/", 2, "an integer in 1..65533"},
        BadEdit{"fractional id", 2, "1.5 /id/", 2, "got '1.5'"},
        BadEdit{"negative type", kTypeLine, "-4 /type/", kTypeLine,
                "type: expected an integer in 0..2147483647"},
        BadEdit{"bank 90", 9, "90 /bank/", 9, "bank: expected a number in (-90, 90), got '90'"},
        BadEdit{"gforce below 1", 10, "0.5 /gforce/", 10, "gforce: expected a number >= 1"},
        BadEdit{"unknown status", kStatusLine, "3 /status/", kStatusLine,
                "status: expected 0 (piloted), 1 (level turn) or 2 (g-controlled turn), got '3'"},
        BadEdit{"status word", kStatusLine, "piloted /status/", kStatusLine, "got 'piloted'"},
        BadEdit{"unknown header", 1, "Flight Recrod", 1,
                "record header: expected 'Flight Record' or 'Specification Record', got "
                "'Flight Recrod'"},
        BadEdit{"engine kind", 14, "2 /jet or prop/", 14,
                "jet_or_prop: expected an integer in 0..1"},
        BadEdit{"zero span", 15, "0 /b/", 15, "b: expected a number > 0, got '0'"},
        BadEdit{"negative area", 16, "-260 /S/", 16, "S: expected a number > 0, got '-260'"},
        BadEdit{"zero chord", 17, "0.0 /c/", 17, "c: expected a number > 0"},
        BadEdit{"zero mass", kMassLine, "0 /m/", kMassLine, "m: expected a number > 0, got '0'"},
        BadEdit{"negative Ix", 19, "-8090 /Ix/", 19, "Ix: expected a number > 0"},
        BadEdit{"zero Iy", kIyLine, "0 /Iy/", kIyLine, "Iy: expected a number > 0"},
        BadEdit{"negative Iz", 21, "-1 /Iz/", 21, "Iz: expected a number > 0"},
        BadEdit{"inertia not positive definite", kIxzLine, "20000 /Ixz/", kIxzLine,
                "Ixz: inertia matrix not positive definite"},
        BadEdit{"negative thrust", 23, "-1 /max thrust/", 23, "max_thrust: expected a number >= 0"},
        BadEdit{"short lift line", kLiftLine, "0.28 3.45 0.0 0.72 /CLo /CLa /CLq /CLda", kLiftLine,
                "CLo CLa CLq CLda CLde: expected 5 numbers before the /label/, got 4"},
        BadEdit{"word in lift line", kLiftLine, "0.28 3.45 x 0.72 0.36 /CL/", kLiftLine,
                "CLq: expected a number, got 'x'"},
        BadEdit{"limit in degrees", kLimitsLine, "15 -30 30 /limits/", kLimitsLine,
                "rudder_limit: expected a number in [-1.5708, 1.5708], got '15'"},
        // values finite in the file but not in SI units
        BadEdit{"mil thrust overflowing in newtons", 24, "1e308 /mil thrust or horsepower/", 24,
                "mil_thrust_or_horsepower: expected a number >= 0 that stays finite in SI units, "
                "got '1e308'"},
        BadEdit{"mass overflowing in kilograms", kMassLine, "1e308 /m/", kMassLine,
                "m: expected a number > 0 that stays finite in SI units, got '1e308'"},
        BadEdit{"timestep factor overflowing per m/s", kLimitsLine,
                "0.2618 -0.5236 0.5236 /limits/\n1e308 /timestep factor/", kLimitsLine + 1,
                "timestep factor: expected a number > 0 that stays finite in SI units"},
        BadEdit{"Ixz squared beyond a double", kIxzLine, "1e300 /Ixz/", kIxzLine,
                "inertia matrix not positive definite: Ix*Iz - Ixz^2 = -inf slug^2 ft^4, "
                "expected a finite number > 0"},
        // the labels of the format are required
        BadEdit{"no label", kMassLine, "546.0", kMassLine,
                "m: expected a /label/ after the numbers, got '546.0' (no label)"},
        BadEdit{"empty label", kLiftLine, "0.28 3.45 0.0 0.72 0.36 /", kLiftLine,
                "expected a /label/ after the numbers"},
        BadEdit{"last number cut", kLimitsLine, "0.2618 -0.5236 0.52", kLimitsLine,
                "rudder_limit aileron_limit elevator_limit: expected a /label/"},
        // outside text is escaped and cut
        BadEdit{"escape sequence", kAirspeedLine, "\x1b[2J\x1b[31mX /airspeed/", kAirspeedLine,
                "got '\\x1b[2J\\x1b[31mX'"}));

TEST(AircraftFileErrorTest, InertiaSoLargeItsDeterminantIsNotFinite) {
  // Ix Iz - Ixz^2 is inf - inf = NaN in slug ft^2 already; NaN <= 0 is false
  std::string text = replace_line(kPaperFigure, 19, "1e200 /Ix/");
  text = replace_line(text, 21, "1e200 /Iz/");
  text = replace_line(text, kIxzLine, "1e200 /Ixz/");
  const ParseError error = parse_error_of([&] { parse_aircraft_file(text, "big.dat"); });
  expect_error(error, "big.dat", kIxzLine,
               {"inertia matrix not positive definite", "expected a finite number > 0"});
}

TEST(AircraftFileErrorTest, EveryLabelRemovedIsAnErrorAtTheFirstLine) {
  std::string text;
  for (std::string_view rest = kPaperFigure; !rest.empty();) {
    const std::string_view line = rest.substr(0, rest.find('\n'));
    rest.remove_prefix(std::min(rest.size(), line.size() + 1));
    text += std::string(line.substr(0, line.find('/'))) + "\n";
  }
  const ParseError error = parse_error_of([&] { parse_aircraft_file(text, "bare.dat"); });
  expect_error(error, "bare.dat", 2, {"id: expected a /label/ after the numbers"});
}

TEST(AircraftFileErrorTest, AHugeTokenIsCutInTheMessage) {
  const std::string token(10'000'000, '7');
  const std::string text = replace_line(kPaperFigure, kAirspeedLine, token + "x /airspeed/");
  const ParseError error = parse_error_of([&] { parse_aircraft_file(text, "huge.dat"); });
  expect_error(error, "huge.dat", kAirspeedLine, {"... (10000001 bytes)"});
  EXPECT_LT(error.message().size(), 200u);
}

// errors that need more than one replaced line
class AircraftFileShapeTest : public testing::TempDirTest {};

TEST_F(AircraftFileShapeTest, RecordEndingAtEndOfFile) {
  const ParseError error =
      parse_error_of([&] { parse_aircraft_file(first_lines(kPaperFigure, 7), "short.dat"); });
  expect_error(error, "short.dat", 7, {"Flight Record of line 1 ends before its heading line"});
}

TEST_F(AircraftFileShapeTest, RecordCutShortByTheNextHeader) {
  const std::string text = first_lines(kPaperFigure, 9) + "Specification Record\n";
  const ParseError error = parse_error_of([&] { parse_aircraft_file(text, "cut.dat"); });
  expect_error(error, "cut.dat", 10, {"ends before its gforce line"});
}

TEST_F(AircraftFileShapeTest, SpecificationEndingEarly) {
  const ParseError error = parse_error_of(
      [&] { parse_aircraft_file(first_lines(kPaperFigure, kLimitsLine - 1), "s.dat"); });
  expect_error(error, "s.dat", kLimitsLine - 1,
               {"Specification Record of line 12 ends before its rudder_limit"});
}

TEST_F(AircraftFileShapeTest, EmptyFile) {
  const ParseError error =
      parse_error_of([&] { parse_aircraft_file("# only a comment\n", "e.dat"); });
  expect_error(error, "e.dat", 0, {"expected at least one"});
}

TEST_F(AircraftFileShapeTest, DuplicatesInOneFile) {
  const ParseError type_error =
      parse_error_of([&] { parse_aircraft_file(specification(4) + specification(4), "d.dat"); });
  expect_error(type_error, "d.dat", 22, {"duplicate specification type 4", "d.dat:2"});

  const std::string flight = first_lines(kPaperFigure, kStatusLine);
  const ParseError id_error =
      parse_error_of([&] { parse_aircraft_file(flight + flight, "d.dat"); });
  expect_error(id_error, "d.dat", 13, {"duplicate flight id 1", "d.dat:2"});
}

TEST_F(AircraftFileShapeTest, BadExtensionLines) {
  const std::string base(kPaperFigure);
  const int next = kLimitsLine + 1;
  expect_error(parse_error_of([&] { parse_aircraft_file(base + "1 /afterburner/\n", "x.dat"); }),
               "x.dat", next, {"specification extension", "/entity type/", "got '/afterburner/'"});
  expect_error(parse_error_of([&] { parse_aircraft_file(base + "42\n", "x.dat"); }), "x.dat", next,
               {"a line without a /label/"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(base + "1 /spool rate/\n2 /spool rate/\n", "x.dat");
               }),
               "x.dat", next + 1, {"duplicate /spool rate/", "first at line 32"});
  expect_error(
      parse_error_of([&] { parse_aircraft_file(base + "1.2.x /entity type/\n", "x.dat"); }),
      "x.dat", next, {"entity type: expected kind.domain.country", "got '1.2.x'"});
  expect_error(parse_error_of([&] { parse_aircraft_file(base + "0 /spool rate/\n", "x.dat"); }),
               "x.dat", next, {"spool rate: expected a number > 0"});
  expect_error(
      parse_error_of([&] { parse_aircraft_file(base + "1.5 /propeller efficiency/\n", "x.dat"); }),
      "x.dat", next, {"propeller efficiency: expected a number in (0, 1]"});
  expect_error(parse_error_of([&] { parse_aircraft_file(base + "1 2 /max rpm/\n", "x.dat"); }),
               "x.dat", next, {"max rpm: expected 1 value before the /label/, got 2"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(base + "0.13 0 0.01 /speed derivatives/\n", "x.dat");
               }),
               "x.dat", next, {"speed derivatives: expected 4 values before the /label/, got 3"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(base + "0.13 0 0.01 0 /speed derivatives/\n", "x.dat");
               }),
               "x.dat", next, {"reference_airspeed: expected a number > 0"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(base + "0.13 x 0.01 600 /speed derivatives/\n", "x.dat");
               }),
               "x.dat", next, {"CDu: expected a number, got 'x'"});
}

TEST_F(AircraftFileShapeTest, WeaponLinesArmTheSpecificationInSiUnits) {
  const std::string base(kPaperFigure);
  const AircraftFile bare = parse_aircraft_file(base, "x.dat");
  EXPECT_FALSE(bare.specifications[0].weapons.gun.has_value());
  EXPECT_FALSE(bare.specifications[0].weapons.missile.has_value());

  const AircraftFile armed = parse_aircraft_file(
      base + "200 2000 3300 3000 /gun/\n2 2.1.225.1.1.0 1900 12 30 10 15 35 25 18000 /missile/\n",
      "x.dat");
  const Weapons& w = armed.specifications[0].weapons;
  ASSERT_TRUE(w.gun && w.missile);
  EXPECT_EQ(w.gun->rounds, 200);
  EXPECT_DOUBLE_EQ(w.gun->rate_rpm, 2000);
  EXPECT_DOUBLE_EQ(w.gun->muzzle_speed_mps, 3300 * 0.3048);
  EXPECT_DOUBLE_EQ(w.gun->range_m, 3000 * 0.3048);
  EXPECT_EQ(w.missile->count, 2);
  EXPECT_EQ(
      w.missile->entity_type,
      (pdu::EntityType{.kind = 2, .domain = 1, .country = 225, .category = 1, .subcategory = 1}));
  EXPECT_DOUBLE_EQ(w.missile->speed_mps, 1900 * 0.3048);
  EXPECT_DOUBLE_EQ(w.missile->turn_limit_g, 12);
  EXPECT_DOUBLE_EQ(w.missile->fuze_m, 30 * 0.3048);
  EXPECT_DOUBLE_EQ(w.missile->flight_time_s, 10);
  EXPECT_DOUBLE_EQ(w.missile->kill_radius_m, 15 * 0.3048);
  EXPECT_DOUBLE_EQ(w.missile->damage_radius_m, 35 * 0.3048);
  EXPECT_NEAR(w.missile->seeker_half_angle_rad, 25 * std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(w.missile->seeker_range_m, 18000 * 0.3048);

  const int next = kLimitsLine + 1;
  expect_error(
      parse_error_of([&] { parse_aircraft_file(base + "200 2000 3300 /gun/\n", "x.dat"); }),
      "x.dat", next, {"gun: expected 4 values before the /label/, got 3"});
  expect_error(
      parse_error_of([&] { parse_aircraft_file(base + "0 2000 3300 3000 /gun/\n", "x.dat"); }),
      "x.dat", next, {"rounds: expected"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(
                     base + "2 1.2.225.1.1.0 1900 12 30 10 15 35 25 18000 /missile/\n", "x.dat");
               }),
               "x.dat", next, {"entity_type: expected a munition's", "kind 2"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(
                     base + "2 2.1.225.1.1.0 1900 12 30 10 15 10 25 18000 /missile/\n", "x.dat");
               }),
               "x.dat", next, {"damage_radius: expected at least the kill_radius"});
  expect_error(parse_error_of([&] {
                 parse_aircraft_file(
                     base + "2 2.1.225.1.1.0 1900 12 30 10 15 35 95 18000 /missile/\n", "x.dat");
               }),
               "x.dat", next, {"seeker_half_angle_deg: expected a number in (0, 90]"});
}

// Every piloted flight record of the shipped files can fly level in this linear model: lift and
// pitching moment balance (alpha, elevator from (3.3) and (3.10) with q = alpha-dot = 0) with the
// elevator inside its limit and alpha moderate, and full power exceeds the drag (3.4) there.
TEST(ShippedAircraftTest, PilotedRecordsCanFlyLevel) {
  constexpr double kG = 9.80665;
  constexpr double kMaxAlphaRad = 15 * std::numbers::pi / 180;
  int checked = 0;
  for (const char* name : {"a4.dat", "navion.dat", "b747.dat"}) {
    const auto path = std::filesystem::path(DISNODE_SOURCE_DIR) / "config/aircraft" / name;
    SCOPED_TRACE(path.string());
    const AircraftFile file = load_aircraft_file(path);
    ASSERT_EQ(file.specifications.size(), 1u);
    const dyn::AircraftSpec& a = file.specifications[0].spec;
    const dyn::AeroCoefficients& k = a.aero;
    for (const FlightRecord& flight : file.flights) {
      if (flight.initial.status != dyn::FlightStatus::piloted) continue;
      const double v = flight.initial.velocity_body_mps.norm();
      const double rho = testing::troposphere(-flight.initial.position_ned_m.z()).density;
      const double qs = 0.5 * rho * v * v * a.area_m2;
      const double cl = a.mass_kg * kG / qs;

      // solve  cl_alpha a + cl_elevator e = cl - cl0,  cm_alpha a + cm_elevator e = -cm0
      const double det = k.cl_alpha * k.cm_elevator - k.cl_elevator * k.cm_alpha;
      const double alpha = ((cl - k.cl0) * k.cm_elevator + k.cl_elevator * k.cm0) / det;
      const double elevator = (-k.cm0 * k.cl_alpha - k.cm_alpha * (cl - k.cl0)) / det;
      EXPECT_LT(std::abs(alpha), kMaxAlphaRad);
      EXPECT_LT(std::abs(elevator), a.elevator_limit_rad);

      const double drag_n = (k.cd0 + k.cd_alpha * alpha + k.cd_elevator * elevator) * qs;
      const double thrust_n = a.propulsion == dyn::Propulsion::jet
                                  ? std::max(a.mil_thrust_n, a.max_thrust_n)
                                  : a.propeller_efficiency * a.power_w / v * rho / 1.225;
      EXPECT_GT(drag_n, 0.0);
      EXPECT_LT(drag_n, thrust_n);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2);  // the Navion's and the 747's; the A-4's record turns, as in the paper
}

}  // namespace
}  // namespace disnode::config
