#include "config/weapons.hpp"

namespace disnode::config {

std::string_view to_string(Weapon weapon) {
  return weapon == Weapon::gun ? "gun" : "missile";
}

std::optional<Weapon> parse_weapon(std::string_view word) {
  if (word == "gun") return Weapon::gun;
  if (word == "missile") return Weapon::missile;
  return std::nullopt;
}

}  // namespace disnode::config
