#pragma once
// What a process tells the others about its own aircraft: per local aircraft one send scheduler
// (the same dead reckoning its receivers run) and one Entity State PDU whose identity fields are
// filled once. Used by `disnode run` (to the network) and `disnode fly --pdus` (to a pcap).

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "config/exercise.hpp"
#include "dynamics/send_policy.hpp"
#include "node/local_flight.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::node {

class Announcer {
 public:
  // One scheduler and PDU per aircraft of the flight, with the [network] table's identity,
  // version and send policy (each aircraft's own DR algorithm unless `algorithm` names one for
  // all). Timestamps are absolute (UNIX time, a common clock) or relative (simulation time).
  Announcer(const LocalFlight& flight, const config::NetworkSettings& network,
            pdu::TimeReference time_reference,
            std::optional<dyn::DrAlgorithm> algorithm = std::nullopt);

  // The encoded PDU to send for aircraft i at this truth, or empty when no rule fires;
  // `reason` says which did. The bytes stay valid until the next call.
  std::span<const std::byte> update(std::size_t i, const dyn::EntityTruth& truth,
                                    dyn::SendReason& reason);

  // Takes back aircraft i's PDU of the last update(), which the network refused: the next
  // update() judges the send rules as if it had never been sent, and the counts forget it.
  void take_back(std::size_t i);

  // The encoded last PDU of aircraft i, its appearance marked deactivated.
  std::span<const std::byte> deactivate(std::size_t i, const dyn::EntityTruth& truth);

  // The encoded PDU of aircraft i at this truth with its appearance marked destroyed (damage
  // bits 3-4 = 3), for right away: it crashed. Every later PDU of it stays marked.
  std::span<const std::byte> destroy(std::size_t i, const dyn::EntityTruth& truth);

  // The send scheduler of aircraft i (its due() says whether update() would send).
  const dyn::SendScheduler& scheduler(std::size_t i) const { return schedulers_[i]; }
  // The PDU last encoded for aircraft i.
  const pdu::EntityState& pdu(std::size_t i) const { return outgoing_[i]; }
  // PDUs encoded for aircraft i so far.
  std::uint64_t sent(std::size_t i) const { return sent_[i]; }
  // PDUs encoded for each send reason, indexed by dyn::SendReason.
  const std::array<std::uint64_t, 7>& reasons() const { return reasons_; }
  std::size_t size() const { return outgoing_.size(); }

 private:
  std::span<const std::byte> encode(std::size_t i, const dyn::DrKinematics& report, double time_s);

  pdu::TimeReference time_reference_;
  std::vector<dyn::SendScheduler> schedulers_;
  std::vector<pdu::EntityState> outgoing_;
  std::vector<std::uint64_t> sent_;
  std::vector<dyn::SendReason> last_reason_;
  std::array<std::uint64_t, 7> reasons_{};
  std::array<std::byte, pdu::kMaxPduSize> buffer_{};
};

}  // namespace disnode::node
