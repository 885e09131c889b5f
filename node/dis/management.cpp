#include "dis/management.hpp"

#include <cmath>

#include "pdu/timestamp.hpp"

namespace disnode::dis {
namespace {

constexpr pdu::StopFreezeReason kReasons[] = {
    pdu::StopFreezeReason::other,
    pdu::StopFreezeReason::recess,
    pdu::StopFreezeReason::termination,
    pdu::StopFreezeReason::system_failure,
    pdu::StopFreezeReason::security_violation,
    pdu::StopFreezeReason::entity_reconstitution,
    pdu::StopFreezeReason::stop_for_reset,
    pdu::StopFreezeReason::stop_for_restart,
    pdu::StopFreezeReason::abort_training_return_to_tactical_operations,
};

// "system failure" -> "system_failure"; "abort training, return ..." -> "abort_training_return_..."
std::string option_name(pdu::StopFreezeReason reason) {
  std::string name;
  for (const char c : pdu::to_string(reason)) {
    if (c == ' ') {
      name += '_';
    } else if (c != ',') {
      name += c;
    }
  }
  return name;
}

}  // namespace

pdu::ClockTime clock_time(double unix_s) {
  const double hours = std::floor(unix_s / 3600.0);
  return {static_cast<std::int32_t>(hours),
          pdu::encode_timestamp(unix_s - hours * 3600.0, pdu::TimeReference::absolute)};
}

pdu::Acknowledge acknowledgement(const pdu::PduHeader& request, const pdu::EntityId& me,
                                 const pdu::EntityId& asker, pdu::AcknowledgeFlag flag,
                                 pdu::ResponseFlag response, std::uint32_t request_id) {
  pdu::Acknowledge ack;
  ack.header.protocol_version = request.protocol_version;
  ack.header.exercise_id = request.exercise_id;
  ack.header.timestamp = request.timestamp;
  ack.originating_id = me;
  ack.receiving_id = asker;
  ack.acknowledge_flag = flag;
  ack.response_flag = response;
  ack.request_id = request_id;
  return ack;
}

std::optional<pdu::StopFreezeReason> stop_freeze_reason(std::string_view name) {
  for (const pdu::StopFreezeReason reason : kReasons) {
    if (option_name(reason) == name) return reason;
  }
  return std::nullopt;
}

std::string freeze_reason_names() {
  std::string names;
  for (const pdu::StopFreezeReason reason : kReasons) {
    if (reason == pdu::StopFreezeReason::termination) continue;
    names += (names.empty() ? "" : ", ") + option_name(reason);
  }
  return names;
}

std::string application_text(const pdu::EntityId& address) {
  if (address.site == pdu::kAllIdNumbers && address.application == pdu::kAllIdNumbers) {
    return "all";
  }
  return std::to_string(address.site) + ":" + std::to_string(address.application);
}

std::string addressee_text(const pdu::EntityId& to) {
  if (to.entity == pdu::kNoIdNumber) return application_text(to);
  return application_text(to) + ":" +
         (to.entity == pdu::kAllIdNumbers ? std::string("all") : std::to_string(to.entity));
}

}  // namespace disnode::dis
