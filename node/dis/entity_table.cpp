#include "dis/entity_table.hpp"

#include <algorithm>

#include "pdu/timestamp.hpp"

namespace disnode::dis {

EntityTable::EntityTable(const EntityTableSettings& settings) : settings_(settings) {
  entities_.reserve(settings.entity_limit);
  motion_.reserve(settings.entity_limit);
  index_.reserve(settings.entity_limit);
}

void EntityTable::take(std::size_t i, const pdu::EntityState& pdu, const dyn::DrKinematics& report,
                       double frame_unix_s) {
  RemoteEntity& e = entities_[i];
  e.id = pdu.entity_id;
  e.entity_type = pdu.entity_type;
  e.force_id = pdu.force_id;
  e.marking = pdu.marking;
  e.appearance = pdu.appearance;
  e.timestamp = pdu.header.timestamp;
  e.across_freeze = false;
  ++e.pdus;
  e.report = report;
  // place the track at this frame: an absolute timestamp says how old the report is (a report
  // taken between frames is up to a frame newer than the last one, and is dead-reckoned back to
  // it; a clock further ahead is taken as that); a relative one (the sender's own clock)
  // cannot, so it is taken as current
  double age_s = 0;
  if (pdu::timestamp_reference(pdu.header.timestamp) == pdu::TimeReference::absolute) {
    age_s = std::max(-settings_.frame_step_s, timestamp_age_s(pdu.header.timestamp, frame_unix_s));
  }
  motion_[i].last_heard_unix_s = frame_unix_s;
  motion_[i].track.reset(e.report, settings_.frame_step_s, age_s);
}

void EntityTable::hold(double frozen_s) {
  for (Motion& m : motion_) m.last_heard_unix_s += frozen_s;
  for (RemoteEntity& e : entities_) e.across_freeze = true;
}

void EntityTable::remove(std::size_t i) {
  index_.erase(pdu::entity_key(entities_[i].id));
  if (i + 1 != entities_.size()) {
    entities_[i] = std::move(entities_.back());
    motion_[i] = std::move(motion_.back());
    index_[pdu::entity_key(entities_[i].id)] = i;
  }
  entities_.pop_back();
  motion_.pop_back();
}

}  // namespace disnode::dis
