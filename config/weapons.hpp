#pragma once
// What an aircraft carries into a fight: a gun and guided missiles, from the optional /gun/ and
// /missile/ lines of its specification record (docs/aircraft-format.md), in SI units.

#include <optional>
#include <string_view>

#include "pdu/entity_type.hpp"

namespace disnode::config {

enum class Weapon : std::uint8_t { gun, missile };

// "gun" or "missile".
std::string_view to_string(Weapon weapon);
// The weapon a word names ("gun", "missile"), or nothing.
std::optional<Weapon> parse_weapon(std::string_view word);

// A gun: its rounds, fired in bursts.
struct GunSpec {
  int rounds = 0;               // carried
  double rate_rpm = 0;          // rounds per minute while the trigger is held
  double muzzle_speed_mps = 0;  // relative to the aircraft, along its nose
  double range_m = 0;           // a round is followed this far, then it is spent
};

// Rounds in one burst (a press of the trigger), at most what is left.
inline constexpr int kRoundsPerBurst = 20;

// A guided air-to-air missile, flown by proportional navigation.
struct MissileSpec {
  int count = 0;                     // carried
  pdu::EntityType entity_type{};     // announced as (kind 2, munition)
  double speed_mps = 0;              // held from launch (no boost or drag)
  double turn_limit_g = 0;           // most lateral acceleration, in g
  double fuze_m = 0;                 // detonates this close to its target
  double flight_time_s = 0;          // then it is a dud
  double kill_radius_m = 0;          // a detonation this close destroys an aircraft
  double damage_radius_m = 0;        // this close, damages it (moderate); farther, nothing
  double seeker_half_angle_rad = 0;  // locks only on a target within this cone about the nose
  double seeker_range_m = 0;         // and this range
};

struct Weapons {
  std::optional<GunSpec> gun;
  std::optional<MissileSpec> missile;
};

}  // namespace disnode::config
