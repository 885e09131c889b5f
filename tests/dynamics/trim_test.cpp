// Tests of dynamics/trim.hpp: the trimmed state is an equilibrium, and failures are TrimErrors.

#include "dynamics/trim.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

TEST(Trim, A4TrimIsAnEquilibriumOfTheFullModel) {
  const Airframe af = make_airframe(test::a4_spec());
  const Trim t = trim_level_flight(af, 150, test::kAt1000m, 0.5, "A-4");
  const FrameInputs in = frame_inputs(af, t.controls, 1000);
  const Evaluation ev = evaluate(af, in, OrientationMethod::quaternion, t.state);

  // every rate but the position's is zero: U, V, W, P, Q, R, the attitude, the rpm
  constexpr double kAccelTol = 1e-9;  // m/s^2, rad/s^2, rpm/s
  EXPECT_LT(ev.rate.velocity_body_mps.cwiseAbs().maxCoeff(), kAccelTol);
  EXPECT_LT(ev.rate.body_rates_rps.cwiseAbs().maxCoeff(), kAccelTol);
  EXPECT_LT(ev.rate.attitude.cwiseAbs().maxCoeff(), kAccelTol);
  EXPECT_LT(std::abs(ev.rate.rpm), kAccelTol);
  // level flight along the heading at the airspeed
  constexpr double kSpeedTol = 1e-9;
  EXPECT_NEAR(ev.rate.position_ned_m.z(), 0, kSpeedTol);
  EXPECT_NEAR(ev.rate.position_ned_m.head<2>().norm(), 150, kSpeedTol);
  EXPECT_NEAR(std::atan2(ev.rate.position_ned_m.y(), ev.rate.position_ned_m.x()), 0.5, kSpeedTol);
  EXPECT_NEAR(ev.airspeed_mps, 150, kSpeedTol);
  // and the controls are in range
  EXPECT_GT(t.controls.throttle, 0);
  EXPECT_LT(t.controls.throttle, 1);
  EXPECT_LT(std::abs(t.alpha_rad), kTrimAlphaLimitRad);
  EXPECT_NEAR(t.state.rpm, t.controls.throttle * af.max_rpm, 1e-9);
}

TEST(Trim, LiftBalancesWeightAndThrustBalancesDrag) {
  // an independent check: in level flight with theta = alpha, lift ~ weight and thrust ~ drag
  const AircraftSpec spec = test::a4_spec();
  const Airframe af = make_airframe(spec);
  const double v = 200;
  const Trim t = trim_level_flight(af, v, test::kAt1000m, 0, "A-4");
  const double qbar_s = 0.5 * isa(1000).density_kgpm3 * v * v * spec.area_m2;
  const AeroCoefficients& k = spec.aero;
  const double a = t.alpha_rad, de = t.elevator_rad;
  const double lift = (k.cl0 + k.cl_alpha * a + k.cl_elevator * de) * qbar_s;
  const double drag = (k.cd0 + k.cd_alpha * a) * qbar_s;
  const double thrust =
      spec.mil_thrust_n * t.controls.throttle * isa(1000).density_kgpm3 / kSeaLevelDensityKgpm3;
  // along the flight path and normal to it (gamma = 0): T cos a - D = 0, L + T sin a = W
  constexpr double kForceTol = 1e-6;  // N
  EXPECT_NEAR(thrust * std::cos(a) - drag, 0, kForceTol);
  EXPECT_NEAR(lift + thrust * std::sin(a), spec.mass_kg * kGravityMps2, kForceTol);
  // and the pitching moment vanishes
  EXPECT_NEAR(k.cm0 + k.cm_alpha * a + k.cm_elevator * de, 0, 1e-12);
}

TEST(Trim, FasterFlightNeedsLessAlpha) {
  const Airframe af = make_airframe(test::a4_spec());
  const Trim slow = trim_level_flight(af, 100, test::kAt1000m, 0, "A-4");
  const Trim fast = trim_level_flight(af, 200, test::kAt1000m, 0, "A-4");
  EXPECT_GT(slow.alpha_rad, fast.alpha_rad);
  EXPECT_LT(slow.elevator_rad, fast.elevator_rad);  // more trailing-edge-up elevator when slow
}

TEST(Trim, BelowTheStallSpeedIsATrimError) {
  const Airframe af = make_airframe(test::a4_spec());
  try {
    trim_level_flight(af, 50, test::kAt1000m, 0, "aircraft 7 (type 4)");
    FAIL() << "no TrimError";
  } catch (const TrimError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("aircraft 7 (type 4)"), std::string::npos) << what;
    EXPECT_NE(what.find("50 m/s"), std::string::npos) << what;
    EXPECT_NE(what.find("1000 m"), std::string::npos) << what;
    EXPECT_NE(what.find("angle of attack"), std::string::npos) << what;
  }
}

// the message of the TrimError that trimming af at v throws, or "" when it trims
std::string trim_failure(const Airframe& af, double v) {
  try {
    trim_level_flight(af, v, test::kAt1000m, 0, "test");
  } catch (const TrimError& e) {
    return e.what();
  }
  return "";
}

TEST(Trim, OtherFailuresAreTrimErrors) {
  AircraftSpec weak = test::a4_spec();
  weak.mil_thrust_n *= 0.05;  // too little thrust for 250 m/s
  EXPECT_NE(trim_failure(make_airframe(weak), 250).find("throttle"), std::string::npos);
  AircraftSpec stiff = test::a4_spec();
  stiff.elevator_limit_rad = 0.01;  // not enough elevator
  EXPECT_NE(trim_failure(make_airframe(stiff), 100).find("elevator"), std::string::npos);
  const Airframe af = make_airframe(test::a4_spec());
  EXPECT_NE(trim_failure(af, 0).find("airspeed"), std::string::npos);
  EXPECT_NE(trim_failure(af, std::nan("")).find("airspeed"), std::string::npos);
  EXPECT_EQ(trim_failure(af, 150), "");
}

}  // namespace
}  // namespace disnode::dyn
