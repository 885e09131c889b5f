// Tests of dynamics/engine.hpp: the spool-up lag, the jet map, the propeller's thrust and cap,
// and the slipstream against momentum theory.

#include "dynamics/engine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/model.hpp"
#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

TEST(Engine, SpoolUpIsAFirstOrderLagWithTheSpoolRate) {
  // the full model's rpm after t seconds: desired + (rpm0 - desired) exp(-phi t)
  AircraftSpec spec = test::a4_spec();
  spec.spool_rate_per_s = 0.7;
  const Airframe af = make_airframe(spec);
  const FrameInputs in = frame_inputs(af, Controls{0, 0, 0, 0.9}, 0);
  State s;
  s.rpm = 2000;
  for (int k = 0; k < 300; ++k) heun_step(af, in, OrientationMethod::quaternion, false, 0.01, s);
  const double expected = 9000 + (2000 - 9000) * std::exp(-0.7 * 3.0);
  constexpr double kRpmTol = 0.1;  // Heun's error, (phi dt)^3 / 6 of the lag a step
  EXPECT_NEAR(s.rpm, expected, kRpmTol);
  // and exactly Heun's amplification 1 - x + x^2 / 2 per step, x = phi dt
  const double x = 0.7 * 0.01;
  const double heun = 9000 + (2000 - 9000) * std::pow(1 - x + 0.5 * x * x, 300);
  constexpr double kRoundingTol = 1e-8;
  EXPECT_NEAR(s.rpm, heun, kRoundingTol);
}

TEST(Engine, JetThrustIsLinearInRpmAndDensity) {
  EXPECT_DOUBLE_EQ(jet_thrust_n(35000, 1.0, 1.0), 35000);
  EXPECT_DOUBLE_EQ(jet_thrust_n(35000, 0.5, 1.0), 17500);
  EXPECT_DOUBLE_EQ(jet_thrust_n(35000, 1.0, 0.5), 17500);
  EXPECT_DOUBLE_EQ(jet_thrust_n(35000, 0.0, 1.0), 0);
}

TEST(Engine, PropellerThrustIsPowerOverSpeedCappedByStaticThrust) {
  const double power = 100e3, rho = 1.225, area = 2.8;
  // fast: (11.2) exactly
  EXPECT_DOUBLE_EQ(propeller_thrust_n(power, 60, rho, area), power / 60);
  // at rest: the ideal static thrust of momentum theory, T = (2 rho A P^2)^(1/3), for which
  // P = T v_i and T = 2 rho A v_i^2
  const double t0 = propeller_thrust_n(power, 0, rho, area);
  const double v_i = std::sqrt(t0 / (2 * rho * area));
  constexpr double kRelTol = 1e-12;
  EXPECT_NEAR(t0 * v_i, power, kRelTol * power);
  // continuous where the cap takes over, P = 2 rho A V^3
  const double v_switch = std::cbrt(power / (2 * rho * area));
  EXPECT_NEAR(propeller_thrust_n(power, v_switch * (1 - 1e-9), rho, area),
              propeller_thrust_n(power, v_switch * (1 + 1e-9), rho, area), 1e-6 * t0);
  // never more than the cap, and falling with speed
  EXPECT_LE(propeller_thrust_n(power, 1, rho, area), t0);
  EXPECT_GT(propeller_thrust_n(power, 30, rho, area), propeller_thrust_n(power, 40, rho, area));
  // an engine at rest gives no thrust, also at rest (P / V would be 0 / 0)
  EXPECT_EQ(propeller_thrust_n(0.0, 0, rho, area), 0);
  // without a diameter the speed is held at kPropellerMinSpeedMps
  EXPECT_DOUBLE_EQ(propeller_thrust_n(power, 0, rho, 0), power / kPropellerMinSpeedMps);
}

TEST(Engine, SlipstreamSatisfiesMomentumTheory) {
  const double rho = 1.1, area = 2.0;
  for (const double v : {0.0, 20.0, 80.0}) {
    const double thrust = 3000;
    const double dve = slipstream_increment_mps(thrust, v, rho, area);
    const double v_i = 0.5 * dve;
    constexpr double kThrustTol = 1e-9;
    EXPECT_NEAR(2 * rho * area * v_i * (v + v_i), thrust, kThrustTol * thrust) << v;
  }
  EXPECT_EQ(slipstream_increment_mps(3000.0, 50, rho, 0), 0);  // no disc: a jet's Delta Ve = 0
  EXPECT_EQ(slipstream_increment_mps(0.0, 50, rho, area), 0);
}

TEST(Engine, PropwashRaisesTheElevatorsPower) {
  // the tail-wash factor k > 1 behind a running propeller, = 1 for a jet
  AircraftSpec spec = test::a4_spec();
  spec.propulsion = Propulsion::propeller;
  spec.power_w = 1e6;
  spec.propeller_diameter_m = 3;
  const Airframe prop = make_airframe(spec);
  spec.propeller_diameter_m = 0;
  const Airframe no_disc = make_airframe(spec);
  State s;
  s.velocity_body_mps = {60, 0, 0};
  s.rpm = prop.max_rpm;
  auto pitch_moment_of_elevator = [&](const Airframe& af) {
    const Evaluation up =
        evaluate(af, frame_inputs(af, Controls{0.5, 0, 0, 1}, 0), OrientationMethod::quaternion, s);
    const Evaluation neutral =
        evaluate(af, frame_inputs(af, Controls{0, 0, 0, 1}, 0), OrientationMethod::quaternion, s);
    return up.moment_body_nm.y() - neutral.moment_body_nm.y();
  };
  const double k = pitch_moment_of_elevator(prop) / pitch_moment_of_elevator(no_disc);
  const double thrust = propeller_thrust_n(0.8e6 * isa(0).density_kgpm3 / kSeaLevelDensityKgpm3, 60,
                                           isa(0).density_kgpm3, prop.disc_area_m2);
  const double dve = slipstream_increment_mps(thrust, 60, isa(0).density_kgpm3, prop.disc_area_m2);
  constexpr double kRelTol = 1e-9;
  EXPECT_NEAR(k, std::pow((60 + dve) / 60, 2), kRelTol * k);  // (3.3)'s k
  EXPECT_GT(k, 1.2);
}

}  // namespace
}  // namespace disnode::dyn
