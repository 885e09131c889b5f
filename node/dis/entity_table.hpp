#pragma once
// The remote entities this node knows, dead-reckoned frame by frame (DIS world = ECEF). Bounded:
// past its limit new entities are refused while known ones keep working. Allocation happens only
// when an entity joins.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "dis/dis_mapping.hpp"
#include "dynamics/dead_reckoning.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::dis {

// Settings of the entity table; the defaults are the standard's for air platforms.
struct EntityTableSettings {
  std::size_t entity_limit = 10000;  // remote entities held at most
  double frame_step_s = 1.0 / 60;    // the frame loop's step, for dead reckoning
  double timeout_s = 12.0;           // heartbeat 5 s times HBT_TIMEOUT_MPLIER 2.4
  // How far ahead of the receiver's clock a timestamp may be, s: an absolute timestamp ahead of
  // the frame time by more, or a relative one ahead of the entity's report by more than the time
  // since that report was taken, is refused (Arrival::future)
  double max_ahead_s = 1.0;
};

// Dead-reckoning error of one entity, measured against the truth in each of its next PDUs.
struct DrErrorStats {
  std::uint64_t samples = 0;
  double sum_sq_position_m2 = 0, max_position_m = 0;
  double sum_sq_orientation_rad2 = 0, max_orientation_rad = 0;

  void add(double position_m, double orientation_rad) {
    ++samples;
    sum_sq_position_m2 += position_m * position_m;
    max_position_m = std::max(max_position_m, position_m);
    sum_sq_orientation_rad2 += orientation_rad * orientation_rad;
    max_orientation_rad = std::max(max_orientation_rad, orientation_rad);
  }
  double rms_position_m() const {
    return samples ? std::sqrt(sum_sq_position_m2 / static_cast<double>(samples)) : 0;
  }
  double rms_orientation_rad() const {
    return samples ? std::sqrt(sum_sq_orientation_rad2 / static_cast<double>(samples)) : 0;
  }
};

// What the table holds of a remote entity: its last report. Where dead reckoning puts it now is
// EntityTable::track_of.
struct RemoteEntity {
  pdu::EntityId id;
  pdu::EntityType entity_type;
  std::uint8_t force_id = 0;
  pdu::Marking marking;
  std::uint32_t appearance = 0;  // of the PDU held: damage, smoke, flaming, frozen
  std::uint32_t timestamp = 0;   // of the PDU held
  std::uint64_t pdus = 0;        // PDUs taken
  dyn::DrKinematics report;      // what the PDU held reports
  DrErrorStats error;
  bool across_freeze = false;  // the next report comes after a freeze: no error sample of it
};

// What became of one PDU given to the table.
enum class Arrival : std::uint8_t {
  joined,     // a new entity
  updated,    // a newer report of a known one
  duplicate,  // the same timestamp as the report held
  stale,      // older than the report held
  refused,    // new, but the table is full
  left,       // its appearance says deactivated: removed at once
  future,     // stamped further ahead than max_ahead_s: refused (a clock off, or a lie)
};

class EntityTable {
 public:
  explicit EntityTable(const EntityTableSettings& settings);

  // Takes a decoded ESPDU at the current frame's time; the entity's track restarts at the
  // report and is placed at this frame. `left` hands over the entity's last state.
  template <typename OnLeft>
  Arrival apply(const pdu::EntityState& pdu, double frame_unix_s, OnLeft&& on_left);

  // Moves every track on by one frame and removes entities silent for longer than the timeout,
  // handing each to on_timeout(const RemoteEntity&) first.
  template <typename OnTimeout>
  void advance(double frame_unix_s, OnTimeout&& on_timeout) {
    visit_and_advance([](const RemoteEntity&, const dyn::DrTrack&) {}, frame_unix_s, on_timeout);
  }

  // visit(const RemoteEntity&, const dyn::DrTrack&) sees every entity and its track as they are
  // in this frame, then advance() moves it on to the next frame's time: the two loops over the
  // table in one.
  template <typename Visit, typename OnTimeout>
  void visit_and_advance(Visit&& visit, double next_frame_unix_s, OnTimeout&& on_timeout);

  // The exercise was frozen for frozen_s and the tracks held still: the silence does not count
  // towards the timeout, and the dead-reckoning error of the report after it, which the freeze
  // makes meaningless, is not counted.
  void hold(double frozen_s);

  std::span<const RemoteEntity> entities() const { return entities_; }
  // Where dead reckoning puts e, one of entities() (or one handed to a callback), at the current
  // frame.
  const dyn::DrTrack& track_of(const RemoteEntity& e) const { return motion_[index_of(e)].track; }
  // The frame time e's last PDU was taken.
  double last_heard_unix_s(const RemoteEntity& e) const {
    return motion_[index_of(e)].last_heard_unix_s;
  }
  // The entity of this ID, or nullptr.
  const RemoteEntity* find(const pdu::EntityId& id) const {
    const auto found = index_.find(pdu::entity_key(id));
    return found == index_.end() ? nullptr : &entities_[found->second];
  }
  std::size_t size() const { return entities_.size(); }
  const EntityTableSettings& settings() const { return settings_; }

 private:
  // restarts entity i's track from pdu (whose kinematics are `report`), placed at frame_unix_s
  void take(std::size_t i, const pdu::EntityState& pdu, const dyn::DrKinematics& report,
            double frame_unix_s);
  // removes entities_[i], keeping the index right
  void remove(std::size_t i);
  std::size_t index_of(const RemoteEntity& e) const {
    assert(&e >= entities_.data() && &e < entities_.data() + entities_.size());
    return static_cast<std::size_t>(&e - entities_.data());
  }

  // What the frame loop reads and moves of every entity each frame, in an array of its own: the
  // loop streams through 240 bytes an entity instead of picking them out of the 480 of each
  // report (BM_EntityTable: twice as fast at 100,000; docs/performance.md)
  struct Motion {
    double last_heard_unix_s = 0;  // frame time its last PDU was taken
    dyn::DrTrack track;            // where dead reckoning puts it at the current frame
  };

  EntityTableSettings settings_;
  std::vector<RemoteEntity> entities_;                    // dense
  std::vector<Motion> motion_;                            // motion_[i] is entities_[i]'s
  std::unordered_map<std::uint64_t, std::size_t> index_;  // key -> position in entities_
};

template <typename OnLeft>
Arrival EntityTable::apply(const pdu::EntityState& pdu, double frame_unix_s, OnLeft&& on_left) {
  const std::uint32_t timestamp = pdu.header.timestamp;
  const bool absolute = pdu::timestamp_reference(timestamp) == pdu::TimeReference::absolute;
  // an absolute time is judged against this clock, before anything else: one report from the
  // future would otherwise make every genuine one after it look stale
  if (absolute && timestamp_age_s(timestamp, frame_unix_s) < -settings_.max_ahead_s) {
    return Arrival::future;
  }
  const auto found = index_.find(pdu::entity_key(pdu.entity_id));
  const bool deactivated = (pdu.appearance & kAppearanceDeactivated) != 0;
  if (found == index_.end()) {
    if (deactivated) return Arrival::stale;  // leaving before it was ever seen: nothing to do
    if (entities_.size() >= settings_.entity_limit) return Arrival::refused;
    index_.emplace(pdu::entity_key(pdu.entity_id), entities_.size());
    entities_.emplace_back();
    motion_.emplace_back();
    take(entities_.size() - 1, pdu, read_kinematics(pdu), frame_unix_s);
    return Arrival::joined;
  }
  const std::size_t i = found->second;
  RemoteEntity& e = entities_[i];
  const double newer_by_s = timestamp_difference_s(e.timestamp, timestamp);
  if (!absolute) {
    // the sender's own clock: it runs at most as fast as this one since the report held
    const double ahead_s = newer_by_s - (frame_unix_s - motion_[i].last_heard_unix_s);
    if (ahead_s > settings_.max_ahead_s) return Arrival::future;
    // far behind it is no late copy but a clock that went back (a restarted sender, or a
    // report held from a lying one): the entity starts again from this report
    if (ahead_s < -settings_.max_ahead_s && !deactivated) {
      take(i, pdu, read_kinematics(pdu), frame_unix_s);
      return Arrival::updated;
    }
  }
  if (newer_by_s < 0) return Arrival::stale;
  // before the duplicate test: the owner's last frame may have sent a report at the same time
  if (deactivated) {
    on_left(static_cast<const RemoteEntity&>(e));
    remove(i);
    return Arrival::left;
  }
  if (newer_by_s == 0) return Arrival::duplicate;
  // how far off dead reckoning was, at the time of this report
  const dyn::DrKinematics next = read_kinematics(pdu);
  if (!e.across_freeze) {
    const dyn::DrPose predicted = dyn::dead_reckon(e.report, newer_by_s);
    e.error.add(dyn::position_error_m(predicted.location_ecef_m, next.location_ecef_m),
                dyn::orientation_error_rad(predicted.orientation, next.orientation));
  }
  take(i, pdu, next, frame_unix_s);
  return Arrival::updated;
}

template <typename Visit, typename OnTimeout>
void EntityTable::visit_and_advance(Visit&& visit, double next_frame_unix_s,
                                    OnTimeout&& on_timeout) {
  for (std::size_t i = 0; i < entities_.size();) {
    Motion& m = motion_[i];
    visit(static_cast<const RemoteEntity&>(entities_[i]),
          static_cast<const dyn::DrTrack&>(m.track));
    if (next_frame_unix_s - m.last_heard_unix_s > settings_.timeout_s) {
      on_timeout(static_cast<const RemoteEntity&>(entities_[i]));
      remove(i);  // the last entity, not yet visited, moves to i: look at i again
      continue;
    }
    m.track.advance();
    ++i;
  }
}

}  // namespace disnode::dis
