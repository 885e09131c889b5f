#pragma once
// Simulation management as one simulation application takes part in it: the answer it gives to
// a request, the clock times requests carry, the Stop/Freeze reasons by name. Used by the node
// (which obeys Start/Resume and Stop/Freeze) and by `disnode manage` (which asks). Addresses are
// pdu::simulation_address and pdu::addresses_application (pdu/header.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "pdu/simulation_management.hpp"

namespace disnode::dis {

// Appearance bit 21 (all platform kinds, SISO-REF-010): the entity is frozen.
inline constexpr std::uint32_t kAppearanceFrozen = std::uint32_t{1} << 21;

// A UNIX time as simulation management carries it: hours since 1970 and the time past the hour.
pdu::ClockTime clock_time(double unix_s);

// The Acknowledge PDU that application `me` (site:application:0) sends in answer to a request
// with this header (its version and exercise are kept, its timestamp too), from `asker`.
pdu::Acknowledge acknowledgement(const pdu::PduHeader& request, const pdu::EntityId& me,
                                 const pdu::EntityId& asker, pdu::AcknowledgeFlag flag,
                                 pdu::ResponseFlag response, std::uint32_t request_id);

// A Stop/Freeze reason by its name in pdu::to_string with '_' for each space and no comma
// ("recess", "system_failure", "abort_training_return_to_tactical_operations"); nullopt for any
// other name.
std::optional<pdu::StopFreezeReason> stop_freeze_reason(std::string_view name);

// The names of the reasons a freeze gives (every one but termination, which stops),
// comma-separated, for help and error messages.
std::string freeze_reason_names();

// "site:application" of an address, for logs and reports; "all" for 0xFFFF in both.
std::string application_text(const pdu::EntityId& address);

// Whom a request is addressed to: application_text, and for a Create or Remove Entity that names
// an aircraft its entity number after it ("2:1:5"; "2:1:all" for 0xFFFF).
std::string addressee_text(const pdu::EntityId& to);

}  // namespace disnode::dis
