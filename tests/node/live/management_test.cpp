// A node under simulation management, driven frame by frame with a manager's socket beside it:
// Stop/Freeze freezes its aircraft and its tracks and is acknowledged, Start/Resume goes on from
// where it froze, termination ends the run, and requests for another exercise or application
// change nothing. Loopback only: interface 127.0.0.1, TTL 0.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <variant>
#include <vector>

#include "dis/management.hpp"
#include "node/live/node.hpp"
#include "pdu/pdu.hpp"
#include "pdu/timestamp.hpp"
#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

constexpr double kStartUnixS = 1.8e9;
constexpr double kStepS = 1.0 / 60.0;
constexpr auto kManagerWait = std::chrono::milliseconds(500);
const pdu::EntityId kManager = pdu::simulation_address(1, 65533);

// node_a.toml (site 1, application 1, two aircraft) on this process's group k.
config::Exercise managed_exercise(int k) {
  config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/node_a.toml");
  exercise.network.transport.group = disnode::testing::own_group(k);
  exercise.network.transport.port = disnode::testing::own_port(k);
  return exercise;
}

// The manager's socket on the exercise's group.
class Manager {
 public:
  explicit Manager(const config::Exercise& exercise) : transport_(settings_of(exercise)) {}

  void freeze(pdu::FrozenBehavior behavior, std::uint32_t request_id,
              pdu::StopFreezeReason reason = pdu::StopFreezeReason::recess,
              pdu::EntityId to = pdu::simulation_address(pdu::kAllIdNumbers, pdu::kAllIdNumbers),
              std::uint8_t exercise_id = 1) {
    pdu::StopFreeze stop;
    stop.header.exercise_id = exercise_id;
    stop.originating_id = kManager;
    stop.receiving_id = to;
    stop.reason = reason;
    stop.frozen_behavior = behavior;
    stop.request_id = request_id;
    send(stop);
  }
  void resume(std::uint32_t request_id) {
    pdu::StartResume start;
    start.originating_id = kManager;
    start.receiving_id = pdu::simulation_address(pdu::kAllIdNumbers, pdu::kAllIdNumbers);
    start.request_id = request_id;
    send(start);
  }
  void send(const pdu::Pdu& request) {
    std::vector<std::byte> bytes(pdu::encoded_size(request));
    ASSERT_EQ(pdu::encode_pdu(request, bytes), bytes.size());
    ASSERT_FALSE(transport_.send(bytes));
  }

  // What came since the last look: the acknowledgements and the Entity State PDUs.
  void collect() {
    while (transport_.wait_readable(std::chrono::milliseconds(50))) {
      for (const Datagram& d : transport_.receive_batch()) {
        pdu::Pdu pdu;
        if (pdu::decode_pdu(d.bytes, pdu).status != pdu::DecodeStatus::ok) continue;
        if (const auto* ack = std::get_if<pdu::Acknowledge>(&pdu)) acks.push_back(*ack);
        if (const auto* es = std::get_if<pdu::EntityState>(&pdu)) entity_states.push_back(*es);
      }
    }
  }

  std::vector<pdu::Acknowledge> acks;
  std::vector<pdu::EntityState> entity_states;

 private:
  static TransportSettings settings_of(const config::Exercise& exercise) {
    TransportSettings settings;
    settings.group = exercise.network.transport.group;
    settings.port = exercise.network.transport.port;
    return settings;
  }
  Transport transport_;
};

// A node of node_a.toml (or a listener of its network, without the aircraft) and its manager.
struct Managed {
  explicit Managed(int k, NodeOptions options = {}, bool listener = false)
      : exercise(exercise_of(k, listener)), node(io, exercise, options), manager(exercise) {}
  static config::Exercise exercise_of(int k, bool listener) {
    config::Exercise e = managed_exercise(k);
    if (listener) e.aircraft.clear();
    return e;
  }
  const config::Exercise exercise;
  boost::asio::io_context io;
  Node node;
  Manager manager;
};

// Runs frames from unix_s for seconds, taking what arrives; returns the time reached.
double run_frames(Node& node, double unix_s, double seconds) {
  const double end_s = unix_s + seconds;
  for (; unix_s < end_s - 1e-9; unix_s += kStepS) {
    node.transport().wait_readable(std::chrono::milliseconds(1));
    node.frame(unix_s);
  }
  return unix_s;
}

// Frames until the node has taken `requests` management requests (or half a second of waiting).
double frames_until_requests(Node& node, double unix_s, std::uint64_t requests) {
  const auto give_up = std::chrono::steady_clock::now() + kManagerWait;
  while (node.counters().management_requests < requests &&
         std::chrono::steady_clock::now() < give_up) {
    node.transport().wait_readable(std::chrono::milliseconds(10));
    node.frame(unix_s);
    unix_s += kStepS;
  }
  return unix_s;
}

TEST(NodeManagement, FreezeHoldsTheAircraftAndIsAcknowledgedResumeGoesOnFromThere) {
  Managed m(20);
  Node& node = m.node;
  Manager& manager = m.manager;

  double t = run_frames(node, kStartUnixS, 1.0);
  manager.freeze(pdu::FrozenBehavior::transmit_updates | pdu::FrozenBehavior::process_updates, 41);
  t = frames_until_requests(node, t, 1);
  ASSERT_TRUE(node.freeze_state().frozen);
  const Eigen::Vector3d held = node.flight().fleet().snapshot(0).position_ned_m;
  const double held_time_s = node.flight().fleet().time_s();
  t = run_frames(node, t, 6.0);  // past a heartbeat
  EXPECT_EQ(node.flight().fleet().snapshot(0).position_ned_m, held);
  EXPECT_EQ(node.flight().fleet().time_s(), held_time_s);

  manager.collect();
  ASSERT_EQ(manager.acks.size(), 1u);
  EXPECT_EQ(manager.acks[0].originating_id, pdu::simulation_address(1, 1));
  EXPECT_EQ(manager.acks[0].receiving_id, kManager);
  EXPECT_EQ(manager.acks[0].acknowledge_flag, pdu::AcknowledgeFlag::stop_freeze);
  EXPECT_EQ(manager.acks[0].response_flag, pdu::ResponseFlag::able_to_comply);
  EXPECT_EQ(manager.acks[0].request_id, 41u);
  // frozen, still heard (transmit_updates): marked frozen, still, where it stopped
  std::size_t frozen_reports = 0;
  for (const pdu::EntityState& es : manager.entity_states) {
    if ((es.appearance & dis::kAppearanceFrozen) == 0) continue;
    ++frozen_reports;
    EXPECT_EQ(es.linear_velocity_ecef_mps[0], 0.0f);
    EXPECT_EQ(es.dead_reckoning.angular_velocity_body_rps[0], 0.0f);
  }
  EXPECT_GE(frozen_reports, 2u);  // the two aircraft, and a heartbeat each

  manager.entity_states.clear();
  manager.resume(42);
  const double resumed_at = frames_until_requests(node, t, 2);
  EXPECT_FALSE(node.freeze_state().frozen);
  EXPECT_NEAR(node.freeze_state().frozen_s, resumed_at - t + 6.0, 0.5);
  run_frames(node, resumed_at, 1.0);
  EXPECT_NEAR(node.flight().fleet().time_s(), held_time_s + 1.0, 2 * kStepS);
  EXPECT_NE(node.flight().fleet().snapshot(0).position_ned_m, held);
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 2u);
  EXPECT_EQ(manager.acks[1].acknowledge_flag, pdu::AcknowledgeFlag::start_resume);
  EXPECT_EQ(manager.acks[1].request_id, 42u);
  ASSERT_FALSE(manager.entity_states.empty());
  EXPECT_EQ(manager.entity_states.back().appearance & dis::kAppearanceFrozen, 0u);
  EXPECT_EQ(node.summary(t)["management"]["freezes"], 1);
}

TEST(NodeManagement, ARequestForAnotherExerciseOrApplicationChangesNothing) {
  Managed m(21);
  Node& node = m.node;
  Manager& manager = m.manager;

  double t = run_frames(node, kStartUnixS, 0.5);
  manager.freeze(pdu::FrozenBehavior::none, 7, pdu::StopFreezeReason::recess,
                 pdu::simulation_address(pdu::kAllIdNumbers, pdu::kAllIdNumbers), 2);
  manager.freeze(pdu::FrozenBehavior::none, 8, pdu::StopFreezeReason::recess,
                 pdu::simulation_address(1, 2));
  manager.freeze(pdu::FrozenBehavior::none, 9, pdu::StopFreezeReason::termination,
                 pdu::simulation_address(3, pdu::kAllIdNumbers));
  t = run_frames(node, t, 0.5);
  EXPECT_FALSE(node.freeze_state().frozen);
  EXPECT_FALSE(node.stop_requested());
  EXPECT_EQ(node.counters().management_requests, 0u);
  EXPECT_EQ(node.counters().foreign, 1u);
  manager.collect();
  EXPECT_TRUE(manager.acks.empty());

  // the same request for its own site (any application) is obeyed
  manager.freeze(pdu::FrozenBehavior::none, 10, pdu::StopFreezeReason::recess,
                 pdu::simulation_address(1, pdu::kAllIdNumbers));
  frames_until_requests(node, t, 1);
  EXPECT_TRUE(node.freeze_state().frozen);
}

TEST(NodeManagement, FrozenWithoutProcessingTheTracksStayAndOutliveTheFreeze) {
  Managed m(22, NodeOptions{}, true);
  Node& node = m.node;
  Manager& manager = m.manager;
  TransportSettings peer_settings;
  peer_settings.group = m.exercise.network.transport.group;
  peer_settings.port = m.exercise.network.transport.port;
  Transport peer(peer_settings);

  // a remote entity flying east at 100 m/s
  pdu::EntityState remote;
  remote.entity_id = {2, 1, 1};
  remote.location_ecef_m = {6378137.0, 0.0, 0.0};
  remote.linear_velocity_ecef_mps = {0.0f, 100.0f, 0.0f};
  remote.dead_reckoning.algorithm = static_cast<std::uint8_t>(dyn::DrAlgorithm::fvw);
  remote.header.timestamp = pdu::encode_timestamp(kStartUnixS, pdu::TimeReference::absolute);
  std::vector<std::byte> bytes(pdu::kEntityStateSize);
  pdu::encode_entity_state(remote, bytes);
  ASSERT_FALSE(peer.send(bytes));
  double t = run_frames(node, kStartUnixS, 0.5);
  ASSERT_EQ(node.entities().size(), 1u);

  manager.freeze(pdu::FrozenBehavior::none, 1);
  t = frames_until_requests(node, t, 1);
  const Eigen::Vector3d held = node.entities().entities()[0].track.location_ecef_m();
  ASSERT_FALSE(peer.send(bytes));  // not processed while frozen
  t = run_frames(node, t, 30.0);   // longer than the 12 s timeout
  EXPECT_EQ(node.entities().entities()[0].track.location_ecef_m(), held);
  EXPECT_EQ(node.counters().updates_ignored_frozen, 1u);

  manager.resume(2);
  t = frames_until_requests(node, t, 2);
  t = run_frames(node, t, 1.0);
  ASSERT_EQ(node.entities().size(), 1u);  // the silence of the freeze did not time it out
  EXPECT_NEAR(node.entities().entities()[0].track.location_ecef_m().y() - held.y(), 100.0, 5.0);
}

TEST(NodeManagement, TerminationEndsTheRunAndTheSummarySaysWhoEndedIt) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("disnode_node_stop_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  NodeOptions options;
  options.log_dir = dir;
  options.wait_start = true;
  Managed m(23, options);
  Node& node = m.node;
  Manager& manager = m.manager;

  // --wait-start: frozen from the first frame, still heard
  double t = run_frames(node, kStartUnixS, 1.0);
  EXPECT_TRUE(node.freeze_state().frozen);
  EXPECT_EQ(node.flight().fleet().time_s(), 0.0);
  manager.resume(5);
  t = frames_until_requests(node, t, 1);
  t = run_frames(node, t, 0.5);
  EXPECT_GT(node.flight().fleet().time_s(), 0.4);

  manager.freeze(pdu::FrozenBehavior::none, 6, pdu::StopFreezeReason::termination);
  t = frames_until_requests(node, t, 2);
  EXPECT_TRUE(node.stop_requested());
  node.finish(t);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["management"]["ended_by"], "termination by 1:65533");
  EXPECT_EQ(summary["acknowledgements_sent"], 2);
  std::ifstream events_file(dir / "events.csv");
  const std::string events((std::istreambuf_iterator<char>(events_file)), {});
  std::filesystem::remove_all(dir);
  EXPECT_NE(events.find(",resumed,1,65533,"), std::string::npos) << events;
  EXPECT_NE(events.find(",stopped,1,65533,"), std::string::npos) << events;
}

TEST(NodeManagement, CreateAndRemoveEntityAreAnsweredUnableToComply) {
  Managed m(24);
  Node& node = m.node;
  Manager& manager = m.manager;
  pdu::CreateEntity create;
  create.originating_id = kManager;
  create.receiving_id = pdu::simulation_address(1, 1);
  create.request_id = 77;
  manager.send(create);
  const double t = frames_until_requests(node, kStartUnixS, 1);
  run_frames(node, t, 0.2);
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 1u);
  EXPECT_EQ(manager.acks[0].acknowledge_flag, pdu::AcknowledgeFlag::create_entity);
  EXPECT_EQ(manager.acks[0].response_flag, pdu::ResponseFlag::unable_to_comply);
  EXPECT_EQ(manager.acks[0].request_id, 77u);
}

}  // namespace
}  // namespace disnode::node
