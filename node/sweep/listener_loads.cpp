#include "node/sweep/listener_loads.hpp"

#include <algorithm>

namespace disnode::node {

ListenerLoads::ListenerLoads(std::size_t listeners,
                             const std::optional<config::AreaOfInterest>& area)
    : held_slots_(listeners), own_(listeners), own_pdus_(listeners, 0), loads_(listeners) {
  if (area) {
    cells_.emplace(*area);
    interests_.assign(listeners, Interest(*area));
  } else {
    // one group for everything, held by every node all along
    period_.resize(1);
    for (std::vector<std::uint32_t>& held : held_slots_) held = {0};
  }
}

std::uint32_t ListenerLoads::slot_of(std::uint32_t group) {
  const auto [at, added] = slots_.try_emplace(group, static_cast<std::uint32_t>(slots_.size()));
  if (added) period_.emplace_back();
  return at->second;
}

void ListenerLoads::frame(double t_s, std::span<const Eigen::Vector3d> positions_ned_m) {
  if (started_ && t_s < next_period_s_) return;
  if (started_) add_up_period();
  started_ = true;
  next_period_s_ = t_s + kInterestPeriodS;
  for (std::size_t n = 0; n < loads_.size(); ++n) {
    if (cells_) {
      interests_[n].update(positions_ned_m.subspan(n, 1), join_, leave_);
      if (!join_.empty() || !leave_.empty()) {
        std::vector<std::uint32_t>& held = held_slots_[n];
        held.clear();
        for (const std::uint32_t group : interests_[n].held()) held.push_back(slot_of(group));
        std::sort(held.begin(), held.end());
      }
    }
    ListenerLoad& load = loads_[n];
    load.groups_sum += held_slots_[n].size();
    load.groups_max = std::max<std::uint64_t>(load.groups_max, held_slots_[n].size());
    ++load.periods;
  }
}

void ListenerLoads::add(std::size_t i, std::uint32_t slot, std::uint16_t frame_bytes) {
  ++period_[slot].pdus;
  period_[slot].frame_bytes += frame_bytes;
  if (i < own_.size()) own_[i].push_back({slot, frame_bytes});
}

void ListenerLoads::sent(std::size_t i, std::uint16_t frame_bytes, const Cell& cell,
                         const std::optional<Cell>& left) {
  ++period_pdus_;
  if (i < own_pdus_.size()) ++own_pdus_[i];
  if (!cells_) {
    add(i, 0, frame_bytes);
    return;
  }
  for (const Cell* c : {&cell, left ? &*left : nullptr}) {
    if (c == nullptr) continue;
    add(i, slot_of(cells_->group_of(*c)), frame_bytes);
    CellTraffic& traffic = cells_traffic_[{c->north, c->east}];
    ++traffic.pdus;
    traffic.frame_bytes += frame_bytes;
  }
}

void ListenerLoads::add_up_period() {
  for (std::size_t n = 0; n < loads_.size(); ++n) {
    const std::vector<std::uint32_t>& held = held_slots_[n];
    ListenerLoad& load = loads_[n];
    for (const std::uint32_t slot : held) {
      load.pdus += period_[slot].pdus;
      load.frame_bytes += period_[slot].frame_bytes;
    }
    // but its own
    for (const Own& own : own_[n]) {
      if (std::binary_search(held.begin(), held.end(), own.slot)) {
        --load.pdus;
        load.frame_bytes -= own.frame_bytes;
      }
    }
    own_[n].clear();
    load.others_pdus += period_pdus_ - own_pdus_[n];
    own_pdus_[n] = 0;
  }
  std::fill(period_.begin(), period_.end(), CellTraffic{});
  period_pdus_ = 0;
}

void ListenerLoads::finish() {
  if (started_) add_up_period();
}

}  // namespace disnode::node
