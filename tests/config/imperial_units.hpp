#pragma once
// The paper's and the handbooks' imperial units in SI, written out from their definitions: the
// tests' own conversions, independent of config/units.

namespace disnode::config::testing {

inline constexpr double kFoot = 0.3048;                      // m
inline constexpr double kSlug = 14.59390294;                 // kg
inline constexpr double kSlugFoot2 = kSlug * kFoot * kFoot;  // kg m^2
inline constexpr double kPound = 4.4482216152605;            // N (lbf)
inline constexpr double kStandardGravity = 9.80665;          // m/s^2

}  // namespace disnode::config::testing
