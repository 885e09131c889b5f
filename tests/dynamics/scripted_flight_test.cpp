// Tests of dynamics/scripted_flight.hpp: the body rates of the scripts against the world-frame
// turn, and the script errors.

#include "dynamics/scripted_flight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dynamics/atmosphere.hpp"

namespace disnode::dyn {
namespace {

constexpr double kTol = 1e-12;

InitialState record(FlightStatus status, double speed, double bank_deg, double n = 1) {
  InitialState i;
  i.id = 9;
  i.status = status;
  i.velocity_body_mps = {speed, 0, 0};
  i.heading_rad = 1.0;
  i.bank_rad = bank_deg * std::numbers::pi / 180;
  i.load_factor = n;
  return i;
}

TEST(ScriptedFlight, BodyRatesAreTheTurnAboutTheVerticalInBodyAxes) {
  for (const InitialState& i :
       {record(FlightStatus::level_turn, 150, 40), record(FlightStatus::g_turn, 150, 50, 1.2)}) {
    const ScriptedMotion m = scripted_turn(i);
    // C (P, Q, R) must be (0, 0, omega) in NED: a pure turn about the down axis
    const Eigen::Vector3d world = dcm_from_euler(m.attitude) * m.body_rates_rps;
    EXPECT_NEAR(world.x(), 0, kTol);
    EXPECT_NEAR(world.y(), 0, kTol);
    EXPECT_NEAR(world.z(), m.turn_rate_rps, kTol);
    EXPECT_NEAR(m.turn_rate_rps, kGravityMps2 * std::tan(i.bank_rad) / 150, kTol);
    EXPECT_EQ(m.velocity_body_mps, Eigen::Vector3d(150, 0, 0));
    EXPECT_EQ(m.attitude.psi_rad, 1.0);
    EXPECT_EQ(m.attitude.phi_rad, i.bank_rad);
  }
}

TEST(ScriptedFlight, LevelTurnIsLevelAndClimbingTurnClimbs) {
  EXPECT_EQ(scripted_turn(record(FlightStatus::level_turn, 150, 40)).climb_angle_rad, 0);
  const ScriptedMotion m = scripted_turn(record(FlightStatus::g_turn, 150, 60, 1.8));
  EXPECT_NEAR(std::cos(m.climb_angle_rad), 1.8 * 0.5, kTol);
  EXPECT_GT(m.climb_angle_rad, 0);
  EXPECT_EQ(m.attitude.theta_rad, m.climb_angle_rad);
}

TEST(ScriptedFlight, ImpossibleScriptsAreErrors) {
  EXPECT_THROW(scripted_turn(record(FlightStatus::level_turn, 0, 30)), ScriptError);
  EXPECT_THROW(scripted_turn(record(FlightStatus::level_turn, 100, 90)), ScriptError);
  EXPECT_THROW(scripted_turn(record(FlightStatus::g_turn, 100, 30, 1.2)), ScriptError);
  EXPECT_THROW(scripted_turn(record(FlightStatus::g_turn, 100, 30, 0)), ScriptError);
  EXPECT_THROW(scripted_turn(record(FlightStatus::piloted, 100, 30)), ScriptError);
  try {
    scripted_turn(record(FlightStatus::g_turn, 100, 0, 3.0));
    FAIL();
  } catch (const ScriptError& e) {
    EXPECT_NE(std::string(e.what()).find("aircraft 9"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("load factor 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace disnode::dyn
