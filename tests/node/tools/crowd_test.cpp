// Tests of node/tools/crowd.hpp: the crowd the exercise's aircraft give way to, its spread and
// ranges, its seed, and that every one of its scripts can be flown (a fleet takes them all).

#include "node/tools/crowd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"

namespace disnode::node {
namespace {

config::Exercise crowd_of(std::size_t count, double area_km, std::uint64_t seed) {
  config::Exercise e = config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/node_a.toml");
  make_crowd(e, {.count = count, .area_km = area_km, .seed = seed});
  return e;
}

TEST(Crowd, ReplacesTheAircraftByScriptedOnesSpreadOverTheSquare) {
  const config::Exercise e = crowd_of(2000, 40, 1);
  ASSERT_EQ(e.aircraft.size(), 2000u);
  std::set<int> ids;
  int climbing = 0;
  for (const config::AircraftSetup& a : e.aircraft) {
    const dyn::InitialState& s = a.initial;
    ids.insert(s.id);
    EXPECT_NE(s.status, dyn::FlightStatus::piloted);
    EXPECT_LE(std::abs(s.position_ned_m.x()), 20000);
    EXPECT_LE(std::abs(s.position_ned_m.y()), 20000);
    EXPECT_GE(-s.position_ned_m.z(), 1000);
    EXPECT_LE(-s.position_ned_m.z(), 6000);
    EXPECT_GE(s.velocity_body_mps.x(), 120);
    EXPECT_LE(s.velocity_body_mps.x(), 250);
    EXPECT_LE(std::abs(s.bank_rad), 30 * std::acos(-1.0) / 180);
    EXPECT_EQ(a.marking, "CROWD " + std::to_string(s.id));
    EXPECT_EQ(a.entity_type, e.specifications[0].entity_type);
    climbing += s.status == dyn::FlightStatus::g_turn ? 1 : 0;
  }
  EXPECT_EQ(ids.size(), 2000u);
  EXPECT_EQ(*ids.begin(), 1);
  EXPECT_EQ(*ids.rbegin(), 2000);
  EXPECT_EQ(climbing, 1000);
  // spread, not bunched: each quadrant has about a quarter
  int north_east = 0;
  for (const config::AircraftSetup& a : e.aircraft) {
    north_east += a.initial.position_ned_m.x() > 0 && a.initial.position_ned_m.y() > 0 ? 1 : 0;
  }
  EXPECT_NEAR(north_east, 500, 75);
  // every script can be flown: a fleet takes them all (dyn::ScriptError otherwise)
  EXPECT_NO_THROW(LocalFlight(e, dyn::OrientationMethod::quaternion));
}

TEST(Crowd, TheSameSeedGivesTheSameCrowdAndAnotherAnother) {
  const config::Exercise a = crowd_of(50, 100, 7), b = crowd_of(50, 100, 7),
                         c = crowd_of(50, 100, 8);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(a.aircraft[k].initial.position_ned_m, b.aircraft[k].initial.position_ned_m);
    EXPECT_EQ(a.aircraft[k].initial.heading_rad, b.aircraft[k].initial.heading_rad);
  }
  EXPECT_NE(a.aircraft[0].initial.position_ned_m, c.aircraft[0].initial.position_ned_m);
}

TEST(Crowd, AppendedItIsNumberedOnAndPastTheEntityNumbersInTheNextApplications) {
  config::Exercise e = config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/node_a.toml");
  const std::size_t own = e.aircraft.size();
  int last = 0;
  for (const config::AircraftSetup& a : e.aircraft) last = std::max(last, a.initial.id);
  append_crowd(e, {.count = 70000, .area_km = 100, .seed = 2});
  ASSERT_EQ(e.aircraft.size(), own + 70000);
  EXPECT_EQ(e.aircraft[own].initial.id, last + 1);
  EXPECT_EQ(e.aircraft.back().initial.id, last + 70000);
  EXPECT_EQ(e.aircraft[own].marking, "CROWD 1");
  // the same crowd as `disnode crowd`'s, after the exercise's own aircraft
  const config::Exercise alone = crowd_of(70000, 100, 2);
  EXPECT_EQ(e.aircraft.back().initial.position_ned_m, alone.aircraft.back().initial.position_ned_m);

  // every id a DIS entity id of its own, and back: 65533 entity numbers an application
  config::NetworkSettings network;
  network.site = 3;
  network.application = 7;
  std::set<std::tuple<int, int, int>> seen;
  for (const int id : {1, 2, 65533, 65534, 65535, 131066, 131067, 1000000}) {
    const pdu::EntityId d = aircraft_entity_id(network, id);
    EXPECT_EQ(d.site, 3);
    EXPECT_GE(d.entity, pdu::kMinIdNumber) << id;
    EXPECT_LE(d.entity, pdu::kMaxIdNumber) << id;
    EXPECT_EQ(aircraft_id(network, d), id);
    EXPECT_TRUE(seen.insert({d.site, d.application, d.entity}).second) << id;
  }
  EXPECT_EQ(aircraft_entity_id(network, 65533).application, 7);
  EXPECT_EQ(aircraft_entity_id(network, 65534).application, 8);
  EXPECT_EQ(aircraft_entity_id(network, 65534).entity, 1);
}

TEST(Crowd, AnExerciseWithoutASpecificationIsRefused) {
  config::Exercise e = config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/node_a.toml");
  e.specifications.clear();
  EXPECT_THROW(make_crowd(e, {}), UsageError);
}

}  // namespace
}  // namespace disnode::node
