// Area of interest across three nodes on loopback, driven frame by frame: each hears the
// aircraft of the cells around its own and nothing of a node 100 km away, holds the groups the
// rule gives (on more sockets than one, past the kernel's 20 a socket), and an aircraft that
// crosses into another cell is announced at once. Interface 127.0.0.1, TTL 0.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "node/live/node.hpp"
#include "node/net/area_of_interest.hpp"
#include "node/tools/crowd.hpp"
#include "pdu/pdu.hpp"
#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

constexpr double kInterestStartUnixS = 1.8e9;
constexpr double kInterestStepS = 1.0 / 60.0;

// node_a.toml (aircraft 1 flying north from the origin, aircraft 4 2 km north of it) as site
// `site`, moved by `offset_ned_m`, with the default area of interest, on this process's group k
config::Exercise exercise_at(int k, std::uint16_t site, const Eigen::Vector3d& offset_ned_m) {
  config::Exercise e = config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/node_a.toml");
  e.network.transport.group = disnode::testing::own_group(k);
  e.network.transport.port = disnode::testing::own_port(k);
  e.network.site = site;
  e.network.area_of_interest = config::AreaOfInterest{};
  for (config::AircraftSetup& a : e.aircraft) a.initial.position_ned_m += offset_ned_m;
  return e;
}

// the sites of the remote entities a node holds
std::set<std::uint16_t> sites_heard(const Node& node) {
  std::set<std::uint16_t> sites;
  for (const dis::RemoteEntity& e : node.entities().entities()) sites.insert(e.id.site);
  return sites;
}

TEST(NodeAreaOfInterest, EachNodeHearsTheCellsAroundItsAircraftAndNoFurther) {
  // A at the origin, C 5 km east of it, B 100 km north, 50 m short of a cell's edge
  const config::Exercise a = exercise_at(1, 1, {0, 0, 0});
  const config::Exercise b = exercise_at(1, 2, {99950, 0, 0});
  const config::Exercise c = exercise_at(1, 3, {0, 5000, 0});
  boost::asio::io_context io;
  Node node_a(io, a, {}), node_b(io, b, {}), node_c(io, c, {});
  Node* nodes[] = {&node_a, &node_b, &node_c};
  double t = kInterestStartUnixS;
  for (int frame = 0; frame < 6 * 60; ++frame, t += kInterestStepS) {  // past a heartbeat
    for (Node* n : nodes) n->frame(t);
    node_a.transport().wait_readable(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(sites_heard(node_a), (std::set<std::uint16_t>{3}));
  EXPECT_EQ(sites_heard(node_c), (std::set<std::uint16_t>{1}));
  EXPECT_TRUE(sites_heard(node_b).empty());

  // A holds the groups of the cells within 20 km of its two aircraft, as the rule gives them
  // (a second code path: Interest itself, from where they are), on more than one socket
  Interest expected(*a.network.area_of_interest);
  std::vector<std::uint32_t> join, leave;
  const std::vector<Eigen::Vector3d> at = {node_a.flight().fleet().state(0).position_ned_m,
                                           node_a.flight().fleet().state(1).position_ned_m};
  expected.update(at, join, leave);
  const nlohmann::json summary = node_a.summary(t);
  const nlohmann::json& area = summary["area_of_interest"];
  EXPECT_EQ(area["groups_joined"], expected.held().size());
  EXPECT_EQ(area["join_failures"], 0);
  EXPECT_EQ(area["receiving_sockets"].get<std::size_t>(),
            (expected.held().size() + 1 + node_a.transport().membership_limit() - 1) /
                node_a.transport().membership_limit());
  EXPECT_GE(area["receiving_sockets"].get<std::size_t>(), 2u);  // 20 groups and the exercise's
  // B's aircraft 1, flying north, crossed into the next cell a third of a second in: announced
  // then, not at its heartbeat
  const nlohmann::json b_summary = node_b.summary(t);
  EXPECT_GE(b_summary["send_reasons"]["cell change"].get<int>(), 1) << b_summary["send_reasons"];
  EXPECT_EQ(summary["send_reasons"]["cell change"], 0) << summary["send_reasons"];
}

// A node whose aircraft enters a crowd's cells (a reserve aircraft there, created) hears each of
// the crowd's aircraft at its next PDU: within a heartbeat, plus the half second between the
// judgements of interest, of the Create Entity.
TEST(NodeAreaOfInterest, ANewlyEnteredCellsAircraftAreHeardWithinAHeartbeat) {
  // the crowd: 20 aircraft in steady turns (heartbeats only) within 5 km of (0, 50 km)
  config::Exercise crowd = exercise_at(3, 2, {0, 0, 0});
  make_crowd(crowd, {.count = 20, .area_km = 10, .seed = 4});
  for (config::AircraftSetup& a : crowd.aircraft) a.initial.position_ned_m.y() += 50000;
  // node A: aircraft 1 at the origin, aircraft 4 held in reserve among the crowd
  config::Exercise a = exercise_at(3, 1, {0, 0, 0});
  a.aircraft[1].reserve = true;
  a.aircraft[1].initial.position_ned_m = {0, 50000, -1500};
  boost::asio::io_context io;
  NodeOptions heard_only;
  heard_only.listen_to_cells = false;  // as disnode crowd runs
  Node node_a(io, a, {}), node_b(io, crowd, heard_only);
  const auto crowd_heard = [&] {
    std::size_t n = 0;
    for (const dis::RemoteEntity& e : node_a.entities().entities()) n += e.id.site == 2 ? 1 : 0;
    return n;
  };
  const auto fly = [&](double& t, double until_s, auto&& done) {
    for (; t < until_s && !done(); t += kInterestStepS) {
      node_b.frame(t);
      node_a.transport().wait_readable(std::chrono::milliseconds(1));
      node_a.frame(t);
    }
  };
  double t = kInterestStartUnixS;
  fly(t, kInterestStartUnixS + 6.2, [] { return false; });
  ASSERT_EQ(crowd_heard(), 0u);  // its cells are 50 km off

  // the Create Entity, from a manager's socket
  TransportSettings manager;
  manager.group = a.network.transport.group;
  manager.port = a.network.transport.port;
  Transport sender(manager);
  const pdu::CreateEntity create{.originating_id = pdu::simulation_address(1, 65533),
                                 .receiving_id = {1, 1, 4},
                                 .request_id = 1};
  std::vector<std::byte> bytes(pdu::encoded_size(pdu::Pdu(create)));
  pdu::encode_pdu(create, bytes);
  ASSERT_FALSE(sender.send(bytes));
  const double asked_s = t;
  fly(t, asked_s + 8, [&] { return crowd_heard() == 20; });
  ASSERT_EQ(crowd_heard(), 20u);
  EXPECT_EQ(node_b.summary(t)["area_of_interest"]["groups_joined"], 0);  // heard, not listening
  EXPECT_TRUE(node_b.entities().entities().empty());
  const double heard_after_s = t - asked_s;
  EXPECT_LE(heard_after_s, a.network.send_policy.heartbeat_s + 0.5 + 2 * kInterestStepS);
  std::printf("the crowd's 20 aircraft heard %.2f s after the create\n", heard_after_s);
}

TEST(NodeAreaOfInterest, OffByDefaultTheSummarySaysSo) {
  config::Exercise e = exercise_at(2, 1, {0, 0, 0});
  e.network.area_of_interest.reset();
  boost::asio::io_context io;
  Node node(io, e, {});
  node.frame(kInterestStartUnixS);
  EXPECT_TRUE(node.summary(kInterestStartUnixS)["area_of_interest"].is_null());
  EXPECT_EQ(node.transport().receiving_sockets(), 1u);
}

}  // namespace
}  // namespace disnode::node
