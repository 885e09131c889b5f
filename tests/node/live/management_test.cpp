// A node under simulation management, driven frame by frame with a manager's socket beside it:
// Stop/Freeze freezes its aircraft and its tracks and is acknowledged, Start/Resume goes on from
// where it froze, termination ends the run, and requests for another exercise or application
// change nothing. Loopback only: interface 127.0.0.1, TTL 0.

#include <gtest/gtest.h>

#include <algorithm>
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
  const Eigen::Vector3d held =
      node.entities().track_of(node.entities().entities()[0]).location_ecef_m();
  ASSERT_FALSE(peer.send(bytes));  // not processed while frozen
  t = run_frames(node, t, 30.0);   // longer than the 12 s timeout
  EXPECT_EQ(node.entities().track_of(node.entities().entities()[0]).location_ecef_m(), held);
  EXPECT_EQ(node.counters().updates_ignored_frozen, 1u);

  manager.resume(2);
  t = frames_until_requests(node, t, 2);
  t = run_frames(node, t, 1.0);
  ASSERT_EQ(node.entities().size(), 1u);  // the silence of the freeze did not time it out
  EXPECT_NEAR(
      node.entities().track_of(node.entities().entities()[0]).location_ecef_m().y() - held.y(),
      100.0, 5.0);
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

// A Create or Remove Entity PDU from the manager to `to`.
template <class Request>
Request entity_request(pdu::EntityId to, std::uint32_t request_id) {
  Request r;
  r.originating_id = kManager;
  r.receiving_id = to;
  r.request_id = request_id;
  return r;
}

// Where the plane of node_a.toml puts an aircraft's NED position on the wire: ECEF, as a PDU
// carries it.
Eigen::Vector3d ecef_of(const Node& node, const Eigen::Vector3d& ned_m) {
  return node.plane().ecef_from_ned(ned_m);
}

// The Entity State PDUs of entity number `entity` the manager heard, in order.
std::vector<pdu::EntityState> of_entity(const Manager& manager, std::uint16_t entity) {
  std::vector<pdu::EntityState> found;
  for (const pdu::EntityState& es : manager.entity_states) {
    if (es.entity_id == pdu::EntityId{1, 1, entity}) found.push_back(es);
  }
  return found;
}

TEST(NodeManagement, RemoveEntityTakesAnAircraftOutAndCreateEntityBringsItBackAsNew) {
  Managed m(24);
  Node& node = m.node;
  Manager& manager = m.manager;
  // node_a.toml: aircraft 1 (index 0, piloted) and 4 (index 1, a scripted turn from
  // 2000, 0, -1500 m)
  const Eigen::Vector3d start_ned_m(2000, 0, -1500);
  double t = run_frames(node, kStartUnixS, 1.0);
  ASSERT_GT((node.flight().fleet().snapshot(1).position_ned_m - start_ned_m).norm(), 150);

  manager.send(entity_request<pdu::RemoveEntity>({1, 1, 4}, 77));
  t = frames_until_requests(node, t, 1);
  const Eigen::Vector3d removed_at = node.flight().fleet().snapshot(1).position_ned_m;
  t = run_frames(node, t, 6.0);  // past a heartbeat
  EXPECT_TRUE(node.flight().fleet().held(1));
  EXPECT_EQ(node.flight().fleet().snapshot(1).position_ned_m, removed_at);
  EXPECT_GT((node.flight().fleet().snapshot(0).position_ned_m -
             node.flight().setup(0).initial.position_ned_m)
                .norm(),
            1000);  // the other flies on
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 1u);
  EXPECT_EQ(manager.acks[0].acknowledge_flag, pdu::AcknowledgeFlag::remove_entity);
  EXPECT_EQ(manager.acks[0].response_flag, pdu::ResponseFlag::able_to_comply);
  EXPECT_EQ(manager.acks[0].request_id, 77u);
  // its last word is deactivated, and there is no other after it; the other aircraft is still
  // heard
  const std::vector<pdu::EntityState> four = of_entity(manager, 4);
  ASSERT_FALSE(four.empty());
  EXPECT_NE(four.back().appearance & dis::kAppearanceDeactivated, 0u);
  EXPECT_EQ(std::count_if(four.begin(), four.end(),
                          [](const pdu::EntityState& es) {
                            return (es.appearance & dis::kAppearanceDeactivated) != 0;
                          }),
            1);
  EXPECT_GE(of_entity(manager, 1).size(), 3u);
  nlohmann::json summary = node.summary(t);
  EXPECT_EQ(summary["local"][1]["present"], false);
  EXPECT_EQ(summary["local"][0]["present"], true);
  EXPECT_EQ(summary["management"]["entities_removed"], 1);
  // the seat's world has it no more; the aircraft left is known by its fleet index
  SeatSnapshot seat;
  node.snapshot(t, {}, seat);
  ASSERT_EQ(seat.facts.size(), seat.scene.entities.size());
  std::size_t local = 0;
  for (const EntityFacts& f : seat.facts) {
    EXPECT_NE(f.id, (pdu::EntityId{1, 1, 4}));
    if (f.aircraft) {
      ++local;
      EXPECT_EQ(*f.aircraft, 0u);
      EXPECT_EQ(f.id, (pdu::EntityId{1, 1, 1}));
    }
  }
  EXPECT_EQ(local, 1u);

  // what cannot be done is answered so: it is out already, no aircraft 9, remove needs a number
  manager.acks.clear();
  manager.send(entity_request<pdu::RemoveEntity>({1, 1, 4}, 78));
  manager.send(entity_request<pdu::RemoveEntity>({1, 1, 9}, 79));
  manager.send(entity_request<pdu::RemoveEntity>(pdu::simulation_address(1, 1), 80));
  manager.send(entity_request<pdu::CreateEntity>({1, 1, 1}, 81));  // aircraft 1 is flying
  t = frames_until_requests(node, t, 5);
  t = run_frames(node, t, 0.2);
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 4u);
  for (const pdu::Acknowledge& ack : manager.acks) {
    EXPECT_EQ(ack.response_flag, pdu::ResponseFlag::unable_to_comply) << ack.request_id;
  }
  EXPECT_TRUE(node.flight().fleet().held(1));
  EXPECT_FALSE(node.flight().fleet().held(0));

  // back at its initial state: where a fresh flight of the same file has it (the oracle), and
  // its first PDU says so, active and undamaged
  manager.acks.clear();
  manager.entity_states.clear();
  manager.send(entity_request<pdu::CreateEntity>({1, 1, 4}, 82));
  const double created_at = t = frames_until_requests(node, t, 6);
  const LocalFlight fresh(m.exercise, dyn::OrientationMethod::quaternion);
  t = run_frames(node, t, 1.0);
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 1u);
  EXPECT_EQ(manager.acks[0].acknowledge_flag, pdu::AcknowledgeFlag::create_entity);
  EXPECT_EQ(manager.acks[0].response_flag, pdu::ResponseFlag::able_to_comply);
  EXPECT_FALSE(node.flight().fleet().held(1));
  const std::vector<pdu::EntityState> back = of_entity(manager, 4);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.front().appearance & dis::kAppearanceDeactivated, 0u);
  const Eigen::Vector3d first_at(back.front().location_ecef_m[0], back.front().location_ecef_m[1],
                                 back.front().location_ecef_m[2]);
  EXPECT_LT((first_at - ecef_of(node, fresh.fleet().snapshot(1).position_ned_m)).norm(), 0.01);
  // and it flies again: a second of its turn at 180 m/s from there
  const double flown_m = (node.flight().fleet().snapshot(1).position_ned_m - start_ned_m).norm();
  EXPECT_NEAR(flown_m, 180 * (t - created_at), 15);
  summary = node.summary(t);
  EXPECT_EQ(summary["local"][1]["present"], true);
  EXPECT_EQ(summary["management"]["entities_created"], 1);
}

TEST(NodeManagement, AReserveAircraftIsSilentUntilCreatedAndTheLogsSaySo) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("disnode_node_reserve_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  NodeOptions options;
  options.log_dir = dir;
  config::Exercise exercise = managed_exercise(25);
  exercise.aircraft[1].reserve = true;
  boost::asio::io_context io;
  Node node(io, exercise, options);
  Manager manager(exercise);

  double t = run_frames(node, kStartUnixS, 1.0);
  EXPECT_TRUE(node.flight().fleet().held(1));
  EXPECT_EQ(node.flight().fleet().snapshot(1).position_ned_m,
            exercise.aircraft[1].initial.position_ned_m);
  manager.collect();
  EXPECT_TRUE(of_entity(manager, 4).empty());
  EXPECT_FALSE(of_entity(manager, 1).empty());

  // SITE:APP alone: the first held aircraft
  manager.send(entity_request<pdu::CreateEntity>(pdu::simulation_address(1, 1), 90));
  t = frames_until_requests(node, t, 1);
  t = run_frames(node, t, 0.5);
  EXPECT_FALSE(node.flight().fleet().held(1));
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 1u);
  EXPECT_EQ(manager.acks[0].response_flag, pdu::ResponseFlag::able_to_comply);
  EXPECT_FALSE(of_entity(manager, 4).empty());
  // none held now: the next is refused
  manager.send(entity_request<pdu::CreateEntity>(pdu::simulation_address(1, 1), 91));
  t = frames_until_requests(node, t, 2);
  t = run_frames(node, t, 0.2);
  manager.collect();
  ASSERT_EQ(manager.acks.size(), 2u);
  EXPECT_EQ(manager.acks[1].response_flag, pdu::ResponseFlag::unable_to_comply);

  node.finish(t);
  std::ifstream events_file(dir / "events.csv");
  const std::string events((std::istreambuf_iterator<char>(events_file)), {});
  std::ifstream local_file(dir / "local.csv");
  std::string line;
  std::size_t rows_of_4_while_held = 0;
  std::getline(local_file, line);
  while (std::getline(local_file, line)) {
    const double row_t = std::stod(line.substr(0, line.find(',')));
    const std::string id =
        line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    if (id == "4" && row_t < kStartUnixS + 0.9) ++rows_of_4_while_held;
  }
  std::filesystem::remove_all(dir);
  EXPECT_NE(events.find(",created,1,1,4,0,,1:65533"), std::string::npos) << events;
  EXPECT_EQ(rows_of_4_while_held, 0u);
}

}  // namespace
}  // namespace disnode::node
