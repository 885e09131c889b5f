#include "node/announcer.hpp"

#include <cassert>

#include "node/dis_mapping.hpp"

namespace disnode::node {

Announcer::Announcer(const LocalFlight& flight, const config::NetworkSettings& network,
                     pdu::TimeReference time_reference, std::optional<dyn::DrAlgorithm> algorithm)
    : time_reference_(time_reference) {
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    const config::AircraftSetup& setup = flight.setup(i);
    // the exercise parser keeps ids inside the entity numbers of DIS
    assert(setup.initial.id >= pdu::kMinIdNumber && setup.initial.id <= pdu::kMaxIdNumber);
    dyn::SendPolicy policy = network.send_policy;
    policy.algorithm = algorithm.value_or(setup.dr_algorithm);
    schedulers_.emplace_back(policy);

    pdu::EntityState& pdu = outgoing_.emplace_back();
    pdu.header.protocol_version =
        network.dis_version == 6 ? pdu::ProtocolVersion::v6 : pdu::ProtocolVersion::v7;
    pdu.header.exercise_id = network.exercise_id;
    pdu.entity_id = {network.site, network.application,
                     static_cast<std::uint16_t>(setup.initial.id)};
    pdu.force_id = setup.force_id;
    pdu.entity_type = setup.entity_type;
    pdu.marking.assign(setup.marking);
  }
  sent_.assign(outgoing_.size(), 0);
  last_reason_.assign(outgoing_.size(), dyn::SendReason::none);
}

std::span<const std::byte> Announcer::update(std::size_t i, const dyn::EntityTruth& truth,
                                             dyn::SendReason& reason) {
  reason = schedulers_[i].update(truth);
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

std::span<const std::byte> Announcer::destroy(std::size_t i, const dyn::EntityTruth& truth) {
  outgoing_[i].appearance =
      (outgoing_[i].appearance & ~kAppearanceDamageMask) | kAppearanceDestroyed;
  return encode(i, dyn::kinematics_for_pdu(truth, schedulers_[i].policy().algorithm), truth.time_s);
}

std::span<const std::byte> Announcer::encode(std::size_t i, const dyn::DrKinematics& report,
                                             double time_s) {
  pdu::EntityState& pdu = outgoing_[i];
  write_kinematics(report, pdu);
  pdu.header.timestamp = pdu::encode_timestamp(time_s, time_reference_);
  ++sent_[i];
  return {buffer_.data(), pdu::encode_entity_state(pdu, buffer_)};
}

}  // namespace disnode::node
