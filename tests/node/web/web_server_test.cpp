// Tests of the web seat's pieces that need no browser (node/web_server.hpp, the live controls of
// node/local_flight.hpp); tests/integration/web_test.py and web_browser_test.py serve it.

#include "node/web/web_server.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include "config/exercise.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"
#include "node/web/web_world.hpp"

namespace disnode::node {
namespace {

WebOptions parsed(const std::string& text) {
  WebOptions o;
  parse_web_address(text, o);
  return o;
}

TEST(WebAddress, PortAloneIsLoopback) {
  const WebOptions o = parsed("8080");
  EXPECT_EQ(o.address, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  const WebOptions any = parsed("0.0.0.0:1");
  EXPECT_EQ(any.address, "0.0.0.0");
  EXPECT_EQ(any.port, 1);
}

TEST(WebAddress, RefusesWhatIsNoAddressAndPort) {
  for (const std::string bad : {"", ":", "0", "65536", "127.0.0.1:", "127.0.0.1:0", "x:80", "80x",
                                "1.2.3:80", "256.1.1.1:80", "::1:80", "127.0.0.1:-5"}) {
    try {
      parsed(bad);
      ADD_FAILURE() << "'" << bad << "' was taken";
    } catch (const UsageError& e) {
      EXPECT_EQ(
          std::string(e.what()),
          "--web: expected [ADDRESS:]PORT, an IPv4 address and a port 1..65535, got '" + bad + "'");
    }
  }
}

TEST(WebAccess, BeyondLoopbackOnlyWithAToken) {
  WebOptions o = parsed("0.0.0.0:8080");
  EXPECT_THROW(check_web_access(o), UsageError);
  o.token = "";
  EXPECT_THROW(check_web_access(o), UsageError);
  o.token = "secret";
  EXPECT_NO_THROW(check_web_access(o));
  EXPECT_NO_THROW(check_web_access(parsed("8080")));
}

TEST(WebToken, FromTheOptionTheFileOrTheEnvironmentInThatOrder) {
  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "disnode_web_token.txt";
  std::ofstream(file) << "fromfile  \nsecond line\n";
  EXPECT_EQ(web_token_from(std::string("flag"), std::nullopt, "env"), "flag");
  EXPECT_EQ(web_token_from(std::nullopt, file, "env"), "fromfile");
  EXPECT_EQ(web_token_from(std::nullopt, std::nullopt, "env"), "env");
  EXPECT_EQ(web_token_from(std::nullopt, std::nullopt, nullptr), std::nullopt);
  EXPECT_THROW(web_token_from(std::string("flag"), file, nullptr), UsageError);
  EXPECT_THROW(web_token_from(std::nullopt, std::nullopt, ""), UsageError);
}

TEST(WebToken, RefusesAFileThatHoldsNoTokenOrIsNoRegularFile) {
  const std::filesystem::path dir = ::testing::TempDir();
  std::ofstream(dir / "disnode_empty_token.txt") << "\n";
  std::ofstream(dir / "disnode_big_token.txt") << std::string(kMaxTokenFileBytes + 1, 'x');
  for (const std::filesystem::path& bad :
       {dir / "disnode_empty_token.txt", dir / "disnode_big_token.txt", dir,
        dir / "disnode_no_such_token.txt", std::filesystem::path("/dev/zero")}) {
    try {
      web_token_from(std::nullopt, bad, nullptr);
      ADD_FAILURE() << bad << " taken";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--web-token-file"), std::string::npos) << e.what();
    }
  }
}

TEST(WebToken, BearerSchemeInAnyCaseTheTokenExactly) {
  for (const char* good : {"Bearer s3cret", "bearer s3cret", "BEARER s3cret", "Bearer  s3cret "})
    EXPECT_TRUE(bearer_carries(good, "s3cret")) << good;
  for (const char* bad : {"Bearer S3CRET", "Bearer s3cre", "Bearer", "Bearers3cret", "Basic s3cret",
                          "s3cret", "", "Bearer s3cret2"})
    EXPECT_FALSE(bearer_carries(bad, "s3cret")) << bad;
}

TEST(WebHost, OnlyTheBoundAddressLocalhostAndListedNames) {
  const std::vector<std::string> names = {"seat.example"};
  for (const char* good : {"127.0.0.1:8080", "127.0.0.1", "localhost:8080", "LOCALHOST",
                           "seat.example:8080", "Seat.Example"})
    EXPECT_TRUE(host_accepted(good, "127.0.0.1", 8080, names)) << good;
  for (const char* bad : {"attacker.example:8080", "attacker.example", "127.0.0.1:8081",
                          "localhost:80", "", ":8080", "127.0.0.2:8080", "seat.example.evil:8080"})
    EXPECT_FALSE(host_accepted(bad, "127.0.0.1", 8080, names)) << bad;
  // served on every address: the one the client reached
  EXPECT_TRUE(host_accepted("192.0.2.7:8080", "192.0.2.7", 8080, {}));
}

TEST(WebOrigin, OnlyTheSeatsOwnAndListedOrigins) {
  const std::vector<std::string> origins = {"http://console.example:3000"};
  const auto accepted = [&](std::string_view origin) {
    return origin_accepted(origin, true, "127.0.0.1", 8080, {}, origins);
  };
  EXPECT_TRUE(origin_accepted("", false, "127.0.0.1", 8080, {}, origins));  // none sent
  for (const char* good :
       {"http://127.0.0.1:8080", "http://localhost:8080", "http://console.example:3000"})
    EXPECT_TRUE(accepted(good)) << good;
  for (const char* bad : {"http://evil.example", "null", "", "https://127.0.0.1:8080",
                          "http://127.0.0.1:8081", "http://127.0.0.1:8080/x", "file://",
                          "http://console.example:3001", "http://evil.example:8080"})
    EXPECT_FALSE(accepted(bad)) << bad;
}

TEST(WebWorld, HeadingsFrom0To360AsTheHudShows) {
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(heading_0_360_deg(0), 0, kTol);
  EXPECT_NEAR(heading_0_360_deg(-std::numbers::pi / 2), 270, kTol);
  EXPECT_NEAR(heading_0_360_deg(std::numbers::pi / 2), 90, kTol);
  EXPECT_NEAR(heading_0_360_deg(-1e-9), 360 - 1e-9 * 180 / std::numbers::pi, 1e-9);
  for (double psi = -4; psi <= 4; psi += 0.01) {
    const double h = heading_0_360_deg(psi);
    EXPECT_TRUE(h >= 0 && h < 360) << psi;
  }
}

// a world of one local aircraft at the origin and remote ones east of it, entity k at k km
SeatSnapshot world_of(std::size_t remote) {
  SeatSnapshot w;
  for (std::size_t k = 0; k <= remote; ++k) {
    render::EntitySnapshot e;
    e.id = k + 100;
    e.position_ned_m = Eigen::Vector3d(0, 1000.0 * static_cast<double>(remote - k), -1000);
    w.scene.entities.push_back(e);
    EntityFacts facts;
    facts.local = k == remote;
    w.facts.push_back(facts);
  }
  return w;
}

TEST(WebWorld, AnUpdateShowsTheLocalTheSelectedThenTheNearest) {
  const SeatSnapshot w = world_of(10);  // index 10 is local, index 9 nearest, index 0 farthest
  EXPECT_EQ(entities_shown(w, {}, 4), (std::vector<std::size_t>{10, 9, 8, 7}));
  EXPECT_EQ(entities_shown(w, {100}, 4), (std::vector<std::size_t>{0, 10, 9, 8}));
  EXPECT_EQ(entities_shown(w, {}, 100).size(), 11u);
  EXPECT_EQ(entities_shown(w, {}, 1), (std::vector<std::size_t>{10}));
}

TEST(WebWorld, EachEntityHasItsDamageTheHudsAircraftItsWeaponsLeft) {
  SeatSnapshot w = world_of(2);  // index 2 is local (id 102), the HUD's, with a gun only
  w.scene.camera.piloted_id = 102;
  w.scene.hud.gun_rounds = 180;
  w.scene.entities[0].damage = 3;
  w.scene.entities[1].shape = render::Shape::missile;
  const Json list = entities_json(w, dyn::TangentPlane(dyn::Geodetic{}), {0, 1, 2});
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0]["damage"], 3);
  EXPECT_EQ(list[2]["damage"], 0);
  EXPECT_EQ(list[1]["missile"], true);
  EXPECT_EQ(list[0]["missile"], false);
  EXPECT_EQ(list[2]["rounds_left"], 180);
  EXPECT_TRUE(list[2]["missiles_left"].is_null());  // none carried
  EXPECT_FALSE(list[0].contains("rounds_left") || list[0].contains("missiles_left"));
}

TEST(WebWorld, ExplosionsWithWhereAndHowLongAgo) {
  SeatSnapshot w = world_of(0);
  EXPECT_EQ(explosions_json(w), Json::array());
  w.scene.explosions.push_back(
      {.position_ned_m = Eigen::Vector3d(100, -50, -900), .age_s = 0.5, .radius_m = 12});
  const Json list = explosions_json(w);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["position_ned_m"], (Json{100.0, -50.0, -900.0}));
  EXPECT_EQ(list[0]["age_s"], 0.5);
  EXPECT_EQ(list[0]["radius_m"], 12.0);
}

// A whole world of `count` entities scattered over 100 km square (seeded): the first a local
// aircraft, every seventh a missile, site 3 application 1 entity k + 1 marked "CROWD k + 1"; each
// place as WorldView makes it.
SeatSnapshot scattered_world(std::size_t count, unsigned seed) {
  std::mt19937 draw(seed);
  std::uniform_real_distribution<double> across(-50e3, 50e3), height(-6000, -500);
  SeatSnapshot w;
  w.unix_s = 1.8e9 + 0.25;
  for (std::size_t k = 0; k < count; ++k) {
    render::EntitySnapshot e;
    e.id = k + 1;
    e.position_ned_m = Eigen::Vector3d(across(draw), across(draw), height(draw));
    e.force_id = static_cast<std::uint8_t>(k % 4);
    e.shape = k % 7 == 6 ? render::Shape::missile : render::Shape::small_jet;
    EntityFacts f;
    f.id = {3, 1, static_cast<std::uint16_t>(k + 1)};
    f.marking.assign("CROWD " + std::to_string(k + 1));
    f.local = k == 0;
    if (k == 0) f.aircraft = 0;
    w.places.push_back({.id = f.id,
                        .force_id = e.force_id,
                        .local = f.local,
                        .missile = e.shape == render::Shape::missile,
                        .north_m = static_cast<float>(e.position_ned_m.x()),
                        .east_m = static_cast<float>(e.position_ned_m.y()),
                        .down_m = static_cast<float>(e.position_ned_m.z())});
    w.scene.entities.push_back(e);
    w.facts.push_back(f);
  }
  return w;
}

// unsigned little-endian integer of `bytes` bytes at `at`, read byte by byte
std::uint64_t little_endian(const std::string& data, std::size_t at, std::size_t bytes) {
  std::uint64_t value = 0;
  for (std::size_t b = 0; b < bytes; ++b) {
    value |= std::uint64_t{static_cast<unsigned char>(data.at(at + b))} << (8 * b);
  }
  return value;
}

TEST(WebMap, TheBytesReadBackAreEveryEntitysPlace) {
  for (const std::size_t n : {0u, 1u, 13u, 1000u}) {
    const SeatSnapshot w = scattered_world(n, 7);
    const std::string bytes = map_bytes(w);
    ASSERT_EQ(bytes.size(), 16 + 20 * n);
    EXPECT_EQ(bytes.substr(0, 4), "DMAP");
    EXPECT_EQ(little_endian(bytes, 4, 4), n);
    EXPECT_EQ(std::bit_cast<double>(little_endian(bytes, 8, 8)), w.unix_s);
    // columns of n: three float32, three uint16, two uint8
    const auto f32 = [&](std::size_t column, std::size_t k) {
      return std::bit_cast<float>(
          static_cast<std::uint32_t>(little_endian(bytes, 16 + 4 * (column * n + k), 4)));
    };
    const auto u16 = [&](std::size_t column, std::size_t k) {
      return little_endian(bytes, 16 + 12 * n + 2 * (column * n + k), 2);
    };
    const auto u8 = [&](std::size_t column, std::size_t k) {
      return little_endian(bytes, 16 + 18 * n + column * n + k, 1);
    };
    for (std::size_t k = 0; k < n; ++k) {
      const render::EntitySnapshot& e = w.scene.entities[k];
      const EntityFacts& f = w.facts[k];
      EXPECT_EQ(f32(0, k), static_cast<float>(e.position_ned_m.x()));
      EXPECT_EQ(f32(1, k), static_cast<float>(e.position_ned_m.y()));
      EXPECT_EQ(f32(2, k), static_cast<float>(e.position_ned_m.z()));
      EXPECT_EQ(u16(0, k), f.id.site);
      EXPECT_EQ(u16(1, k), f.id.application);
      EXPECT_EQ(u16(2, k), f.id.entity);
      EXPECT_EQ(u8(0, k), e.force_id);
      EXPECT_EQ(u8(1, k), (f.local ? 1u : 0u) | (e.shape == render::Shape::missile ? 2u : 0u));
    }
  }
}

// the `count` of `indices` nearest `point`, by picking the nearest left again and again (of two as
// near, the first)
std::vector<std::size_t> nearest_by_picking(const SeatSnapshot& w, std::vector<std::size_t> left,
                                            const Eigen::Vector3d& point, std::size_t count) {
  std::vector<std::size_t> picked;
  while (picked.size() < count && !left.empty()) {
    auto best = left.begin();
    for (auto it = left.begin(); it != left.end(); ++it) {
      if ((w.scene.entities[*it].position_ned_m - point).norm() <
          (w.scene.entities[*best].position_ned_m - point).norm()) {
        best = it;
      }
    }
    picked.push_back(*best);
    left.erase(best);
  }
  return picked;
}

TEST(WebEntities, NearAreTheNearestFirstOfThemAll) {
  const SeatSnapshot w = scattered_world(500, 11);
  const Eigen::Vector3d aircraft = w.scene.entities[0].position_ned_m;
  const Eigen::Vector3d point(-20e3, 35e3, -2000);
  for (const std::size_t count : {0u, 1u, 7u, 200u, 500u, 600u}) {
    EntityQuery q;
    q.near = count;
    EXPECT_EQ(entities_listed(w, q), nearest_by_picking(w, all_entities(w), aircraft, count))
        << count;
    q.at = point;
    EXPECT_EQ(entities_listed(w, q), nearest_by_picking(w, all_entities(w), point, count)) << count;
  }
  // then a page of them
  EntityQuery q;
  q.near = 50;
  q.offset = 10;
  q.limit = 5;
  const std::vector<std::size_t> all = nearest_by_picking(w, all_entities(w), aircraft, 50);
  EXPECT_EQ(entities_listed(w, q), std::vector<std::size_t>(all.begin() + 10, all.begin() + 15));
  EXPECT_EQ(first_aircraft_ned_m(w), aircraft);
  EXPECT_EQ(first_aircraft_ned_m(scattered_world(0, 1)), Eigen::Vector3d::Zero());
}

TEST(WebEntities, SearchFindsMarkingsAndIdsInAnyCase) {
  SeatSnapshot w = scattered_world(130, 3);
  w.facts[5].marking.assign("Bandit 2");
  const auto listed = [&](const std::string& text, std::optional<std::size_t> near = {}) {
    EntityQuery q;
    q.search = text;
    q.near = near;
    return entities_listed(w, q);
  };
  // `list` and then first..last
  const auto from = [](std::size_t first, std::size_t last, std::vector<std::size_t> list) {
    for (std::size_t k = first; k <= last; ++k) list.push_back(k);
    return list;
  };
  // "CROWD 12" and "CROWD 120" to "CROWD 129", in the world's order
  const std::vector<std::size_t> twelves = from(119, 128, {11});
  EXPECT_EQ(listed("crowd 12"), twelves);
  EXPECT_EQ(listed("CrOwD 12"), twelves);
  EXPECT_EQ(listed("BANDIT"), std::vector<std::size_t>{5});
  // "CROWD 6" is "Bandit 2" now: "CROWD 60" to "CROWD 69"; IDs 3:1:7 and 3:1:70 to 3:1:79
  EXPECT_EQ(listed("crowd 6"), from(59, 68, {}));
  EXPECT_EQ(listed("3:1:7"), from(69, 78, {6}));
  EXPECT_TRUE(listed("nobody").empty());
  // of those found, the nearest first
  const std::vector<std::size_t> found = listed("crowd 1");
  EXPECT_EQ(listed("crowd 1", 3),
            nearest_by_picking(w, found, w.scene.entities[0].position_ned_m, 3));
}

TEST(WebQuery, PercentEncodingUndone) {
  EXPECT_EQ(percent_decoded("CROWD%2012"), "CROWD 12");
  EXPECT_EQ(percent_decoded("a+b"), "a b");
  EXPECT_EQ(percent_decoded("%4a%4A%3a"), "JJ:");
  EXPECT_EQ(percent_decoded("-20000%2C35000%2c-2000"), "-20000,35000,-2000");
  EXPECT_EQ(percent_decoded(""), "");
  for (const char* bad : {"%", "%4", "a%zz", "%g0"}) EXPECT_EQ(percent_decoded(bad), std::nullopt);
}

TEST(LiveControls, ReplaceTheScheduleUntilClearedThenTheScheduleIsBack) {
  const config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  LocalFlight scheduled(exercise, dyn::OrientationMethod::quaternion);
  const double t_s = 6.0;  // inside maneuver.csv's first pulse: the schedule is not the trim
  scheduled.apply_controls(t_s);
  const dyn::Controls schedule = scheduled.fleet().controls(0);
  ASSERT_NE(schedule.elevator, flight.trim_controls(0).elevator);

  const dyn::Controls live{.elevator = -0.4, .aileron = 0.25, .rudder = -0.1, .throttle = 0.9};
  flight.set_live_controls(0, live);
  flight.apply_controls(t_s);
  const dyn::Controls flown = flight.fleet().controls(0);
  EXPECT_EQ(flown.elevator, live.elevator);
  EXPECT_EQ(flown.aileron, live.aileron);
  EXPECT_EQ(flown.rudder, live.rudder);
  EXPECT_EQ(flown.throttle, live.throttle);

  flight.set_live_controls(0, std::nullopt);
  flight.apply_controls(t_s);
  EXPECT_EQ(flight.fleet().controls(0).elevator, schedule.elevator);
  EXPECT_EQ(flight.fleet().controls(0).throttle, schedule.throttle);
}

TEST(LiveControls, WithoutAScheduleTheAircraftHoldsItsTrimAgain) {
  config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  exercise.aircraft[0].controls_path.clear();
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  flight.set_live_controls(
      0, dyn::Controls{.elevator = 0.5, .aileron = 0, .rudder = 0, .throttle = 0.1});
  flight.apply_controls(1.0);
  EXPECT_EQ(flight.fleet().controls(0).elevator, 0.5);
  flight.set_live_controls(0, std::nullopt);
  flight.apply_controls(2.0);
  EXPECT_EQ(flight.fleet().controls(0).elevator, flight.trim_controls(0).elevator);
  EXPECT_EQ(flight.fleet().controls(0).throttle, flight.trim_controls(0).throttle);
}

}  // namespace
}  // namespace disnode::node
