#include "pdu/header.hpp"

#include "pdu/wire.hpp"

namespace disnode::pdu {

std::string_view to_string(PduType type) noexcept {
  switch (type) {
    case PduType::entity_state:
      return "entity state";
    case PduType::fire:
      return "fire";
    case PduType::detonation:
      return "detonation";
    case PduType::collision:
      return "collision";
    case PduType::create_entity:
      return "create entity";
    case PduType::remove_entity:
      return "remove entity";
    case PduType::start_resume:
      return "start/resume";
    case PduType::stop_freeze:
      return "stop/freeze";
    case PduType::acknowledge:
      return "acknowledge";
  }
  return "unknown pdu type";
}

std::string_view to_string(ProtocolFamily family) noexcept {
  switch (family) {
    case ProtocolFamily::entity_information:
      return "entity information";
    case ProtocolFamily::warfare:
      return "warfare";
    case ProtocolFamily::simulation_management:
      return "simulation management";
  }
  return "unknown protocol family";
}

std::string_view to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::ok:
      return "ok";
    case DecodeStatus::other_pdu_type:
      return "other pdu type";
    case DecodeStatus::too_short_for_header:
      return "shorter than the 12-byte header";
    case DecodeStatus::unknown_version:
      return "protocol version not 6 or 7";
    case DecodeStatus::wrong_family:
      return "protocol family not the pdu type's own";
    case DecodeStatus::too_short_for_body:
      return "shorter than the pdu type's fixed part";
    case DecodeStatus::length_mismatch:
      return "length field disagrees with the datagram";
    case DecodeStatus::parameters_beyond_datagram:
      return "parameter record count beyond the datagram";
    case DecodeStatus::bytes_beyond_parameters:
      return "datagram longer than its parameter records";
    case DecodeStatus::non_finite_float:
      return "non-finite float";
    case DecodeStatus::bytes_beyond_body:
      return "datagram longer than its pdu type";
  }
  return "unknown status";
}

DecodeResult decode_header(std::span<const std::byte> datagram, PduHeader& h) noexcept {
  using namespace wire;
  const std::byte* p = datagram.data();
  const std::size_t size = datagram.size();
  if (size < kHeaderSize) return failure(DecodeStatus::too_short_for_header, size);
  const std::uint8_t version = get_u8(p + off::version);
  if (version != 6 && version != 7) return failure(DecodeStatus::unknown_version, off::version);
  h.protocol_version = static_cast<ProtocolVersion>(version);
  h.exercise_id = get_u8(p + off::exercise);
  h.pdu_type = get_u8(p + off::pdu_type);
  h.protocol_family = get_u8(p + off::family);
  h.timestamp = get<std::uint32_t>(p + off::timestamp);
  h.length = get<std::uint16_t>(p + off::length);
  h.pdu_status = version == 7 ? get_u8(p + off::status) : std::uint8_t{0};
  return {};
}

namespace wire {

DecodeResult check_frame(std::span<const std::byte> datagram, PduType type, std::size_t fixed_size,
                         std::size_t count_offset, PduHeader& h, std::size_t& records) noexcept {
  // header: any PDU type of a known version is recognised
  const DecodeResult header = decode_header(datagram, h);
  if (header.status != DecodeStatus::ok) return header;
  if (h.pdu_type != static_cast<std::uint8_t>(type)) {
    return failure(DecodeStatus::other_pdu_type, off::pdu_type);
  }
  if (h.protocol_family != static_cast<std::uint8_t>(family_of(type))) {
    return failure(DecodeStatus::wrong_family, off::family);
  }

  // sizes: the datagram, the length field and the record count must agree
  const std::size_t size = datagram.size();
  if (size < fixed_size) return failure(DecodeStatus::too_short_for_body, size);
  if (h.length != size) return failure(DecodeStatus::length_mismatch, off::length);
  if (count_offset == 0) {
    records = 0;
    if (size > fixed_size) return failure(DecodeStatus::bytes_beyond_body, fixed_size);
    return {};
  }
  records = get_u8(datagram.data() + count_offset);
  const std::size_t expected = fixed_size + records * kParameterRecordSize;
  if (expected > size) return failure(DecodeStatus::parameters_beyond_datagram, count_offset);
  if (expected < size) return failure(DecodeStatus::bytes_beyond_parameters, count_offset);
  return {};
}

}  // namespace wire
std::string to_string(const EntityId& id) {
  if (id == kAllEntities) return "all";
  return std::to_string(id.site) + ":" + std::to_string(id.application) + ":" +
         std::to_string(id.entity);
}

std::string to_string(const EventId& event) {
  return std::to_string(event.site) + ":" + std::to_string(event.application) + ":" +
         std::to_string(event.event_number);
}

}  // namespace disnode::pdu
