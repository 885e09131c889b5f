#include "dis/announcer.hpp"

#include <cassert>

#include "dis/dis_mapping.hpp"
#include "dis/management.hpp"

namespace disnode::dis {

Announcer::Announcer(std::span<const LocalEntity> entities, const AnnouncerSettings& settings)
    : time_reference_(settings.time_reference) {
  for (const LocalEntity& entity : entities) {
    assert(entity.entity_id.entity >= pdu::kMinIdNumber &&
           entity.entity_id.entity <= pdu::kMaxIdNumber);
    dyn::SendPolicy policy = settings.send_policy;
    policy.algorithm = entity.algorithm;
    schedulers_.emplace_back(policy);

    pdu::EntityState& pdu = outgoing_.emplace_back();
    pdu.header.protocol_version = settings.protocol_version;
    pdu.header.exercise_id = settings.exercise_id;
    pdu.entity_id = entity.entity_id;
    pdu.force_id = entity.force_id;
    pdu.entity_type = entity.entity_type;
    pdu.marking.assign(entity.marking);
  }
  sent_.assign(outgoing_.size(), 0);
  last_reason_.assign(outgoing_.size(), dyn::SendReason::none);
}

std::span<const std::byte> Announcer::update(std::size_t i, const dyn::EntityTruth& truth,
                                             dyn::SendReason& reason, bool now) {
  reason = schedulers_[i].update(truth, now);
  if (reason == dyn::SendReason::none) return {};
  ++reasons_[static_cast<std::size_t>(reason)];
  last_reason_[i] = reason;
  return encode(i, schedulers_[i].last_sent(), truth.time_s);
}

void Announcer::take_back(std::size_t i) {
  schedulers_[i].take_back();
  --sent_[i];
  --reasons_[static_cast<std::size_t>(last_reason_[i])];
}

std::span<const std::byte> Announcer::deactivate(std::size_t i, const dyn::EntityTruth& truth) {
  outgoing_[i].appearance |= kAppearanceDeactivated;
  return encode(i, dyn::kinematics_for_pdu(truth, schedulers_[i].policy().algorithm), truth.time_s);
}

std::span<const std::byte> Announcer::set_appearance(std::size_t i, std::uint32_t mask,
                                                     std::uint32_t bits,
                                                     const dyn::EntityTruth& truth) {
  outgoing_[i].appearance = (outgoing_[i].appearance & ~mask) | (bits & mask);
  return encode(i, dyn::kinematics_for_pdu(truth, schedulers_[i].policy().algorithm), truth.time_s);
}

void Announcer::restart(std::size_t i) {
  schedulers_[i] = dyn::SendScheduler(schedulers_[i].policy());
  outgoing_[i].appearance &= kAppearanceFrozen;
}

void Announcer::set_frozen(bool frozen) {
  for (pdu::EntityState& pdu : outgoing_) {
    pdu.appearance =
        frozen ? pdu.appearance | kAppearanceFrozen : pdu.appearance & ~kAppearanceFrozen;
  }
}

std::span<const std::byte> Announcer::encode(std::size_t i, const dyn::DrKinematics& report,
                                             double time_s) {
  pdu::EntityState& pdu = outgoing_[i];
  write_kinematics(report, pdu);
  pdu.header.timestamp = pdu::encode_timestamp(time_s, time_reference_);
  ++sent_[i];
  return {buffer_.data(), pdu::encode_entity_state(pdu, buffer_)};
}

}  // namespace disnode::dis
