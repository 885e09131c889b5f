// A battlefield of 100,000 entities from one node's seat. BM_EntityTable: one frame of dead
// reckoning every remote entity of a full table. BM_ReceiveAreaOfInterest: one second of the
// battlefield's traffic as a node with an area of interest receives it (only the PDUs of the
// cells whose groups it holds reach it, as an IGMP-snooping switch delivers them): each frame's
// PDUs decoded and taken into the entity table, and the table dead-reckoned, 60 frames. No
// sockets: the receive path's socket cost is BM_ReceiveLoopback's.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

#include "config/exercise.hpp"
#include "dis/entity_table.hpp"
#include "dynamics/geodesy.hpp"
#include "node/net/area_of_interest.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {
namespace {

constexpr double kBattleStartUnixS = 1.8e9;
constexpr double kFrameS = 1.0 / 60;
// each entity's PDUs a second: a mix of aircraft in steady turns (a heartbeat each 5 s) and
// manoeuvring ones (several a second)
constexpr int kPdusPerEntitySecond = 2;

// An entity of the battlefield: where it is on the tangent plane, and its PDU's bytes.
struct Entity {
  Eigen::Vector3d position_ned_m;
  std::vector<std::byte> bytes;
};

// `count` aircraft spread uniformly over a square of side_m centred on the origin, each flying
// at 200 m/s in a gentle turn (RVW), its PDU stamped at unix_s.
std::vector<Entity> battlefield(int count, double side_m, double unix_s) {
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(36.6, -121.9, 0));
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> place(-0.5 * side_m, 0.5 * side_m);
  std::vector<Entity> entities;
  pdu::EntityState pdu;
  pdu.dead_reckoning.algorithm = 4;  // RVW
  pdu.dead_reckoning.angular_velocity_body_rps = {0.0F, 0.0F, 0.05F};
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  for (int e = 0; e < count; ++e) {
    pdu.entity_id = {static_cast<std::uint16_t>(2 + e / 60000), 1,
                     static_cast<std::uint16_t>(1 + e % 60000)};
    const Eigen::Vector3d ned(place(random), place(random), -3000);
    const Eigen::Vector3d ecef = plane.ecef_from_ned(ned);
    const Eigen::Vector3d velocity = plane.ecef_vector_from_ned({200, 0, 0});
    pdu.location_ecef_m = {ecef.x(), ecef.y(), ecef.z()};
    pdu.linear_velocity_ecef_mps = {static_cast<float>(velocity.x()),
                                    static_cast<float>(velocity.y()),
                                    static_cast<float>(velocity.z())};
    Entity& entity = entities.emplace_back();
    entity.position_ned_m = ned;
    entity.bytes.resize(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, entity.bytes);
  }
  return entities;
}

dis::EntityTable full_table(std::size_t limit) {
  return dis::EntityTable({.entity_limit = limit, .frame_step_s = kFrameS, .timeout_s = 1e9});
}

void BM_EntityTable(benchmark::State& state) {
  const auto count = static_cast<int>(state.range(0));
  const std::vector<Entity> entities = battlefield(count, 1e6, kBattleStartUnixS);
  dis::EntityTable table = full_table(static_cast<std::size_t>(count));
  pdu::EntityState pdu;
  for (const Entity& e : entities) {
    pdu::decode_entity_state(e.bytes, pdu);
    table.apply(pdu, kBattleStartUnixS, [](const dis::RemoteEntity&) {});
  }
  if (table.size() != static_cast<std::size_t>(count)) {
    state.SkipWithError("not every entity joined");
    return;
  }
  double unix_s = kBattleStartUnixS;
  for (auto _ : state) {
    unix_s += kFrameS;
    table.advance(unix_s, [](const dis::RemoteEntity&) {});
    benchmark::DoNotOptimize(table.track_of(table.entities().front()).location_ecef_m());
  }
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_EntityTable)->Arg(100000)->Unit(benchmark::kMicrosecond);

// One second of the battlefield's traffic taken in by a node at the origin: with `interest`,
// only that of the cells whose groups it holds (the default area of interest: within 20 km);
// without, everything.
void receive_one_second(benchmark::State& state, bool interest_on) {
  // 100,000 aircraft over 1,000 km square, 10 km cells: 10 a cell
  const auto count = static_cast<int>(state.range(0));
  const std::vector<Entity> entities = battlefield(count, 1e6, kBattleStartUnixS);
  const config::AreaOfInterest area;
  Interest interest(area);
  std::vector<std::uint32_t> join, leave;
  const std::vector<Eigen::Vector3d> own = {{0, 0, -3000}};
  interest.update(own, join, leave);
  std::vector<const Entity*> heard;
  for (const Entity& e : entities) {
    const CellGroups& cells = interest.cells();
    const std::uint32_t group = cells.group_of(cells.cell_of(e.position_ned_m));
    if (!interest_on || std::binary_search(interest.held().begin(), interest.held().end(), group)) {
      heard.push_back(&e);
    }
  }
  dis::EntityTable table = full_table(static_cast<std::size_t>(count));
  pdu::EntityState pdu;
  double unix_s = kBattleStartUnixS;
  const std::size_t per_second = heard.size() * kPdusPerEntitySecond;
  for (auto _ : state) {
    // each entity heard kPdusPerEntitySecond times in the second, spread over its 60 frames
    for (std::size_t frame = 0; frame < 60; ++frame) {
      unix_s += kFrameS;
      for (std::size_t k = frame; k < per_second; k += 60) {
        pdu::decode_entity_state(heard[k % heard.size()]->bytes, pdu);
        pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
        table.apply(pdu, unix_s, [](const dis::RemoteEntity&) {});
      }
      table.advance(unix_s, [](const dis::RemoteEntity&) {});
    }
    benchmark::DoNotOptimize(table.size());
  }
  state.counters["entities_heard"] = static_cast<double>(heard.size());
  state.counters["groups_held"] = static_cast<double>(interest.held().size());
  state.counters["pdus_per_s"] = static_cast<double>(per_second);
}

void BM_ReceiveAreaOfInterest(benchmark::State& state) {
  receive_one_second(state, true);
}
BENCHMARK(BM_ReceiveAreaOfInterest)->Arg(100000)->Unit(benchmark::kMillisecond);

// its control: the same node hearing the whole battlefield (one group, or interest everywhere)
void BM_ReceiveEverything(benchmark::State& state) {
  receive_one_second(state, false);
}
BENCHMARK(BM_ReceiveEverything)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace disnode::node
