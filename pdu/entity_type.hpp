#pragma once
// DIS entity type (SISO-REF-010): kind.domain.country.category.subcategory.specific.extra.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace disnode::pdu {

// Entity kinds (SISO-REF-010): a platform (an aircraft: domain 2, air) and a munition.
inline constexpr std::uint8_t kPlatformKind = 1, kMunitionKind = 2;
inline constexpr std::uint8_t kAirDomain = 2;

struct EntityType {
  std::uint8_t kind = 0;
  std::uint8_t domain = 0;
  std::uint16_t country = 0;
  std::uint8_t category = 0;
  std::uint8_t subcategory = 0;
  std::uint8_t specific = 0;
  std::uint8_t extra = 0;

  friend bool operator==(const EntityType&, const EntityType&) = default;
};

// Parses the dotted form "1.2.225.2.1.0" (six or seven fields, extra defaults to 0); nullopt if
// a field is missing, not a number or out of range.
std::optional<EntityType> parse_entity_type(std::string_view text);

// The dotted form with all seven fields.
std::string to_string(const EntityType& type);

}  // namespace disnode::pdu
