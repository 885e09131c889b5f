// A node's frames and summary, driven directly (no event loop): summary.json is strict JSON
// whatever peers report, and what it counts matches what was sent to it. Loopback only:
// interface 127.0.0.1, TTL 0.

#include "node/live/node.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "config/exercise.hpp"
#include "dynamics/geodesy.hpp"
#include "node/web/web_server.hpp"
#include "node/web/web_world.hpp"
#include "pdu/timestamp.hpp"
#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

using disnode::testing::own_group;
using disnode::testing::own_port;

constexpr double kFirstFrameUnixS = 1.8e9;
constexpr auto kReadableWait = std::chrono::milliseconds(500);

// The node's log lines, captured while it lives.
class CapturedLog {
 public:
  CapturedLog() : previous_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::make_shared<spdlog::logger>(
        "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(text_)));
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
  std::shared_ptr<spdlog::logger> previous_;
};

// An exercise with no aircraft of its own (a listener) on this process's group k and port k - 1.
config::Exercise listener_on(int k) {
  config::Exercise exercise;
  exercise.network.transport.group = own_group(k);
  exercise.network.transport.port = own_port(k - 1);
  return exercise;
}

// A peer's transport on the exercise's group and port; it hears itself on lo, which its
// smallest receive buffer drops cheaply.
TransportSettings peer_of(const config::Exercise& exercise) {
  TransportSettings settings;
  settings.group = exercise.network.transport.group;
  settings.port = exercise.network.transport.port;
  settings.receive_buffer_bytes = 1;
  return settings;
}

// An encoded ESPDU of `id` stamped at unix_s (absolute), at ECEF (x_m, 0, 0).
std::vector<std::byte> espdu(const pdu::EntityId& id, double unix_s, bool deactivated = false,
                             double x_m = 0) {
  pdu::EntityState pdu;
  pdu.entity_id = id;
  pdu.location_ecef_m = {x_m, 0.0, 0.0};
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  if (deactivated) pdu.appearance |= dis::kAppearanceDeactivated;
  std::vector<std::byte> bytes(pdu::kEntityStateSize);
  pdu::encode_entity_state(pdu, bytes);
  return bytes;
}

// Takes what the network brings until the node has taken `datagrams` in all (or nothing more
// comes).
void take_until(Node& node, std::uint64_t datagrams) {
  const auto taken = [&] {
    const NodeCounters& c = node.counters();
    return c.pdus_received + c.identity_conflicts + c.bad_entity_ids + c.own;
  };
  while (taken() < datagrams && node.transport().wait_readable(kReadableWait)) {
    node.take_waiting();
  }
}

// The sum over the lines matching `line` of their "(N more since the last report)", plus one per
// line, plus the "N more "KIND" lines not logged" at the end: every event the lines stand for.
std::uint64_t events_told(const std::string& text, const std::string& line, const std::string& kind,
                          std::uint64_t& lines) {
  std::uint64_t told = 0;
  lines = 0;
  const std::regex reported(line + R"(.*\((\d+) more since the last report\))");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), reported);
       it != std::sregex_iterator(); ++it) {
    ++lines;
    told += 1 + std::stoull((*it)[1]);
  }
  const std::regex rest(R"((\d+) more ")" + kind + R"(" lines not logged)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), rest); it != std::sregex_iterator();
       ++it) {
    told += std::stoull((*it)[1]);
  }
  return told;
}

TEST(NodeSummary, IsStrictJsonWhenAPeerReportsAbsurdLocations) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("disnode_node_summary_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const config::Exercise exercise = listener_on(1);
  boost::asio::io_context io;
  NodeOptions options;
  options.log_dir = dir;
  Node node(io, exercise, options);
  Transport sender(peer_of(exercise));

  // two reports of one entity, 1e308 m one way and then the other: the error overflows
  node.frame(kFirstFrameUnixS);
  for (const double x : {1e308, -1e308}) {
    pdu::EntityState pdu;
    pdu.entity_id = {2, 1, 7};
    pdu.location_ecef_m = {x, 0.0, 0.0};
    pdu.marking.assign("\x1b[2JBAD");
    pdu.header.timestamp =
        pdu::encode_timestamp(kFirstFrameUnixS + (x > 0 ? 0.0 : 1.0), pdu::TimeReference::absolute);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    ASSERT_FALSE(sender.send(bytes));
    ASSERT_TRUE(node.transport().wait_readable(kReadableWait));
    node.frame(kFirstFrameUnixS + (x > 0 ? 0.5 : 1.0));
  }
  node.finish(kFirstFrameUnixS + 1.0);

  // nlohmann's parser takes no NaN, Infinity or bare control characters
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(summary["pdus_received"], 2);
  ASSERT_EQ(summary["remote"].size(), 1u);
  const nlohmann::json& error = summary["remote"][0]["dr_error"];
  EXPECT_EQ(error["samples"], 1);
  EXPECT_TRUE(error["position_rms_m"].is_null()) << error.dump();
  EXPECT_TRUE(error["position_max_m"].is_null()) << error.dump();
  EXPECT_EQ(summary["remote"][0]["marking"], "\x1b[2JBAD");  // escaped in the file, as JSON
}

TEST(NodeSnapshot, IntoTheStorageOfAnOlderOneIsTheSameAsAFreshOne) {
  // the web seat takes each snapshot into one it no longer reads: five entities, then two gone
  // and one moved; the snapshot taken into the five's storage against one taken afresh
  const config::Exercise exercise = listener_on(6);
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  Transport peer(peer_of(exercise));
  constexpr double kX = 6.4e6;

  node.frame(kFirstFrameUnixS);
  for (std::uint16_t k = 1; k <= 5; ++k) {
    ASSERT_FALSE(peer.send(espdu({2, 1, k}, kFirstFrameUnixS, false, kX + k)));
  }
  take_until(node, 5);
  const double later = kFirstFrameUnixS + 0.5;
  node.frame(later);
  SeatSnapshot reused;
  node.snapshot(later, {}, reused);
  ASSERT_EQ(reused.facts.size(), 5u);

  ASSERT_FALSE(peer.send(espdu({2, 1, 4}, later, true)));
  ASSERT_FALSE(peer.send(espdu({2, 1, 5}, later, true)));
  ASSERT_FALSE(peer.send(espdu({2, 1, 1}, later, false, kX + 1000)));
  take_until(node, 8);
  const double last = later + 0.5;
  node.frame(last);
  node.snapshot(last, {}, reused);
  SeatSnapshot fresh;
  node.snapshot(last, {}, fresh);

  ASSERT_EQ(fresh.facts.size(), 3u);
  EXPECT_EQ(reused.unix_s, fresh.unix_s);
  EXPECT_EQ(reused.scene.time_s, fresh.scene.time_s);
  ASSERT_EQ(reused.facts.size(), fresh.facts.size());
  ASSERT_EQ(reused.scene.entities.size(), fresh.scene.entities.size());
  for (std::size_t k = 0; k < fresh.facts.size(); ++k) {
    const EntityFacts &a = reused.facts[k], &b = fresh.facts[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.pdus, b.pdus);
    EXPECT_EQ(a.last_heard_unix_s, b.last_heard_unix_s);
    EXPECT_EQ(a.marking, b.marking);
    const render::EntitySnapshot &p = reused.scene.entities[k], &q = fresh.scene.entities[k];
    EXPECT_EQ(p.id, q.id);
    EXPECT_EQ(p.position_ned_m, q.position_ned_m);
    EXPECT_EQ(p.label, q.label);
  }
  EXPECT_EQ(fresh.facts[0].pdus, 2u);  // entity 2:1:1, moved
}

TEST(NodeSnapshot, EveryEntitysPlaceAndInFullTheOwnTheNearAndTheSelected) {
  // a4_solo's aircraft and 300 remote ones on a grid north and east of it
  config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  exercise.network.transport = listener_on(6).network.transport;
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  Transport peer(peer_of(exercise));
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(
      exercise.origin.latitude_deg, exercise.origin.longitude_deg, exercise.origin.altitude_m));
  constexpr std::uint16_t kRemote = 300;
  node.frame(kFirstFrameUnixS);
  for (std::uint16_t k = 1; k <= kRemote; ++k) {
    pdu::EntityState pdu;
    pdu.entity_id = {2, 1, k};
    pdu.force_id = static_cast<std::uint8_t>(k % 4);
    pdu.entity_type.kind = k == kRemote ? pdu::kMunitionKind : pdu::kPlatformKind;
    const Eigen::Vector3d ecef = plane.ecef_from_ned({300.0 * (k / 20), 300.0 * (k % 20), -1000});
    pdu.location_ecef_m = {ecef.x(), ecef.y(), ecef.z()};
    pdu.header.timestamp = pdu::encode_timestamp(kFirstFrameUnixS, pdu::TimeReference::absolute);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    ASSERT_FALSE(peer.send(bytes));
  }
  while (node.entities().size() < kRemote && node.transport().wait_readable(kReadableWait)) {
    node.take_waiting();
  }
  ASSERT_EQ(node.entities().size(), kRemote);
  const double t = kFirstFrameUnixS + 0.1;
  node.frame(t);

  // whole: each place is its entity's
  SeatSnapshot whole;
  node.snapshot(t, {}, whole);
  ASSERT_TRUE(whole.whole);
  ASSERT_EQ(whole.places.size(), kRemote + 1u);
  ASSERT_EQ(whole.facts.size(), whole.places.size());
  for (std::size_t k = 0; k < whole.places.size(); ++k) {
    const EntityPlace& p = whole.places[k];
    const render::EntitySnapshot& e = whole.scene.entities[k];
    EXPECT_EQ(p.id, whole.facts[k].id);
    EXPECT_EQ(p.force_id, e.force_id);
    EXPECT_EQ(p.local, whole.facts[k].local);
    EXPECT_EQ(p.missile, e.shape == render::Shape::missile);
    EXPECT_EQ(p.north_m, static_cast<float>(e.position_ned_m.x()));
    EXPECT_EQ(p.east_m, static_cast<float>(e.position_ned_m.y()));
    EXPECT_EQ(p.down_m, static_cast<float>(e.position_ned_m.z()));
  }
  EXPECT_TRUE(whole.places[0].local);
  EXPECT_TRUE(whole.places.back().missile);

  // brief: the same places; in full the aircraft, those within the radius of it and the selected
  const SeatDetail detail{.radius_m = 1000, .ids = {pdu::entity_key({2, 1, 250})}};
  SeatSnapshot brief;
  node.snapshot(t, detail, brief);
  EXPECT_FALSE(brief.whole);
  ASSERT_EQ(brief.places.size(), whole.places.size());
  std::vector<pdu::EntityId> expected;
  const Eigen::Vector3d& aircraft = whole.scene.entities[0].position_ned_m;
  for (std::size_t k = 0; k < whole.places.size(); ++k) {
    EXPECT_EQ(brief.places[k].id, whole.places[k].id);
    EXPECT_EQ(brief.places[k].north_m, whole.places[k].north_m);
    const bool near = (whole.scene.entities[k].position_ned_m - aircraft).norm() <= detail.radius_m;
    if (k == 0 || near || whole.facts[k].id == pdu::EntityId{2, 1, 250}) {
      expected.push_back(whole.facts[k].id);
    }
  }
  std::vector<pdu::EntityId> in_full;
  for (const EntityFacts& f : brief.facts) in_full.push_back(f.id);
  EXPECT_EQ(in_full, expected);
  EXPECT_GT(in_full.size(), 3u);
  EXPECT_LT(in_full.size(), 30u);
  ASSERT_EQ(brief.scene.entities.size(), brief.facts.size());

  // the radius an update leaves for the next: that one shows the same 200 as the whole world
  const std::vector<std::size_t> shown = entities_shown(whole, {}, kMaxEntitiesPerUpdate);
  ASSERT_EQ(shown.size(), kMaxEntitiesPerUpdate);
  const double radius_m = detail_radius_m(whole, shown, kMaxEntitiesPerUpdate);
  ASSERT_TRUE(std::isfinite(radius_m));
  node.snapshot(t, {.radius_m = radius_m, .ids = {}}, brief);
  EXPECT_FALSE(brief.whole);
  std::vector<pdu::EntityId> from_whole, from_brief;
  for (const std::size_t k : shown) from_whole.push_back(whole.facts[k].id);
  for (const std::size_t k : entities_shown(brief, {}, kMaxEntitiesPerUpdate)) {
    from_brief.push_back(brief.facts[k].id);
  }
  EXPECT_EQ(from_brief, from_whole);
}

TEST(NodeReceive, RefusesAndCountsIdsThatAreNoSingleEntityAndEscapesMarkingsInItsLog) {
  // DIS: 0 is "no entity", 0xFFFF "all", 0xFFFE "request assignment"; such reports are
  // counted, never joined
  const config::Exercise exercise = listener_on(2);
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  Transport sender(peer_of(exercise));
  std::optional<CapturedLog> log(std::in_place);

  node.frame(kFirstFrameUnixS);
  const std::vector<pdu::EntityId> ids = {
      {0, 0, 0},     {65535, 65535, 65535}, {901, 1, 0},     {901, 1, 65535},
      {65534, 1, 7}, {901, 65534, 7},       {901, 1, 65534}, {901, 1, 7}};
  for (const pdu::EntityId& id : ids) {
    pdu::EntityState pdu;
    pdu.entity_id = id;
    pdu.marking.assign("\x1b[2J\x1b[31mX");
    pdu.header.timestamp = pdu::encode_timestamp(kFirstFrameUnixS, pdu::TimeReference::absolute);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    ASSERT_FALSE(sender.send(bytes));
  }
  for (int k = 1; k <= 20 && node.entities().size() + node.counters().bad_entity_ids < 8; ++k) {
    node.transport().wait_readable(kReadableWait);
    node.frame(kFirstFrameUnixS + k / 60.0);
  }
  const std::string text = log->text();
  log.reset();

  EXPECT_EQ(node.counters().bad_entity_ids, 7u);
  ASSERT_EQ(node.entities().size(), 1u);
  EXPECT_EQ(node.entities().entities()[0].id.entity, 7);
  EXPECT_NE(text.find("joined: 901:1:7"), std::string::npos) << text;
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << "a raw escape byte in the log";
  EXPECT_NE(text.find("\\x1b[2J"), std::string::npos) << text;
}

TEST(NodeReceive, ASenderWithThisNodesSiteAndApplicationIsAConflictNotItsOwn) {
  // two workstations from one exercise file: the other's PDUs carry this node's site:application
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("disnode_node_conflict_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  config::Exercise exercise = listener_on(3);
  exercise.network.site = 4;
  exercise.network.application = 9;
  boost::asio::io_context io;
  NodeOptions options;
  options.log_dir = dir;
  Node node(io, exercise, options);
  Transport other(peer_of(exercise));
  const CapturedLog log;

  node.frame(kFirstFrameUnixS);
  for (std::uint16_t entity = 1; entity <= 3; ++entity) {
    ASSERT_FALSE(other.send(espdu({4, 9, entity}, kFirstFrameUnixS)));
  }
  ASSERT_FALSE(other.send(espdu({5, 9, 1}, kFirstFrameUnixS)));  // another identity: fine
  take_until(node, 4);
  node.frame(kFirstFrameUnixS + 0.5);
  node.finish(kFirstFrameUnixS + 0.5);

  EXPECT_EQ(node.counters().identity_conflicts, 3u);
  EXPECT_EQ(node.counters().own, 0u);
  ASSERT_EQ(node.entities().size(), 1u);  // its entities are not taken as anyone's
  EXPECT_EQ(node.entities().entities()[0].id.site, 5);
  // one warning in the second, naming the other sender and the clash, and what fixes it
  const std::string text = log.text();
  const std::string sender =
      "127.0.0.1:" + std::to_string(other.sender().port()) + " sends as site:application 4:9";
  std::uint64_t lines = 0;
  EXPECT_EQ(events_told(text, "identity conflict: " + sender, "identity conflict", lines), 3u)
      << text;
  EXPECT_EQ(lines, 1u) << text;
  EXPECT_NE(text.find("--site or --application"), std::string::npos) << text;
  // and in the logs
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["identity_conflicts"], 3);
  std::ifstream events_file(dir / "events.csv");
  const std::string events((std::istreambuf_iterator<char>(events_file)), {});
  std::filesystem::remove_all(dir);
  std::size_t conflicts = 0;
  for (std::size_t at = 0; (at = events.find(",identity_conflict,4,9,", at)) != std::string::npos;
       ++at) {
    ++conflicts;
  }
  EXPECT_EQ(conflicts, 3u) << events;
}

TEST(NodeReceive, AReportFromTheFutureIsRefusedCountedAndSaidSoTheGenuineOnesKeepTheEntity) {
  // a hostile peer's one report of a genuine entity, 25 minutes ahead and 100 km away
  const config::Exercise exercise = listener_on(5);
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  Transport peer(peer_of(exercise));
  const CapturedLog log;

  const pdu::EntityId id{2, 1, 7};
  constexpr double kGenuineX = 6.4e6;
  std::uint64_t sent = 0;
  for (int k = 0; k < 5; ++k) {
    const double t = kFirstFrameUnixS + 0.5 * k;
    node.frame(t);
    ASSERT_FALSE(peer.send(espdu(id, t, false, kGenuineX + k)));
    if (k == 1) {
      ASSERT_FALSE(peer.send(espdu(id, t + 1500.0, false, kGenuineX + 1e5)));
    }
    sent += k == 1 ? 2 : 1;
    take_until(node, sent);
  }
  EXPECT_EQ(node.counters().future_timestamps, 1u);
  EXPECT_EQ(node.counters().stale, 0u);
  ASSERT_EQ(node.entities().size(), 1u);
  const dis::RemoteEntity& e = node.entities().entities()[0];
  EXPECT_EQ(e.pdus, 5u);
  EXPECT_NEAR(e.report.location_ecef_m.x(), kGenuineX + 4, 1e-6);
  EXPECT_EQ(node.summary(kFirstFrameUnixS + 2.0)["future_timestamps"], 1);
  EXPECT_NE(log.text().find("2:1:7 from 127.0.0.1: timestamp"), std::string::npos) << log.text();
}

TEST(NodeReceive, AChurningPeerGetsOneJoinedAndOneLeftLineASecondThatCountTheRest) {
  // a peer that brings in 20 new entities every 0.1 s and takes the last 20 away, for 3 s
  const config::Exercise exercise = listener_on(4);
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  Transport peer(peer_of(exercise));
  const CapturedLog log;

  constexpr int kRounds = 30;
  constexpr std::uint16_t kPerRound = 20;
  std::uint64_t sent = 0;
  for (int round = 0; round < kRounds; ++round) {
    const double t = kFirstFrameUnixS + 0.1 * round;
    node.frame(t);
    for (std::uint16_t k = 1; k <= kPerRound; ++k) {
      const auto entity = static_cast<std::uint16_t>(round * kPerRound + k);
      ASSERT_FALSE(peer.send(espdu({2, 1, entity}, t)));
      if (round > 0) {
        const auto left = static_cast<std::uint16_t>(entity - kPerRound);
        ASSERT_FALSE(peer.send(espdu({2, 1, left}, t, true)));
      }
      sent += round > 0 ? 2 : 1;
    }
    take_until(node, sent);
  }
  node.finish(kFirstFrameUnixS + 0.1 * kRounds);
  ASSERT_EQ(node.counters().pdus_received, sent);

  // 600 joins and 580 leaves in 3 s: four lines of each at most, which account for all of them
  const std::string text = log.text();
  std::uint64_t lines = 0;
  EXPECT_EQ(events_told(text, "joined: ", "joined", lines), kRounds * kPerRound);
  EXPECT_LE(lines, 4u) << text;
  EXPECT_GE(lines, 3u) << text;
  EXPECT_EQ(events_told(text, R"(left \(deactivated\): )", "left", lines),
            (kRounds - 1) * kPerRound);
  EXPECT_LE(lines, 4u) << text;
}

}  // namespace
}  // namespace disnode::node
