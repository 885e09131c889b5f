#pragma once
// Where the flight model holds: its stability derivatives are linear fits of small-angle,
// subsonic data (docs/model.md, "The envelope"). Outside these bounds it still flies (the drag
// force is kept >= 0, everything else as the linear terms give), but the numbers say little.

#include <string>

#include "dynamics/fleet.hpp"

namespace disnode::dyn {

// Largest |alpha| and |beta| (rad) the linear derivatives are trusted with: about 20 deg, near
// the stall of the shipped aircraft.
inline constexpr double kEnvelopeAlphaRad = 0.35;
inline constexpr double kEnvelopeBetaRad = 0.35;
// Largest Mach number: the model has no compressibility terms.
inline constexpr double kEnvelopeMach = 0.9;

// What of an aircraft's snapshot lies outside the envelope ("alpha -0.52 rad is outside
// |alpha| <= 0.35 rad"), or an empty text when it is inside. An aircraft on the ground or frozen
// is inside.
std::string outside_envelope(const Snapshot& s);

}  // namespace disnode::dyn
