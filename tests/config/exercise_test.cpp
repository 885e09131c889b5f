#include "config/exercise.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <string>

#include "config/controls.hpp"
#include "dynamics/units.hpp"
#include "test_files.hpp"

namespace disnode::config {
namespace {

using testing::expect_error;
using testing::parse_error_of;

constexpr double kTol = 1e-12;

// an aircraft file with one A-4 specification (type 4) and one flight record (id 1, type 4, a
// level turn at 200 ft/s, posx -950 ft, 300 ft up, heading 10 deg, bank 20 deg, 3 g)
constexpr std::string_view kA4 = R"(Flight Record
1 /id/
4 /type/
200.0 /airspeed/
-950.0 /posx/
300.0 /altitude/
0.0 /posz/
10.0 /heading/
20.0 /bank/
3.0 /gforce/
1 /status/
Specification Record
4 /type aircraft A4/
1 /jet/
27.5 /b/
260.0 /S/
10.8 /c/
546.0 /m/
8090.0 /Ix/
25900.0 /Iy/
29200.0 /Iz/
1300.0 /Ixz/
0.0 /max thrust/
8000.0 /mil thrust/
0.03 0.3 /CD/
0.28 3.45 0.0 0.72 0.36 /CL/
0.0 -3.6 -0.38 -1.1 -0.5 /CM/
-0.98 0.17 /CY/
-0.12 -0.26 0.14 0.08 -0.105 /Cl/
0.25 0.022 -0.35 0.06 0.032 /CN/
0.2618 -0.5236 0.5236 /limits/
1.2.225.2.1.0 /entity type/
)";

constexpr std::string_view kControls = "t,elevator,aileron,rudder,throttle\n1,0.1,,,\n";

class ExerciseTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write("aircraft/a4.dat", kA4);
    write("maneuver.csv", kControls);
  }

  // an exercise file whose first two lines load aircraft/a4.dat; `body` starts on line 3
  std::filesystem::path exercise(std::string_view body, const std::string& name = "ex.toml") {
    return write(name, "[exercise]\naircraft_files = [\"aircraft/a4.dat\"]\n" + std::string(body));
  }
};

TEST_F(ExerciseTest, IssueExampleKeys) {
  const auto path = write("ex.toml", R"(
[exercise]
aircraft_files = ["aircraft/a4.dat"]     # relative to this file
origin = { latitude_deg = 10.5, longitude_deg = -20.25, altitude_m = 30.0 }

[[aircraft]]
id = 1
type = 4
status = 0
position_ned_m = [100.0, -200.0, -1000.0]
airspeed_mps = 150.0
attitude_deg = [30.0, 5.0, -10.0]
body_rates_dps = [1.0, -2.0, 3.0]
bank_deg = 30.0
load_factor = 1.2
trim = false
controls = "maneuver.csv"
)");
  const Exercise e = load_exercise(path);
  EXPECT_EQ(e.path, path);
  EXPECT_EQ(e.origin.latitude_deg, 10.5);
  EXPECT_EQ(e.origin.longitude_deg, -20.25);
  EXPECT_EQ(e.origin.altitude_m, 30.0);
  ASSERT_EQ(e.specifications.size(), 1u);
  EXPECT_TRUE(e.warnings.empty());
  ASSERT_EQ(e.aircraft.size(), 1u);

  const AircraftSetup& a = e.aircraft[0];
  const dyn::InitialState& s = a.initial;
  EXPECT_EQ(s.id, 1);
  EXPECT_EQ(s.type, 4);
  EXPECT_EQ(s.status, dyn::FlightStatus::piloted);
  EXPECT_EQ(s.position_ned_m, Eigen::Vector3d(100, -200, -1000));
  EXPECT_EQ(s.velocity_body_mps, Eigen::Vector3d(150, 0, 0));
  EXPECT_NEAR(s.heading_rad, 30 * kRadPerDeg, kTol);
  EXPECT_NEAR(s.pitch_rad, 5 * kRadPerDeg, kTol);
  EXPECT_NEAR(s.roll_rad, -10 * kRadPerDeg, kTol);  // attitude_deg wins over bank_deg for the roll
  EXPECT_NEAR((s.body_rates_rps - Eigen::Vector3d(1, -2, 3) * kRadPerDeg).norm(), 0, kTol);
  EXPECT_NEAR(s.bank_rad, 30 * kRadPerDeg, kTol);
  EXPECT_EQ(s.load_factor, 1.2);
  EXPECT_FALSE(s.trim);
  EXPECT_EQ(a.controls_path, (dir_ / "maneuver.csv").lexically_normal());
  EXPECT_TRUE(std::filesystem::exists(a.controls_path));

  // announced as its specification says, with the default force and algorithm
  EXPECT_EQ(a.entity_type, (pdu::EntityType{1, 2, 225, 2, 1, 0, 0}));
  EXPECT_EQ(a.force_id, 1);
  EXPECT_EQ(a.marking, "");
  EXPECT_EQ(a.dr_algorithm, dyn::SendPolicy{}.algorithm);
}

TEST_F(ExerciseTest, DefaultsWithoutTables) {
  const Exercise e = load_exercise(exercise(""));
  const GeodeticOrigin origin;
  EXPECT_EQ(e.origin.latitude_deg, 36.597);
  EXPECT_EQ(e.origin.longitude_deg, -121.874);
  EXPECT_EQ(e.origin.altitude_m, origin.altitude_m);

  const NetworkSettings& n = e.network;
  EXPECT_EQ(n.transport.mode, TransportMode::multicast);
  EXPECT_EQ(n.transport.group, "239.1.2.3");
  EXPECT_EQ(n.transport.port, 3000);
  EXPECT_EQ(n.transport.interface, "127.0.0.1");
  EXPECT_EQ(n.transport.ttl, 0);
  EXPECT_TRUE(n.transport.loop);
  EXPECT_TRUE(n.transport.peers.empty());
  EXPECT_EQ(n.exercise_id, 1);
  EXPECT_EQ(n.site, 1);
  EXPECT_EQ(n.application, 1);
  EXPECT_EQ(n.dis_version, 7);
  EXPECT_EQ(n.entity_limit, 10000u);
  EXPECT_EQ(n.transport.receive_buffer_bytes, 4u * 1024 * 1024);

  // the flight record flies as written, in SI
  ASSERT_EQ(e.aircraft.size(), 1u);
  const dyn::InitialState& s = e.aircraft[0].initial;
  EXPECT_EQ(s.status, dyn::FlightStatus::level_turn);
  EXPECT_NEAR(s.velocity_body_mps.x(), 200 * kMetresPerFoot, kTol);
  EXPECT_NEAR(s.position_ned_m.y(), -950 * kMetresPerFoot, kTol);
  EXPECT_NEAR(s.heading_rad, 10 * kRadPerDeg, kTol);
  EXPECT_NEAR(s.roll_rad, 20 * kRadPerDeg, kTol);
}

TEST_F(ExerciseTest, AreaOfInterestIsOffUnlessGivenAndTakesItsDefaults) {
  EXPECT_FALSE(load_exercise(exercise("")).network.area_of_interest.has_value());
  const AreaOfInterest defaults =
      *load_exercise(exercise("[network.area_of_interest]\n")).network.area_of_interest;
  EXPECT_EQ(defaults.cell_m, 10000);
  EXPECT_EQ(defaults.radius_m, 20000);
  EXPECT_EQ(defaults.margin_m, 2000);
  EXPECT_EQ(defaults.first_group, 0xEF020000u);
  EXPECT_EQ(defaults.group_count(), 65536u);
  const AreaOfInterest a = *load_exercise(exercise(R"([network.area_of_interest]
cell_m = 5000.0
radius_m = 7500.0
margin_m = 500.0
groups = "239.192.16.0/20"
)"))
                                .network.area_of_interest;
  EXPECT_EQ(a.cell_m, 5000);
  EXPECT_EQ(a.radius_m, 7500);
  EXPECT_EQ(a.margin_m, 500);
  EXPECT_EQ(a.first_group, (239u << 24) | (192u << 16) | (16u << 8));
  EXPECT_EQ(a.group_count(), 4096u);
}

TEST_F(ExerciseTest, NetworkTable) {
  const Exercise e = load_exercise(exercise(R"(
[network]
mode = "unicast"
group = "239.9.9.9"
port = 3001
interface = "127.0.0.2"
ttl = 4
loop = false
peers = ["127.0.0.1:3001", "127.0.0.1:3002"]
exercise_id = 9
site = 65533
application = 2
dis_version = 6
entity_limit = 0
receive_buffer_bytes = 1048576
dr_algorithm = "fpw"
position_threshold_m = 2.5
orientation_threshold_deg = 0
rate_change_threshold_dps = 4
heartbeat_s = 10
fixed_rate_hz = 30
)"));
  const NetworkSettings& n = e.network;
  EXPECT_EQ(n.transport.mode, TransportMode::unicast);
  EXPECT_EQ(n.transport.group, "239.9.9.9");
  EXPECT_EQ(n.transport.port, 3001);
  EXPECT_EQ(n.transport.interface, "127.0.0.2");
  EXPECT_EQ(n.transport.ttl, 4);
  EXPECT_FALSE(n.transport.loop);
  EXPECT_EQ(n.transport.peers, (std::vector<std::string>{"127.0.0.1:3001", "127.0.0.1:3002"}));
  EXPECT_EQ(n.exercise_id, 9);
  EXPECT_EQ(n.site, 65533);
  EXPECT_EQ(n.application, 2);
  EXPECT_EQ(n.dis_version, 6);
  EXPECT_EQ(n.entity_limit, 0u);
  EXPECT_EQ(n.transport.receive_buffer_bytes, 1048576u);
  EXPECT_EQ(n.send_policy.algorithm, dyn::DrAlgorithm::fpw);
  EXPECT_EQ(n.send_policy.position_threshold_m, 2.5);
  EXPECT_EQ(n.send_policy.orientation_threshold_deg, 0.0);
  EXPECT_EQ(n.send_policy.rate_change_threshold_dps, 4.0);
  EXPECT_EQ(n.send_policy.heartbeat_s, 10.0);
  EXPECT_EQ(n.send_policy.fixed_rate_hz, 30.0);

  // an aircraft without its own algorithm announces the network's
  EXPECT_EQ(e.aircraft[0].dr_algorithm, dyn::DrAlgorithm::fpw);
}

TEST_F(ExerciseTest, ChangingARecordKeepsTheRest) {
  const Exercise e = load_exercise(exercise(R"(
[[aircraft]]
id = 1
bank_deg = -40
entity_type = "1.2.225.2.1.3"
force_id = 2
marking = "VIPER 11"
dr_algorithm = "rPb"
)"));
  ASSERT_EQ(e.aircraft.size(), 1u);
  const AircraftSetup& a = e.aircraft[0];
  EXPECT_NEAR(a.initial.bank_rad, -40 * kRadPerDeg, kTol);
  EXPECT_NEAR(a.initial.roll_rad, -40 * kRadPerDeg, kTol);    // bank is the roll when no attitude
  EXPECT_NEAR(a.initial.heading_rad, 10 * kRadPerDeg, kTol);  // from the record
  EXPECT_EQ(a.initial.load_factor, 3.0);                      // from the record
  EXPECT_EQ(a.initial.status, dyn::FlightStatus::level_turn);
  EXPECT_EQ(a.entity_type, (pdu::EntityType{1, 2, 225, 2, 1, 3, 0}));
  EXPECT_EQ(a.force_id, 2);
  EXPECT_EQ(a.marking, "VIPER 11");
  EXPECT_EQ(a.dr_algorithm, dyn::DrAlgorithm::rpb);
}

// the DIS force enumeration goes on past neutral (friendly 2, opposing 2, ...): the whole byte
TEST_F(ExerciseTest, ForceIdTakesTheWholeByte) {
  for (const int force : {4, 255}) {
    const Exercise e =
        load_exercise(exercise("[[aircraft]]\nid = 1\nforce_id = " + std::to_string(force) + "\n"));
    ASSERT_EQ(e.aircraft.size(), 1u);
    EXPECT_EQ(e.aircraft[0].force_id, force);
  }
}

TEST_F(ExerciseTest, AFireListOrdersShotsInTimeOrder) {
  const Exercise e = load_exercise(exercise(R"([[aircraft]]
id = 1
fire = [{ t_s = 12.5, weapon = "gun" }, { t_s = 4, weapon = "missile", target = "BANDIT" }]
)"));
  ASSERT_EQ(e.aircraft[0].fire.size(), 2u);
  EXPECT_EQ(e.aircraft[0].fire[0].t_s, 4);
  EXPECT_EQ(e.aircraft[0].fire[0].weapon, Weapon::missile);
  EXPECT_EQ(e.aircraft[0].fire[0].target, "BANDIT");
  EXPECT_EQ(e.aircraft[0].fire[1].t_s, 12.5);
  EXPECT_EQ(e.aircraft[0].fire[1].weapon, Weapon::gun);
  EXPECT_EQ(e.aircraft[0].fire[1].target, "");

  const auto bad = [&](std::string_view fire, std::string_view expected) {
    const auto path = exercise("[[aircraft]]\nid = 1\nfire = " + std::string(fire) + "\n");
    expect_error(parse_error_of([&] { load_exercise(path); }), path, 5, {expected});
  };
  bad("[{ t_s = 1, weapon = \"bomb\" }]", "aircraft[0].fire[0].weapon: expected \"gun\" or");
  bad("[{ weapon = \"gun\" }]", "aircraft[0].fire[0].t_s: expected a time >= 0");
  bad("[{ t_s = 1, weapon = \"gun\", at = 3 }]", "aircraft[0].fire[0].at: unknown key");
  bad("\"gun\"", "aircraft[0].fire: expected an array of tables");
}

TEST_F(ExerciseTest, AReserveAircraftIsMarkedAndOnlyByABoolean) {
  const Exercise e = load_exercise(exercise("[[aircraft]]\nid = 1\nreserve = true\n"));
  EXPECT_TRUE(e.aircraft[0].reserve);
  EXPECT_FALSE(load_exercise(exercise("[[aircraft]]\nid = 1\n")).aircraft[0].reserve);
  const auto path = exercise("[[aircraft]]\nid = 1\nreserve = 1\n");
  expect_error(parse_error_of([&] { load_exercise(path); }), path, 5,
               {"aircraft[0].reserve: expected"});
}

TEST_F(ExerciseTest, NewIdAddsAnAircraft) {
  const Exercise e = load_exercise(exercise(R"(
[[aircraft]]
id = 7
type = 4
body_velocity_mps = [100, 2, 3]
)"));
  ASSERT_EQ(e.aircraft.size(), 2u);
  EXPECT_EQ(e.aircraft[0].initial.id, 1);  // the file's record first
  const dyn::InitialState& s = e.aircraft[1].initial;
  EXPECT_EQ(s.id, 7);
  EXPECT_EQ(s.type, 4);
  EXPECT_EQ(s.velocity_body_mps, Eigen::Vector3d(100, 2, 3));
  const dyn::InitialState defaults;
  EXPECT_EQ(s.status, defaults.status);
  EXPECT_EQ(s.position_ned_m, defaults.position_ned_m);
  EXPECT_EQ(s.load_factor, defaults.load_factor);
  EXPECT_EQ(e.aircraft[1].entity_type, (pdu::EntityType{1, 2, 225, 2, 1, 0, 0}));
}

TEST_F(ExerciseTest, AbsolutePathsAndSeveralFiles) {
  // a flight-only file flying the other file's type 4
  const auto flights = write("more/flights.dat", R"(Flight Record
2 /id/
4 /type/
100 /airspeed/
0 /posx/
1000 /altitude/
0 /posz/
0 /heading/
0 /bank/
1 /gforce/
0 /status/
)");
  const auto path = write("ex.toml", "[exercise]\naircraft_files = [\"aircraft/a4.dat\", \"" +
                                         flights.string() + "\"]\n");
  const Exercise e = load_exercise(path);
  ASSERT_EQ(e.aircraft.size(), 2u);
  EXPECT_EQ(e.aircraft[1].initial.id, 2);
  EXPECT_EQ(e.aircraft[1].initial.type, 4);
  EXPECT_NE(e.find_specification(4), nullptr);
  EXPECT_EQ(e.find_specification(5), nullptr);
}

TEST_F(ExerciseTest, BareAircraftFileWithTheSingleSpecificationRule) {
  // the paper's mismatch: type 1 flies the file's only specification, with a warning
  const std::string text = testing::replace_line(kA4, 3, "1 /type aircraft/");
  const auto path = write("paper.dat", text);
  const Exercise e = load_exercise(path);
  ASSERT_EQ(e.aircraft.size(), 1u);
  EXPECT_EQ(e.aircraft[0].initial.type, 4);
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_EQ(e.warnings[0].rfind(path.string() + ":3: ", 0), 0u) << e.warnings[0];
  EXPECT_EQ(e.network.transport.port, TransportSettings{}.port);
  EXPECT_EQ(e.origin.latitude_deg, GeodeticOrigin{}.latitude_deg);
  EXPECT_EQ(e.aircraft[0].dr_algorithm, dyn::SendPolicy{}.algorithm);
}

TEST_F(ExerciseTest, ErrorsInsideAnAircraftFileNameThatFile) {
  write("aircraft/a4.dat", testing::replace_line(kA4, 18, "-546 /m/"));
  expect_error(parse_error_of([&] { load_exercise(exercise("")); }),
               (dir_ / "aircraft/a4.dat").lexically_normal(), 18, {"m: expected a number > 0"});
}

TEST_F(ExerciseTest, OtherExtensionsAreRefused) {
  const auto path = write("ex.json", "{}");
  expect_error(parse_error_of([&] { load_exercise(path); }), path, 0, {".toml", ".dat"});
}

// a bad exercise body (from line 3 on) and the error it must give
struct BadExercise {
  const char* body;
  int line;
  const char* expected;
};

class ExerciseErrorTest : public ExerciseTest, public ::testing::WithParamInterface<BadExercise> {};

TEST_P(ExerciseErrorTest, NamesFileLineKeyAndExpectation) {
  const BadExercise& bad = GetParam();
  const auto path = exercise(bad.body);
  expect_error(parse_error_of([&] { load_exercise(path); }), path, bad.line, {bad.expected});
}

INSTANTIATE_TEST_SUITE_P(
    Tables, ExerciseErrorTest,
    ::testing::Values(
        // what exercise_fuzz found toml++ 3.3 asserting or reaching unreachable code on: errors
        BadExercise{"[[\x00\x0e]]\n", 3, "invalid TOML: "},
        BadExercise{"\xc5\x91 = 1\n", 3, "invalid TOML: "},
        // control bytes and escape sequences in an unknown key come out escaped
        BadExercise{"\"\\u001b[2J\" = 1\n", 3, "\\x1b[2J: unknown key"},
        // unknown tables and keys
        BadExercise{"[render]\nwidth = 640\n", 3,
                    "render: unknown key; expected one of exercise, network, aircraft"},
        BadExercise{"origin = { latitude_deg = 1.0, lat = 2.0 }\n", 3,
                    "exercise.origin.lat: unknown key; expected one of latitude_deg, "
                    "longitude_deg, altitude_m"},
        BadExercise{"aircraft_file = \"a.dat\"\n", 3, "exercise.aircraft_file: unknown key"},
        BadExercise{"[[aircraft]]\nid = 1\nspeed = 3\n", 5, "aircraft[0].speed: unknown key"},
        BadExercise{"[network]\nprot = 3000\n", 4, "network.prot: unknown key"},
        BadExercise{"[[aircraft]]\nid = 1\n[[aircraft]]\nid = 7\ntype = 4\ncolour = 1\n", 8,
                    "aircraft[1].colour: unknown key"},

        // tables of the wrong kind, bad TOML
        BadExercise{"[[exercise]]\n", 3, "invalid TOML"},
        BadExercise{"aircraft = 3\n", 3, "exercise.aircraft: unknown key"},
        BadExercise{"[network\n", 3, "invalid TOML"},

        // [exercise]
        BadExercise{"origin = { latitude_deg = 91 }\n", 3,
                    "exercise.origin.latitude_deg: expected a number in [-90, 90], got 91"},
        BadExercise{"origin = 5\n", 3, "exercise.origin: expected a table, got 5"},

        // [[aircraft]] identity and type
        BadExercise{"[[aircraft]]\nstatus = 1\n", 3,
                    "aircraft[0].id: expected an integer in 1..65533, got nothing"},
        BadExercise{"[[aircraft]]\nid = 1.0\n", 4,
                    "aircraft[0].id: expected an integer in 1..65533, got 1.0"},
        BadExercise{"[[aircraft]]\nid = 70000\n", 4, "got 70000"},
        BadExercise{"[[aircraft]]\nid = 9\n", 3,
                    "aircraft[0].type: expected the type of a loaded specification (4), since no "
                    "flight record has id 9, got nothing"},
        BadExercise{"[[aircraft]]\nid = 1\ntype = 5\n", 5,
                    "aircraft[0].type: expected the type of a loaded specification (4), got 5"},
        BadExercise{"[[aircraft]]\nid = 1\n\n[[aircraft]]\nid = 1\n", 7,
                    "aircraft[1].id: expected an id no other [[aircraft]] table has, got 1 (also "
                    "in aircraft[0])"},
        BadExercise{"[[aircraft]]\nid = 1\nstatus = 3\n", 5,
                    "aircraft[0].status: expected an integer in 0..2, got 3"},

        // [[aircraft]] motion
        BadExercise{"[[aircraft]]\nid = 1\nairspeed_mps = -1.0\n", 5,
                    "aircraft[0].airspeed_mps: expected a number >= 0, got -1.0"},
        BadExercise{"[[aircraft]]\nid = 1\nairspeed_mps = \"fast\"\n", 5,
                    "aircraft[0].airspeed_mps: expected a number >= 0, got \"fast\""},
        BadExercise{"[[aircraft]]\nid = 1\nairspeed_mps = nan\n", 5, "got nan"},
        BadExercise{"[[aircraft]]\nid = 1\nairspeed_mps = 1979-05-27\n", 5, "got a date or time"},
        BadExercise{"[[aircraft]]\nid = 1\nairspeed_mps = 10\nbody_velocity_mps = [1, 0, 0]\n", 6,
                    "aircraft[0].body_velocity_mps: expected airspeed_mps or body_velocity_mps, "
                    "not both"},
        BadExercise{"[[aircraft]]\nid = 1\nposition_ned_m = [1, 2]\n", 5,
                    "aircraft[0].position_ned_m: expected an array of 3 numbers, got an array"},
        BadExercise{"[[aircraft]]\nid = 1\nposition_ned_m = [1,\n \"x\", 3]\n", 6,
                    "aircraft[0].position_ned_m[1]: expected a number, got \"x\""},
        BadExercise{"[[aircraft]]\nid = 1\nattitude_deg = [0, 95, 0]\n", 5,
                    "aircraft[0].attitude_deg[1]: expected a number in [-90, 90], got 95"},
        BadExercise{"[[aircraft]]\nid = 1\nbank_deg = 90\n", 5,
                    "aircraft[0].bank_deg: expected a number in (-90, 90), got 90"},
        BadExercise{"[[aircraft]]\nid = 1\nstatus = 2\nload_factor = 0.5\n", 6,
                    "aircraft[0].load_factor: expected a number >= 1, got 0.5"},
        BadExercise{"[[aircraft]]\nid = 1\ntrim = 1\n", 5,
                    "aircraft[0].trim: expected true or false, got 1"},

        // [[aircraft]] controls and what it announces
        BadExercise{"[[aircraft]]\nid = 1\ncontrols = \"maneuver.csv\"\n", 5,
                    "aircraft[0].controls: expected a controls file only for a piloted aircraft "
                    "(status 0), got status 1"},
        BadExercise{"[[aircraft]]\nid = 1\nstatus = 0\ncontrols = \"nope.csv\"\n", 6,
                    "aircraft[0].controls: expected a controls CSV file, got \"nope.csv\" (no "
                    "such file"},
        BadExercise{"[[aircraft]]\nid = 1\nentity_type = \"1.2.x\"\n", 5,
                    "aircraft[0].entity_type: expected"},
        BadExercise{"[[aircraft]]\nid = 1\nforce_id = 256\n", 5,
                    "aircraft[0].force_id: expected an integer in 0..255, got 256"},
        BadExercise{"[[aircraft]]\nid = 1\nmarking = \"ABCDEFGHIJKL\"\n", 5,
                    "aircraft[0].marking: expected at most 11 printable ASCII characters"},
        BadExercise{"[[aircraft]]\nid = 1\nmarking = \"caf\xC3\xA9\"\n", 5, "printable ASCII"},
        BadExercise{"[[aircraft]]\nid = 1\ndr_algorithm = \"RVX\"\n", 5,
                    "aircraft[0].dr_algorithm: expected STATIC, FPW, RPW, RVW, FVW, FPB, RPB, RVB "
                    "or FVB, got \"RVX\""},

        // [network]
        BadExercise{"[network]\nport = 0\n", 4,
                    "network.port: expected an integer in 1..65535, got 0"},
        BadExercise{"[network]\nport = 65536\n", 4, "got 65536"},
        BadExercise{"[network]\nport = \"3000\"\n", 4, "got \"3000\""},
        BadExercise{"[network]\nmode = \"anycast\"\n", 4,
                    "network.mode: expected \"multicast\", \"broadcast\" or \"unicast\", got "
                    "\"anycast\""},
        BadExercise{"[network]\nmode = \"unicast\"\n", 3,
                    "network.peers: expected at least one \"address:port\" with mode = "
                    "\"unicast\", got none"},
        BadExercise{"[network]\npeers = [\"127.0.0.1:3001\"]\n", 4,
                    "network.peers: expected no peers unless mode = \"unicast\""},
        BadExercise{"[network]\nmode = \"unicast\"\npeers = [\"127.0.0.1:3001\", \"localhost\"]\n",
                    5,
                    "network.peers[1]: expected \"address:port\" with a port in 1..65535, got "
                    "\"localhost\""},
        BadExercise{"[network]\nmode = \"unicast\"\npeers = [\":3001\"]\n", 5, "got \":3001\""},
        BadExercise{"[network]\nmode = \"unicast\"\npeers = [\"127.0.0.1:0\"]\n", 5,
                    "network.peers[0]: expected \"address:port\" with a port in 1..65535, got "
                    "\"127.0.0.1:0\""},
        BadExercise{"[network]\nmode = \"unicast\"\npeers = [\"127.0.0.1:65536\"]\n", 5,
                    "got \"127.0.0.1:65536\""},
        BadExercise{"[network]\nmode = \"unicast\"\npeers = [\"127.0.0.1:30x\"]\n", 5,
                    "got \"127.0.0.1:30x\""},
        BadExercise{"[network]\ngroup = \"\"\n", 4, "network.group: expected an address"},
        // [network.area_of_interest]
        BadExercise{"[network.area_of_interest]\ncell_m = 0\n", 4,
                    "network.area_of_interest.cell_m: expected a number > 0"},
        BadExercise{"[network.area_of_interest]\nradius_m = -1\n", 4,
                    "network.area_of_interest.radius_m: expected a number >= 0"},
        BadExercise{"[network.area_of_interest]\ngroups = \"239.2.0.1/16\"\n", 4,
                    "network.area_of_interest.groups: expected a block of multicast groups"},
        BadExercise{"[network.area_of_interest]\ngroups = \"10.2.0.0/16\"\n", 4, "got \"10.2"},
        BadExercise{"[network.area_of_interest]\ngroups = \"224.0.0.0/16\"\n", 4,
                    "above 224.0.0.255"},
        BadExercise{"[network.area_of_interest]\ngroups = \"239.2.0.0\"\n", 4, "a.b.c.d/n"},
        BadExercise{"[network.area_of_interest]\ngroups = \"239.0.0.0/8\"\n", 4,
                    "network.area_of_interest.groups: expected a block without the exercise's "
                    "group 239.1.2.3"},
        BadExercise{"[network]\nmode = \"broadcast\"\n[network.area_of_interest]\n", 5,
                    "network.area_of_interest: expected mode = \"multicast\""},
        BadExercise{"[network.area_of_interest]\ncells = 3\n", 4,
                    "network.area_of_interest.cells: unknown key"},
        BadExercise{"[network]\nttl = 256\n", 4, "network.ttl: expected an integer in 0..255"},
        BadExercise{"[network]\nloop = \"yes\"\n", 4, "network.loop: expected true or false"},
        BadExercise{"[network]\nexercise_id = 0\n", 4,
                    "network.exercise_id: expected an integer in 1..255"},
        BadExercise{"[network]\nsite = 65535\n", 4,
                    "network.site: expected an integer in 1..65533"},
        // 65534 (0xFFFE) asks for an assigned number: no site of its own
        BadExercise{"[network]\nsite = 65534\n", 4,
                    "network.site: expected an integer in 1..65533, got 65534"},
        BadExercise{"[network]\napplication = 65534\n", 4,
                    "network.application: expected an integer in 1..65533, got 65534"},
        BadExercise{"[[aircraft]]\nid = 65534\n", 4,
                    "aircraft[0].id: expected an integer in 1..65533, got 65534"},
        BadExercise{"[network]\napplication = 0\n", 4,
                    "network.application: expected an integer in 1..65533"},
        BadExercise{"[network]\ndis_version = 5\n", 4,
                    "network.dis_version: expected an integer in 6..7, got 5"},
        BadExercise{"[network]\nentity_limit = -1\n", 4,
                    "network.entity_limit: expected an integer in 0..1000000, got -1"},
        // a trillion entities cannot be allocated: the key and its range, not an allocator's text
        BadExercise{"[network]\nentity_limit = 1000000000000\n", 4,
                    "network.entity_limit: expected an integer in 0..1000000, got 1000000000000"},
        BadExercise{"[network]\nentity_limit = 1e12\n", 4,
                    "network.entity_limit: expected an integer in 0..1000000, got 1e+12"},
        BadExercise{"[network]\nentity_limit = 1000001\n", 4, "got 1000001"},
        BadExercise{"[network]\nreceive_buffer_bytes = 0\n", 4, "network.receive_buffer_bytes"},
        BadExercise{"[network]\ndr_algorithm = \"dead\"\n", 4,
                    "network.dr_algorithm: expected STATIC"},
        BadExercise{"[network]\nheartbeat_s = -5\n", 4,
                    "network.heartbeat_s: expected a number >= 0, got -5"},
        BadExercise{"[network]\nposition_threshold_m = -0.1\n", 4, "network.position_threshold_m"},
        BadExercise{"[network]\norientation_threshold_deg = -1\n", 4,
                    "network.orientation_threshold_deg"},
        BadExercise{"[network]\nrate_change_threshold_dps = -1\n", 4,
                    "network.rate_change_threshold_dps"},
        BadExercise{"[network]\nfixed_rate_hz = -60\n", 4, "network.fixed_rate_hz"}));

TEST_F(ExerciseTest, EveryIntegerKeyOfNetworkNamesItsRangeForHugeAndNegativeValues) {
  // each integer key of [network], its range as the message words it
  const std::vector<std::pair<std::string, std::string>> keys = {
      {"port", "1..65535"},           {"ttl", "0..255"},
      {"exercise_id", "1..255"},      {"site", "1..65533"},
      {"application", "1..65533"},    {"dis_version", "6..7"},
      {"entity_limit", "0..1000000"}, {"receive_buffer_bytes", "1..2147483647"}};
  for (const auto& [key, range] : keys) {
    for (const std::string value : {"1000000000000", "-1", "9223372036854775807", "1e12"}) {
      const auto path = exercise("[network]\n" + key + " = " + value + "\n");
      const std::string shown = value == "1e12" ? "1e+12" : value;
      expect_error(parse_error_of([&] { load_exercise(path); }), path, 4,
                   {"network." + key + ": expected an integer in " + range + ", got " + shown});
    }
  }
}

TEST_F(ExerciseTest, MissingAircraftFile) {
  const auto path =
      write("ex.toml", "[exercise]\naircraft_files = [\n  \"aircraft/a4.dat\",\n  \"nope.dat\"]\n");
  expect_error(parse_error_of([&] { load_exercise(path); }), path, 4,
               {"exercise.aircraft_files[1]: expected an aircraft data file, got \"nope.dat\""});
  const auto single = write("single.toml", "[exercise]\naircraft_files = \"aircraft/a4.dat\"\n");
  expect_error(parse_error_of([&] { load_exercise(single); }), single, 2,
               {"exercise.aircraft_files: expected an array of strings, got \"aircraft/a4.dat\""});
}

TEST_F(ExerciseTest, TopLevelKindsChecked) {
  const auto table_as_value = write("a.toml", "exercise = 3\n");
  expect_error(parse_error_of([&] { load_exercise(table_as_value); }), table_as_value, 1,
               {"exercise: expected a table [exercise], got 3"});
  const auto array_as_table = write("b.toml", "[aircraft]\nid = 1\n");
  expect_error(parse_error_of([&] { load_exercise(array_as_table); }), array_as_table, 1,
               {"aircraft: expected an array of tables [[aircraft]], got a table"});
}

// every shipped aircraft file and exercise loads, without warnings
// the nine names of the standard (IEEE 1278.1 Table 46, as the wire numbers them), in any case
TEST(DrAlgorithmNames, ParsedInAnyCaseBackToTheirWireNumbers) {
  const std::array<std::string, 9> standard = {"STATIC", "FPW", "RPW", "RVW", "FVW",
                                               "FPB",    "RPB", "RVB", "FVB"};
  for (std::size_t k = 0; k < standard.size(); ++k) {
    const auto wire = static_cast<dyn::DrAlgorithm>(k + 1);
    EXPECT_EQ(dyn::to_string(wire), standard[k]);
    EXPECT_EQ(parse_dr_algorithm(standard[k]), wire);
    std::string lower = standard[k];
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    EXPECT_EQ(parse_dr_algorithm(lower), wire);
  }
  EXPECT_EQ(parse_dr_algorithm("RVBX"), std::nullopt);
  EXPECT_EQ(parse_dr_algorithm(""), std::nullopt);
  EXPECT_EQ(parse_dr_algorithm("unknown"), std::nullopt);
}

TEST(ShippedFilesTest, AllLoad) {
  const std::filesystem::path root = DISNODE_SOURCE_DIR;
  int count = 0;
  for (const auto& folder : {root / "config/aircraft", root / "config/exercises"}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      const auto& path = entry.path();
      SCOPED_TRACE(path.string());
      if (path.extension() == ".csv") {
        EXPECT_FALSE(load_controls(path).steps().empty());
        ++count;
        continue;
      }
      const Exercise e = load_exercise(path);
      EXPECT_TRUE(e.warnings.empty());
      EXPECT_FALSE(e.aircraft.empty());
      for (const AircraftSetup& a : e.aircraft) {
        EXPECT_NE(a.entity_type, kDefaultEntityType) << "aircraft " << a.initial.id;
        if (!a.controls_path.empty()) {
          EXPECT_NO_THROW(load_controls(a.controls_path));
        }
      }
      ++count;
    }
  }
  EXPECT_GE(count, 6);  // three aircraft files, two exercises, one schedule
}

TEST(ShippedFilesTest, MixedFliesSeveralTypes) {
  const Exercise e =
      load_exercise(std::filesystem::path(DISNODE_SOURCE_DIR) / "config/exercises/mixed.toml");
  std::vector<int> types;
  int piloted = 0;
  for (const AircraftSetup& a : e.aircraft) {
    types.push_back(a.initial.type);
    piloted += a.initial.status == dyn::FlightStatus::piloted;
  }
  std::sort(types.begin(), types.end());
  types.erase(std::unique(types.begin(), types.end()), types.end());
  EXPECT_GE(types.size(), 3u);
  EXPECT_EQ(piloted, 1);
}

}  // namespace
}  // namespace disnode::config
