// Tests of dynamics/envelope.hpp: what lies outside the range the model holds in.

#include "dynamics/envelope.hpp"

#include <gtest/gtest.h>

#include "dynamics/atmosphere.hpp"

namespace disnode::dyn {
namespace {

Snapshot cruising() {
  Snapshot s;
  s.position_ned_m = {0, 0, -1000};
  s.airspeed_mps = 150;
  s.alpha_rad = 0.05;
  return s;
}

TEST(Envelope, InsideSaysNothing) {
  EXPECT_EQ(outside_envelope(cruising()), "");
  Snapshot edge = cruising();
  edge.alpha_rad = -kEnvelopeAlphaRad;
  edge.beta_rad = kEnvelopeBetaRad;
  EXPECT_EQ(outside_envelope(edge), "");
}

TEST(Envelope, AlphaBetaAndMachBeyondTheirBoundsAreNamed) {
  Snapshot s = cruising();
  s.alpha_rad = -0.5;
  EXPECT_EQ(outside_envelope(s), "alpha -0.5 rad is outside |alpha| <= 0.35 rad");
  s = cruising();
  s.beta_rad = 0.36;
  EXPECT_EQ(outside_envelope(s), "beta 0.36 rad is outside |beta| <= 0.35 rad");
  // Mach 0.9 at 1000 m, where the speed of sound is 336.4 m/s
  s = cruising();
  const double sound_mps = isa(1000).speed_of_sound_mps;
  s.airspeed_mps = 0.899 * sound_mps;
  EXPECT_EQ(outside_envelope(s), "");
  s.airspeed_mps = 0.95 * sound_mps;
  EXPECT_EQ(outside_envelope(s), "Mach 0.95 is above 0.90");
}

TEST(Envelope, AnAircraftOnTheGroundOrFrozenIsNotFlyingOutsideIt) {
  Snapshot s = cruising();
  s.alpha_rad = 1.0;
  s.touchdown = Touchdown::crashed;
  EXPECT_EQ(outside_envelope(s), "");
  s.touchdown = Touchdown::none;
  s.frozen = true;
  EXPECT_EQ(outside_envelope(s), "");
}

}  // namespace
}  // namespace disnode::dyn
