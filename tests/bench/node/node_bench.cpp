// The node's own paths: BM_ReceiveLoopback, the full receive path (recvmmsg, decode, filter,
// entity table) on loopback multicast, to compare with BM_BareReceiveLoop; and BM_Frame, one
// whole frame with many local and remote aircraft. Loopback only: interface 127.0.0.1, TTL 0.

#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "config/aircraft_file.hpp"
#include "config/exercise.hpp"
#include "dis/dis_mapping.hpp"
#include "dynamics/geodesy.hpp"
#include "node/live/node.hpp"
#include "node/web/web_server.hpp"
#include "node/web/web_world.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {
namespace {

constexpr auto kStallTimeout = std::chrono::milliseconds(200);

// the node logs each join; ten thousand of them would bury the figures
const bool kQuiet = [] {
  spdlog::set_level(spdlog::level::warn);
  return true;
}();
constexpr double kStartUnixS = 1.8e9;  // any time: frames and timestamps share it

// An exercise of n piloted A-4s, trimmed, spread over a grid, on its own group and port.
config::Exercise bench_exercise(int aircraft, const char* group, std::uint16_t port) {
  config::Exercise exercise;
  exercise.specifications =
      config::load_aircraft_file(DISNODE_SOURCE_DIR "/config/aircraft/a4.dat").specifications;
  for (int i = 0; i < aircraft; ++i) {
    config::AircraftSetup setup;
    setup.initial.id = i + 1;
    setup.initial.type = 4;
    setup.initial.position_ned_m = {200.0 * (i % 32), 200.0 * (i / 32), -1000.0};
    setup.initial.velocity_body_mps = {150.0, 0.0, 0.0};
    setup.entity_type = exercise.specifications.front().entity_type;
    exercise.aircraft.push_back(setup);
  }
  exercise.network.transport.group = group;
  exercise.network.transport.port = port;
  exercise.network.site = 1;
  exercise.network.transport.receive_buffer_bytes = 64u << 20;
  exercise.network.entity_limit = 200000;
  // remote entities stay for the whole run: no timeouts inside a benchmark
  exercise.network.send_policy.heartbeat_s = 1e6;
  return exercise;
}

// ESPDUs of `entities` remote aircraft (sites 2, 3, ...: 60,000 a site) near the origin, all at
// one time; with spacing_m, on a square grid of that spacing (in ECEF x and y) instead of at one
// point.
std::vector<std::vector<std::byte>> remote_pdus(int entities, double unix_s, double spacing_m = 0) {
  std::vector<std::vector<std::byte>> out;
  pdu::EntityState pdu;
  pdu.entity_id.application = 1;
  pdu.location_ecef_m = {-2707135.985, -4353750.737, 3781611.558};
  pdu.linear_velocity_ecef_mps = {100.0F, 50.0F, 0.0F};
  pdu.dead_reckoning.algorithm = 8;
  pdu.dead_reckoning.angular_velocity_body_rps = {0.0F, 0.0F, 0.05F};
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  const pdu::Vec3d centre = pdu.location_ecef_m;
  const int side = static_cast<int>(std::ceil(std::sqrt(entities)));
  for (int e = 0; e < entities; ++e) {
    pdu.location_ecef_m = {centre[0] + spacing_m * (e % side - side / 2),
                           centre[1] + spacing_m * (e / side - side / 2), centre[2]};
    pdu.entity_id.site = static_cast<std::uint16_t>(2 + e / 60000);
    pdu.entity_id.entity = static_cast<std::uint16_t>(1 + e % 60000);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    out.push_back(std::move(bytes));
  }
  return out;
}

// Sends every datagram, in sendmmsg batches.
void send_all(Transport& sender, const std::vector<std::vector<std::byte>>& datagrams) {
  const std::vector<std::span<const std::byte>> views(datagrams.begin(), datagrams.end());
  sender.send_batch(views);
}

// Each iteration: a sender sends range(0) ESPDUs of 100 entities, newer than the last round
// (not timed); then one node frame takes them off the socket and into its entity table
// (timed). Stops with an error if any is lost.
void BM_ReceiveLoopback(benchmark::State& state) {
  const auto burst = static_cast<int>(state.range(0));
  const config::Exercise exercise = bench_exercise(0, "239.77.2.1", 23210);
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  TransportSettings sender_settings;
  sender_settings.group = "239.77.2.1";
  sender_settings.port = 23210;
  sender_settings.receive_buffer_bytes = 1;  // it hears itself on lo: drop that cheaply
  Transport sender(sender_settings);

  double unix_s = kStartUnixS;
  std::uint64_t expected = 0;
  for (auto _ : state) {
    // a burst: burst / 100 reports of each of 100 entities, 1 ms apart
    std::vector<std::vector<std::byte>> round;
    for (int k = 0; k < burst / 100; ++k) {
      unix_s += 1e-3;
      auto reports = remote_pdus(100, unix_s);
      round.insert(round.end(), reports.begin(), reports.end());
    }
    send_all(sender, round);
    expected += round.size();

    const auto start = std::chrono::steady_clock::now();
    while (node.counters().pdus_received < expected) {
      const std::uint64_t before = node.counters().pdus_received;
      node.frame(unix_s);
      if (node.counters().pdus_received == before &&
          !node.transport().wait_readable(kStallTimeout)) {
        break;
      }
    }
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (node.counters().pdus_received != expected || node.counters().dropped != 0) {
      state.SkipWithError("datagrams lost");
      break;
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(expected));
  state.counters["entities"] = static_cast<double>(node.entities().size());
}
BENCHMARK(BM_ReceiveLoopback)->Arg(1000)->UseManualTime()->Unit(benchmark::kMicrosecond);

// One frame of a node flying range(0) piloted A-4s while dead-reckoning range(1) remote
// aircraft: model steps, send policy, sends, dead reckoning; with `log_dir`, also every log of
// --log, written to files there by the log writer's thread. Items are frames.
enum class Measure { frames, seat_snapshots, whole_seat_snapshots };
// the grid the seat's snapshots are measured on: 100,000 over 316 km square
constexpr double kSeatSpacingM = 1000;

void run_frames(benchmark::State& state, const char* group, std::uint16_t port,
                const std::optional<std::filesystem::path>& log_dir,
                Measure measure = Measure::frames) {
  const auto local = static_cast<int>(state.range(0));
  const auto remote = static_cast<int>(state.range(1));
  const config::Exercise exercise = bench_exercise(local, group, port);
  boost::asio::io_context io;
  NodeOptions options;
  options.log_dir = log_dir;
  Node node(io, exercise, options);
  TransportSettings sender_settings;
  sender_settings.group = group;
  sender_settings.port = port;
  sender_settings.receive_buffer_bytes = 1;
  Transport sender(sender_settings);

  // the remote aircraft join in a few frames before timing starts
  double unix_s = kStartUnixS;
  const auto reports =
      remote_pdus(remote, unix_s, measure == Measure::frames ? 0.0 : kSeatSpacingM);
  for (std::size_t first = 0; first < reports.size(); first += 2000) {
    const std::size_t last = std::min(reports.size(), first + 2000);
    send_all(sender, {reports.begin() + static_cast<std::ptrdiff_t>(first),
                      reports.begin() + static_cast<std::ptrdiff_t>(last)});
    node.transport().wait_readable(kStallTimeout);
    node.frame(unix_s);
  }
  if (node.entities().size() != static_cast<std::size_t>(remote)) {
    state.SkipWithError("remote aircraft did not all join");
    return;
  }

  if (measure != Measure::frames) {
    // what the seat holds in full: everything, or what an update needs, as the server works it
    // out from the update before (web_server.cpp)
    SeatSnapshot world;
    SeatDetail detail;
    node.snapshot(unix_s, detail, world);
    if (measure == Measure::seat_snapshots) {
      detail.radius_m = detail_radius_m(world, entities_shown(world, {}, kMaxEntitiesPerUpdate),
                                        kMaxEntitiesPerUpdate);
    }
    for (auto _ : state) {
      node.snapshot(unix_s, detail, world);
      benchmark::DoNotOptimize(world);
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["in_full"] = static_cast<double>(world.facts.size());
    return;
  }
  for (auto _ : state) {
    unix_s += node.frame_step_s();
    node.frame(unix_s);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["pdus_sent_per_frame"] = benchmark::Counter(
      static_cast<double>(node.counters().pdus_sent), benchmark::Counter::kAvgIterations);
  if (log_dir) {
    node.finish(unix_s);
    std::ifstream in(*log_dir / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(in);
    const nlohmann::json& files = summary["log"]["files"];
    double written = 0, dropped = 0;
    for (const auto& [name, f] : files.items()) {
      written += f["rows_written"].get<double>();
      dropped += f["rows_dropped_queue_full"].get<double>() + f["rows_dropped_limit"].get<double>();
    }
    state.counters["log_rows_written"] = written;
    state.counters["log_rows_dropped"] = dropped;
  }
}

void BM_Frame(benchmark::State& state) {
  run_frames(state, "239.77.2.2", 23211, std::nullopt);
}
BENCHMARK(BM_Frame)->Args({1000, 10000})->Unit(benchmark::kMillisecond);

// The web seat's world snapshot (Node::snapshot) of range(0) local and range(1) remote aircraft
// 1 km apart, into the storage of the one before, as the frame loop takes it for each update and
// frame a page asks for: every entity's place, and in full the entities the update needs (the
// local aircraft and the remote ones a quarter beyond the 200th nearest; `in_full` counts them).
// Items are snapshots.
void BM_SeatSnapshot(benchmark::State& state) {
  run_frames(state, "239.77.2.4", 23213, std::nullopt, Measure::seat_snapshots);
}
BENCHMARK(BM_SeatSnapshot)
    ->Args({1, 10000})
    ->Args({1000, 10000})
    ->Args({1, 100000})
    ->Unit(benchmark::kMillisecond);

// BM_SeatSnapshot holding every entity in full, as the frame loop takes it for /api/entities.
void BM_SeatSnapshotWhole(benchmark::State& state) {
  run_frames(state, "239.77.2.6", 23215, std::nullopt, Measure::whole_seat_snapshots);
}
BENCHMARK(BM_SeatSnapshotWhole)->Args({1, 100000})->Unit(benchmark::kMillisecond);

// BM_Frame with --log: the rows of 1,000 local and 10,000 remote aircraft each frame go to
// local.csv, remote.csv and events.csv in a temporary folder (about 1.5 MB a frame; at the
// benchmark's pace the writer cannot keep up, and the frames it drops are counted, as in a run)
void BM_FrameWithLogs(benchmark::State& state) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("disnode_bench_logs_" + std::to_string(getpid()));
  run_frames(state, "239.77.2.3", 23212, dir);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_FrameWithLogs)->Args({1000, 10000})->Unit(benchmark::kMillisecond)->Iterations(300);

// One frame of a node whose 25 A-4s have fired both their missiles (range(1) = 50 in flight) at
// range(0) remote aircraft of the opposing force 4.5 to 5 km ahead, spread across 3 km: each
// missile guided against its target's dead-reckoned track and announced by the send rules, every
// local aircraft checked against every remote one for collision, on top of BM_Frame's work. 300
// frames (5 s), less than the missiles' flight to their targets: all stay in flight. Items are
// frames.
void BM_FrameWithMissiles(benchmark::State& state) {
  const auto remote = static_cast<int>(state.range(0));
  const auto missiles = static_cast<int>(state.range(1));
  const int shooters = (missiles + 1) / 2;
  config::Exercise exercise = bench_exercise(shooters, "239.77.2.5", 23214);
  for (int i = 0; i < shooters; ++i) {  // abreast, 100 m apart, heading north
    exercise.aircraft[static_cast<std::size_t>(i)].initial.position_ned_m = {0, 100.0 * i, -1000};
  }
  boost::asio::io_context io;
  Node node(io, exercise, NodeOptions{});
  TransportSettings sender_settings;
  sender_settings.group = "239.77.2.5";
  sender_settings.port = 23214;
  sender_settings.receive_buffer_bytes = 1;
  Transport sender(sender_settings);

  // the targets: A-4s of force 2 flying north, spread 4.5 to 5 km north of the shooters
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(
      exercise.origin.latitude_deg, exercise.origin.longitude_deg, exercise.origin.altitude_m));
  double unix_s = kStartUnixS;
  std::vector<std::vector<std::byte>> reports;
  pdu::EntityState pdu;
  pdu.entity_id = {2, 1, 0};
  pdu.force_id = 2;
  pdu.entity_type = exercise.specifications.front().entity_type;
  pdu.dead_reckoning.algorithm = 2;  // FPW
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  const Eigen::Vector3d velocity = plane.ecef_vector_from_ned({150, 0, 0});
  pdu.linear_velocity_ecef_mps = dis::to_wire_f32(velocity);
  for (int e = 0; e < remote; ++e) {
    const Eigen::Vector3d at =
        plane.ecef_from_ned({4500.0 + 0.5 * e, 60.0 * (e % 50) - 200, -1000.0 - e % 7});
    pdu.entity_id.site = static_cast<std::uint16_t>(2 + e / 60000);
    pdu.entity_id.entity = static_cast<std::uint16_t>(1 + e % 60000);
    pdu.location_ecef_m = dis::to_wire_f64(at);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    reports.push_back(std::move(bytes));
  }
  send_all(sender, reports);
  node.transport().wait_readable(kStallTimeout);
  node.frame(unix_s);
  if (node.entities().size() != static_cast<std::size_t>(remote)) {
    state.SkipWithError("remote aircraft did not all join");
    return;
  }
  for (int k = 0; k < missiles; ++k)
    node.fire(static_cast<std::size_t>(k / 2), config::Weapon::missile);
  unix_s += node.frame_step_s();
  node.frame(unix_s);
  if (node.battle().missiles().size() != static_cast<std::size_t>(missiles)) {
    state.SkipWithError("not every missile was fired");
    return;
  }

  for (auto _ : state) {
    unix_s += node.frame_step_s();
    node.frame(unix_s);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["missiles_in_flight"] = static_cast<double>(node.battle().missiles().size());
}
BENCHMARK(BM_FrameWithMissiles)->Args({1000, 50})->Unit(benchmark::kMillisecond)->Iterations(300);

}  // namespace
}  // namespace disnode::node
