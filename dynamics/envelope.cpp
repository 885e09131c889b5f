#include "dynamics/envelope.hpp"

#include <cmath>
#include <cstdio>

#include "dynamics/atmosphere.hpp"

namespace disnode::dyn {

std::string outside_envelope(const Snapshot& s) {
  if (s.frozen || s.touchdown != Touchdown::none) return {};
  char text[96];
  if (std::abs(s.alpha_rad) > kEnvelopeAlphaRad) {
    std::snprintf(text, sizeof text, "alpha %.3g rad is outside |alpha| <= %.2f rad", s.alpha_rad,
                  kEnvelopeAlphaRad);
    return text;
  }
  if (std::abs(s.beta_rad) > kEnvelopeBetaRad) {
    std::snprintf(text, sizeof text, "beta %.3g rad is outside |beta| <= %.2f rad", s.beta_rad,
                  kEnvelopeBetaRad);
    return text;
  }
  // the fleet's air: the standard atmosphere at -z_d
  const double mach = s.airspeed_mps / isa(-s.position_ned_m.z()).speed_of_sound_mps;
  if (mach > kEnvelopeMach) {
    std::snprintf(text, sizeof text, "Mach %.3g is above %.2f", mach, kEnvelopeMach);
    return text;
  }
  return {};
}

}  // namespace disnode::dyn
