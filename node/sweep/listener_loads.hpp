#pragma once
// The receiving side of a sweep's configuration: what each node would hear. Every one of the
// scenario's own aircraft (not a [sweep.crowd]'s, which only sends, as `disnode crowd` does) is
// one node. With an area of interest a node holds the groups of the cells around its aircraft,
// judged every kInterestPeriodS by the node's own rule (node/net/area_of_interest.hpp), and
// hears every PDU sent to a group it holds while it holds it; without, it hears every PDU. A
// node never hears its own. Each cell's traffic is counted too: the PDUs sent to its group
// from aircraft in it, and a crossing's copy to the group left.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "config/exercise.hpp"
#include "node/net/area_of_interest.hpp"

namespace disnode::node {

// What one receiving node heard over a configuration.
struct ListenerLoad {
  std::uint64_t pdus = 0, frame_bytes = 0;  // heard (kFrameOverheadBytes each more than the PDU)
  std::uint64_t others_pdus = 0;            // every other aircraft's PDUs (a copy counted once)
  std::uint64_t groups_sum = 0;             // groups held, summed over the periods
  std::uint64_t groups_max = 0;
  std::uint64_t periods = 0;
};

// The PDUs sent to one cell's group.
struct CellTraffic {
  std::uint64_t pdus = 0, frame_bytes = 0;
};

class ListenerLoads {
 public:
  // The first `listeners` aircraft are the nodes; `area` nullopt: no area of interest.
  ListenerLoads(std::size_t listeners, const std::optional<config::AreaOfInterest>& area);

  // At each frame, before its sends: every kInterestPeriodS from the first frame, the period
  // gone is added up and each node judges its groups again from where its aircraft is
  // (positions of every aircraft, NED).
  void frame(double t_s, std::span<const Eigen::Vector3d> positions_ned_m);

  // Aircraft i sends a PDU of frame_bytes from where it is; the group it goes to, and after a
  // crossing the group it left too (area of interest only: the cells of each, as
  // cells().cell_of says).
  void sent(std::size_t i, std::uint16_t frame_bytes, const Cell& cell,
            const std::optional<Cell>& left = std::nullopt);

  // Adds up the last period: the loads are whole.
  void finish();

  std::span<const ListenerLoad> loads() const { return loads_; }
  // The cells' traffic, in (north, east) order (area of interest only).
  const std::map<std::pair<std::int64_t, std::int64_t>, CellTraffic>& cells_traffic() const {
    return cells_traffic_;
  }
  const std::optional<CellGroups>& cells() const { return cells_; }

 private:
  // a group's index among those seen (area of interest), 0 without
  std::uint32_t slot_of(std::uint32_t group);
  void add(std::size_t i, std::uint32_t slot, std::uint16_t frame_bytes);
  void add_up_period();

  std::optional<CellGroups> cells_;
  std::vector<Interest> interests_;                         // of each node (area of interest)
  std::vector<std::vector<std::uint32_t>> held_slots_;      // of each node
  std::unordered_map<std::uint32_t, std::uint32_t> slots_;  // group -> slot
  std::vector<CellTraffic> period_;                         // this period's traffic of each slot
  struct Own {
    std::uint32_t slot;
    std::uint16_t frame_bytes;
  };
  std::vector<std::vector<Own>> own_;    // each node's own sends this period
  std::uint64_t period_pdus_ = 0;        // sent this period, copies not counted
  std::vector<std::uint64_t> own_pdus_;  // of each node, this period, copies not counted
  double next_period_s_ = 0;
  bool started_ = false;
  std::vector<ListenerLoad> loads_;
  std::map<std::pair<std::int64_t, std::int64_t>, CellTraffic> cells_traffic_;
  std::vector<std::uint32_t> join_, leave_;  // reused
};

}  // namespace disnode::node
