#pragma once
// Unit conversions shared by every folder: multiply a value in the first unit by the constant to
// get it in the second (30 * kRadPerDeg is 30 deg in radians).

#include <numbers>

namespace disnode {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
inline constexpr double kMetresPerFoot = 0.3048;  // international foot, exact

}  // namespace disnode
