#pragma once
// What every DIS PDU (IEEE 1278.1) shares: the 12-byte header, the PDU types and protocol
// families this library reads and writes, entity and event IDs, and the result of a decode
// (docs/wire-format.md). Everything on the wire is big-endian.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace disnode::pdu {

// sizes on the wire, bytes
inline constexpr std::size_t kHeaderSize = 12;
inline constexpr std::size_t kMaxPduSize = 8192;  // the largest PDU the standard allows

// Protocol versions this library reads and writes: 6 = 1278.1a-1998, 7 = 1278.1-2012.
enum class ProtocolVersion : std::uint8_t { v6 = 6, v7 = 7 };

// The PDU types this library reads and writes (header byte 2).
enum class PduType : std::uint8_t {
  entity_state = 1,
  fire = 2,
  detonation = 3,
  collision = 4,
  create_entity = 11,
  remove_entity = 12,
  start_resume = 13,
  stop_freeze = 14,
  acknowledge = 15,
};

// The protocol families of those types (header byte 3).
enum class ProtocolFamily : std::uint8_t {
  entity_information = 1,  // entity state, collision
  warfare = 2,             // fire, detonation
  simulation_management = 5,
};

inline constexpr std::uint8_t kEntityStatePduType =
    static_cast<std::uint8_t>(PduType::entity_state);
inline constexpr std::uint8_t kEntityInformationFamily =
    static_cast<std::uint8_t>(ProtocolFamily::entity_information);

// The family a PDU type belongs to.
constexpr ProtocolFamily family_of(PduType type) noexcept {
  switch (type) {
    case PduType::entity_state:
    case PduType::collision:
      return ProtocolFamily::entity_information;
    case PduType::fire:
    case PduType::detonation:
      return ProtocolFamily::warfare;
    default:
      return ProtocolFamily::simulation_management;
  }
}

// Whether a header's type byte is one of the types above.
constexpr bool is_known_pdu_type(std::uint8_t type) noexcept {
  return (type >= 1 && type <= 4) || (type >= 11 && type <= 15);
}

// A short lowercase name ("entity state", "fire", "stop/freeze", ...), for logs.
std::string_view to_string(PduType type) noexcept;
std::string_view to_string(ProtocolFamily family) noexcept;

// The 12-byte header every PDU starts with.
struct PduHeader {
  ProtocolVersion protocol_version = ProtocolVersion::v7;
  std::uint8_t exercise_id = 1;
  std::uint8_t pdu_type = kEntityStatePduType;              // an encoder writes its PDU's own
  std::uint8_t protocol_family = kEntityInformationFamily;  // an encoder writes its PDU's own
  std::uint32_t timestamp = 0;                              // raw; see pdu/timestamp.hpp
  std::uint16_t length = 0;     // as read; an encoder writes the true length instead
  std::uint8_t pdu_status = 0;  // v7 only; v6 has padding there (written and read as 0)

  friend bool operator==(const PduHeader&, const PduHeader&) = default;
};

// Site, application, entity (0 not allowed, 0xFFFF "all"; not checked here).
struct EntityId {
  std::uint16_t site = 0;
  std::uint16_t application = 0;
  std::uint16_t entity = 0;

  friend bool operator==(const EntityId&, const EntityId&) = default;
};

// Entity ID numbers with a meaning of their own: 0 "no site / application / entity", 0xFFFF
// "all of them", 0xFFFE "request assignment".
inline constexpr std::uint16_t kNoIdNumber = 0;
inline constexpr std::uint16_t kAllIdNumbers = 0xFFFF;
inline constexpr std::uint16_t kRequestAssignmentIdNumber = 0xFFFE;
// The numbers a simulation gives itself (site, application) and its entities: 1..65533.
inline constexpr std::uint16_t kMinIdNumber = 1;
inline constexpr std::uint16_t kMaxIdNumber = 0xFFFD;

// "No entity" (a Fire PDU's target when there is none) and "every entity of every application"
// (a simulation management PDU sent to all).
inline constexpr EntityId kNoEntity{kNoIdNumber, kNoIdNumber, kNoIdNumber};
inline constexpr EntityId kAllEntities{kAllIdNumbers, kAllIdNumbers, kAllIdNumbers};

// Whether a received ID names one entity: each of its numbers is one a simulation gives itself
// (kMinIdNumber..kMaxIdNumber), none 0 ("no ..."), 0xFFFE ("request assignment") or 0xFFFF
// ("all ..."). The node refuses (and counts) an Entity State PDU whose ID does not.
constexpr bool is_single_entity(const EntityId& id) {
  const auto single = [](std::uint16_t n) { return n >= kMinIdNumber && n <= kMaxIdNumber; };
  return single(id.site) && single(id.application) && single(id.entity);
}

// The ID of a simulation application as simulation management addresses it: site:application:0.
constexpr EntityId simulation_address(std::uint16_t site, std::uint16_t application) {
  return {site, application, kNoIdNumber};
}

// Whether a simulation management PDU's receiving ID addresses the application site:application:
// each of its site and application is that number or 0xFFFF ("all").
constexpr bool addresses_application(const EntityId& receiving, std::uint16_t site,
                                     std::uint16_t application) {
  const auto matches = [](std::uint16_t field, std::uint16_t n) {
    return field == n || field == kAllIdNumbers;
  };
  return matches(receiving.site, site) && matches(receiving.application, application);
}

// The three numbers of an entity ID packed into one integer, for maps and sets.
constexpr std::uint64_t entity_key(const EntityId& id) {
  return std::uint64_t{id.site} << 32 | std::uint64_t{id.application} << 16 | id.entity;
}

// An event: the simulation address of the application that numbers it and its number.
struct EventId {
  std::uint16_t site = 0;
  std::uint16_t application = 0;
  std::uint16_t event_number = 0;

  friend bool operator==(const EventId&, const EventId&) = default;
};

// "site:application:entity" and "site:application:number", for logs and reports; "all" for
// kAllEntities.
std::string to_string(const EntityId& id);
std::string to_string(const EventId& event);

using Vec3f = std::array<float, 3>;
using Vec3d = std::array<double, 3>;

// Why a datagram did or did not decode. The order of the checks, and which statuses each PDU
// type can give: docs/wire-format.md.
enum class DecodeStatus : std::uint8_t {
  ok,
  other_pdu_type,              // a v6/v7 PDU of another type: not an error, count and skip
  too_short_for_header,        // fewer than 12 bytes
  unknown_version,             // protocol version neither 6 nor 7
  wrong_family,                // a known PDU type with a protocol family not its own
  too_short_for_body,          // shorter than the PDU type's fixed part
  length_mismatch,             // the header's length field is not the datagram's size
  parameters_beyond_datagram,  // fixed part + 16 n is more than the datagram holds
  bytes_beyond_parameters,     // fixed part + 16 n is less than the datagram holds
  non_finite_float,            // a NaN or an infinity in a float field
  bytes_beyond_body,           // longer than a PDU type of fixed size
};

// What a decoder found, and where.
struct DecodeResult {
  DecodeStatus status = DecodeStatus::ok;
  // Byte offset of the field that failed (the first non-finite float, the length field, ...);
  // for a datagram too short, its size; for one too long, where the extra bytes start.
  std::uint16_t offset = 0;

  friend bool operator==(const DecodeResult&, const DecodeResult&) = default;
};

// A short lowercase description of a status, for logs.
std::string_view to_string(DecodeStatus status) noexcept;

// Reads the header of any PDU into header: too_short_for_header, unknown_version or ok. Reads
// nothing outside datagram; v6's byte 10 is read as pdu_status 0.
DecodeResult decode_header(std::span<const std::byte> datagram, PduHeader& header) noexcept;

}  // namespace disnode::pdu
