#pragma once
// What a process tells the others about its own entities: per local entity one send scheduler
// (the same dead reckoning its receivers run) and one Entity State PDU whose identity fields are
// filled once. Used by `disnode run` (to the network) and `disnode fly --pdus` (to a pcap).

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dynamics/send_policy.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::dis {

// Who one local entity is on the network, and how its receivers dead-reckon it.
struct LocalEntity {
  pdu::EntityId entity_id;  // entity number in pdu::kMinIdNumber..kMaxIdNumber (1..65533)
  pdu::EntityType entity_type;
  std::uint8_t force_id = 1;  // DIS force: 0 other, 1 friendly, 2 opposing, 3 neutral
  std::string marking;        // call sign, at most 11 ASCII characters (longer is cut)
  dyn::DrAlgorithm algorithm = dyn::DrAlgorithm::rvb;
};

// What every PDU of one announcer shares.
struct AnnouncerSettings {
  pdu::ProtocolVersion protocol_version = pdu::ProtocolVersion::v7;
  std::uint8_t exercise_id = 1;
  dyn::SendPolicy send_policy;  // thresholds, heartbeat; its algorithm is each entity's own
  // absolute: UNIX time, a clock common to all; relative: each sender's own (simulation) time
  pdu::TimeReference time_reference = pdu::TimeReference::absolute;
};

class Announcer {
 public:
  // One scheduler and PDU per entity, in this order (the index of every call below).
  Announcer(std::span<const LocalEntity> entities, const AnnouncerSettings& settings);

  // The encoded PDU to send for aircraft i at this truth, or empty when no rule fires (with
  // `now`, one whatever the rules say: dyn::SendScheduler::update); `reason` says which did. The
  // bytes stay valid until the next call.
  std::span<const std::byte> update(std::size_t i, const dyn::EntityTruth& truth,
                                    dyn::SendReason& reason, bool now = false);

  // Takes back aircraft i's PDU of the last update(), which the network refused: the next
  // update() judges the send rules as if it had never been sent, and the counts forget it.
  void take_back(std::size_t i);

  // The encoded last PDU of aircraft i, its appearance marked deactivated.
  std::span<const std::byte> deactivate(std::size_t i, const dyn::EntityTruth& truth);

  // The encoded PDU of aircraft i at this truth with its appearance bits under `mask` set to
  // `bits`, for right away (it was hit, or crashed: peers should see it at once). Every later
  // PDU of it keeps them.
  std::span<const std::byte> set_appearance(std::size_t i, std::uint32_t mask, std::uint32_t bits,
                                            const dyn::EntityTruth& truth);

  // Starts aircraft i's announcing afresh, as a new entity: its next update() sends at once,
  // and its appearance is clear again (but for the frozen bit, which set_frozen keeps).
  void restart(std::size_t i);

  // Marks every later PDU frozen (appearance bit 21) or no longer.
  void set_frozen(bool frozen);

  // Makes aircraft i's first heartbeat come early_s sooner (dyn::SendScheduler).
  void stagger_first_heartbeat(std::size_t i, double early_s) {
    schedulers_[i].stagger_first_heartbeat(early_s);
  }
  // The send scheduler of aircraft i (its due() says whether update() would send).
  const dyn::SendScheduler& scheduler(std::size_t i) const { return schedulers_[i]; }
  // The PDU last encoded for aircraft i.
  const pdu::EntityState& pdu(std::size_t i) const { return outgoing_[i]; }
  // PDUs encoded for aircraft i so far.
  std::uint64_t sent(std::size_t i) const { return sent_[i]; }
  // PDUs encoded for each send reason, indexed by dyn::SendReason.
  const std::array<std::uint64_t, dyn::kSendReasonCount>& reasons() const { return reasons_; }
  std::size_t size() const { return outgoing_.size(); }

 private:
  std::span<const std::byte> encode(std::size_t i, const dyn::DrKinematics& report, double time_s);

  pdu::TimeReference time_reference_;
  std::vector<dyn::SendScheduler> schedulers_;
  std::vector<pdu::EntityState> outgoing_;
  std::vector<std::uint64_t> sent_;
  std::vector<dyn::SendReason> last_reason_;
  std::array<std::uint64_t, dyn::kSendReasonCount> reasons_{};
  std::array<std::byte, pdu::kMaxPduSize> buffer_{};
};

}  // namespace disnode::dis
