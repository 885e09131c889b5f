// Tests of config/exercise_writer.hpp: an exercise rewritten with other network settings, loaded
// from another folder, is the exercise it was written from with those settings, bit for bit.

#include "config/exercise_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "config/exercise.hpp"
#include "tests/config/test_files.hpp"

namespace disnode::config {
namespace {

namespace fs = std::filesystem;

class ExerciseWriter : public testing::TempDirTest {
 protected:
  // a scenario in scenario/ naming ../aircraft/a4.dat and its controls beside it, with numbers
  // that have no short decimal form, an aircraft of its own DR algorithm and a [sweep] table
  fs::path scenario() {
    fs::create_directories(dir_ / "aircraft");
    fs::copy_file(DISNODE_SOURCE_DIR "/config/aircraft/a4.dat", dir_ / "aircraft/a4.dat");
    fs::create_directories(dir_ / "scenario");
    fs::copy_file(DISNODE_SOURCE_DIR "/config/exercises/maneuver.csv",
                  dir_ / "scenario/maneuver.csv");
    return write("scenario/s.toml",
                 "[exercise]\naircraft_files = [\"../aircraft/a4.dat\"]\n"
                 "origin = { latitude_deg = 10.1, longitude_deg = -20.3, altitude_m = 3.7 }\n"
                 "[network]\ngroup = \"239.4.5.6\"\nport = 4000\ndr_algorithm = \"RPW\"\n"
                 "[[aircraft]]\nid = 1\nstatus = 0\nposition_ned_m = [0.1, 0.2, -1000.3]\n"
                 "airspeed_mps = 150.7\ncontrols = \"maneuver.csv\"\ndr_algorithm = \"RVW\"\n"
                 "marking = \"ONE\"\n"
                 "[[aircraft]]\nid = 2\ntype = 4\nstatus = 1\n"
                 "position_ned_m = [100.1, -200.7, -2000.3]\nairspeed_mps = 180.3\n"
                 "bank_deg = 12.345678901234567\nforce_id = 2\nmarking = \"TWO\"\n"
                 "[sweep]\nduration_s = 10\nposition_threshold_m = [1.0, 2.0]\n");
  }

  // the text loaded from another folder
  Exercise loaded(const std::string& text) const {
    fs::create_directories(dir_ / "elsewhere");
    std::ofstream(dir_ / "elsewhere/live.toml") << text;
    return load_exercise(dir_ / "elsewhere/live.toml");
  }
};

void expect_same_network(const NetworkSettings& a, const NetworkSettings& b) {
  EXPECT_EQ(a.transport.mode, b.transport.mode);
  EXPECT_EQ(a.transport.group, b.transport.group);
  EXPECT_EQ(a.transport.port, b.transport.port);
  EXPECT_EQ(a.transport.interface, b.transport.interface);
  EXPECT_EQ(a.transport.ttl, b.transport.ttl);
  EXPECT_EQ(a.transport.loop, b.transport.loop);
  EXPECT_EQ(a.transport.peers, b.transport.peers);
  EXPECT_EQ(a.transport.receive_buffer_bytes, b.transport.receive_buffer_bytes);
  EXPECT_EQ(a.exercise_id, b.exercise_id);
  EXPECT_EQ(a.site, b.site);
  EXPECT_EQ(a.application, b.application);
  EXPECT_EQ(a.dis_version, b.dis_version);
  EXPECT_EQ(a.entity_limit, b.entity_limit);
  EXPECT_EQ(a.send_policy.algorithm, b.send_policy.algorithm);
  EXPECT_EQ(a.send_policy.position_threshold_m, b.send_policy.position_threshold_m);
  EXPECT_EQ(a.send_policy.orientation_threshold_deg, b.send_policy.orientation_threshold_deg);
  EXPECT_EQ(a.send_policy.rate_change_threshold_dps, b.send_policy.rate_change_threshold_dps);
  EXPECT_EQ(a.send_policy.heartbeat_s, b.send_policy.heartbeat_s);
  EXPECT_EQ(a.send_policy.fixed_rate_hz, b.send_policy.fixed_rate_hz);
}

// everything but the DR algorithms, exactly
void expect_same_aircraft(const Exercise& a, const Exercise& b) {
  EXPECT_EQ(a.origin.latitude_deg, b.origin.latitude_deg);
  EXPECT_EQ(a.origin.longitude_deg, b.origin.longitude_deg);
  EXPECT_EQ(a.origin.altitude_m, b.origin.altitude_m);
  ASSERT_EQ(a.specifications.size(), b.specifications.size());
  for (std::size_t i = 0; i < a.specifications.size(); ++i) {
    EXPECT_EQ(a.specifications[i].name, b.specifications[i].name);
    EXPECT_EQ(a.specifications[i].spec.type, b.specifications[i].spec.type);
    EXPECT_EQ(a.specifications[i].spec.mass_kg, b.specifications[i].spec.mass_kg);
  }
  ASSERT_EQ(a.aircraft.size(), b.aircraft.size());
  for (std::size_t i = 0; i < a.aircraft.size(); ++i) {
    const AircraftSetup &x = a.aircraft[i], &y = b.aircraft[i];
    EXPECT_EQ(x.initial.id, y.initial.id);
    EXPECT_EQ(x.initial.type, y.initial.type);
    EXPECT_EQ(x.initial.status, y.initial.status);
    EXPECT_EQ(x.initial.position_ned_m, y.initial.position_ned_m);
    EXPECT_EQ(x.initial.velocity_body_mps, y.initial.velocity_body_mps);
    EXPECT_EQ(x.initial.heading_rad, y.initial.heading_rad);
    EXPECT_EQ(x.initial.pitch_rad, y.initial.pitch_rad);
    EXPECT_EQ(x.initial.roll_rad, y.initial.roll_rad);
    EXPECT_EQ(x.initial.body_rates_rps, y.initial.body_rates_rps);
    EXPECT_EQ(x.initial.bank_rad, y.initial.bank_rad);
    EXPECT_EQ(x.initial.load_factor, y.initial.load_factor);
    EXPECT_EQ(x.initial.trim, y.initial.trim);
    EXPECT_EQ(x.controls_path, y.controls_path);
    EXPECT_EQ(x.entity_type, y.entity_type);
    EXPECT_EQ(x.force_id, y.force_id);
    EXPECT_EQ(x.marking, y.marking);
  }
}

TEST_F(ExerciseWriter, RewrittenAndLoadedIsTheExerciseWithTheNewNetwork) {
  const fs::path source = scenario();
  const Exercise original = load_exercise(source);
  ASSERT_TRUE(original.sweep);
  ASSERT_FALSE(original.aircraft[0].controls_path.empty());

  // another of every [network] key, in unicast to have peers
  NetworkSettings network = original.network;
  network.transport = {.mode = TransportMode::unicast,
                       .group = "239.7.8.9",
                       .port = 5001,
                       .interface = "127.0.0.2",
                       .ttl = 3,
                       .loop = false,
                       .peers = {"127.0.0.1:3001", "127.0.0.3:3002"},
                       .receive_buffer_bytes = 123457};
  network.exercise_id = 9;
  network.site = 7;
  network.application = 65533;
  network.dis_version = 6;
  network.entity_limit = 17;
  network.send_policy = {.algorithm = dyn::DrAlgorithm::fpw,
                         .position_threshold_m = 0.1 + 0.2,
                         .orientation_threshold_deg = 1.0 / 3.0,
                         .rate_change_threshold_dps = 0,
                         .heartbeat_s = 4.2,
                         .fixed_rate_hz = 0.7};

  const Exercise moved = loaded(rewritten_exercise(source, network, dyn::DrAlgorithm::fpw));
  EXPECT_FALSE(moved.sweep);
  expect_same_network(moved.network, network);
  expect_same_aircraft(moved, original);
  for (const AircraftSetup& a : moved.aircraft) EXPECT_EQ(a.dr_algorithm, dyn::DrAlgorithm::fpw);

  // without an algorithm each aircraft keeps its own, or takes [network]'s
  const Exercise kept = loaded(rewritten_exercise(source, original.network, std::nullopt));
  expect_same_network(kept.network, original.network);
  expect_same_aircraft(kept, original);
  EXPECT_EQ(kept.aircraft[0].dr_algorithm, dyn::DrAlgorithm::rvw);
  EXPECT_EQ(kept.aircraft[1].dr_algorithm, dyn::DrAlgorithm::rpw);
}

TEST_F(ExerciseWriter, ASourceThatDoesNotParseIsAParseErrorNamingIt) {
  const fs::path bad = write("bad.toml", "[exercise\n");
  const ParseError e =
      testing::parse_error_of([&] { rewritten_exercise(bad, NetworkSettings{}, std::nullopt); });
  EXPECT_EQ(e.file(), bad);
  EXPECT_EQ(e.line(), 1);
}

}  // namespace
}  // namespace disnode::config
