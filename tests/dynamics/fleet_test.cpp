// Tests of dynamics/fleet.hpp: the trimmed A-4 in flight, its short period, a loop by both
// orientation methods, a drop from rest, scripted turns, freezing, determinism.

#include "dynamics/fleet.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "dynamics/error.hpp"
#include "tests/dynamics/a4_spec.hpp"
#include "tests/dynamics/state_bits.hpp"

namespace disnode::dyn {
namespace {

using test::bit_identical;
using test::is_finite;
using test::numbers_of;

constexpr double kFrameS = 1.0 / 60;

// a fleet of one A-4 at 150 m/s, 1000 m, trimmed
Fleet trimmed_a4(OrientationMethod method = OrientationMethod::quaternion) {
  Fleet fleet;
  fleet.add(test::a4_spec(), test::a4_cruise(), method);
  return fleet;
}

TEST(Fleet, TrimmedA4HoldsAltitudeAndAirspeedFor60s) {
  Fleet fleet = trimmed_a4();
  const Snapshot start = fleet.snapshot(0);
  double worst_altitude_m = 0, worst_speed_mps = 0, worst_rate_rps = 0;
  for (int k = 0; k < 3600; ++k) {
    fleet.advance(kFrameS);
    const Snapshot s = fleet.snapshot(0);
    worst_altitude_m = std::max(worst_altitude_m, std::abs(s.position_ned_m.z() + 1000));
    worst_speed_mps = std::max(worst_speed_mps, std::abs(s.airspeed_mps - 150));
    worst_rate_rps = std::max(worst_rate_rps, s.body_rates_rps.cwiseAbs().maxCoeff());
  }
  constexpr double kAltitudeTolM = 0.01, kSpeedTolMps = 0.001, kRateTolRps = 1e-6;
  EXPECT_LT(worst_altitude_m, kAltitudeTolM);
  EXPECT_LT(worst_speed_mps, kSpeedTolMps);
  EXPECT_LT(worst_rate_rps, kRateTolRps);
  // it flew 9 km along its heading of 30 deg
  const Snapshot end = fleet.snapshot(0);
  const Eigen::Vector3d travelled = end.position_ned_m - start.position_ned_m;
  constexpr double kTrackTolM = 0.1;
  EXPECT_NEAR(travelled.x(), 9000 * std::cos(std::numbers::pi / 6), kTrackTolM);
  EXPECT_NEAR(travelled.y(), 9000 * std::sin(std::numbers::pi / 6), kTrackTolM);
  EXPECT_NEAR(fleet.time_s(), 60, 1e-9);
}

TEST(Fleet, ElevatorPulseExcitesADampedShortPeriod) {
  Fleet fleet = trimmed_a4();
  const Controls trim = fleet.controls(0);
  Controls pulse = trim;
  pulse.elevator -= 0.05;  // trailing edge up: nose up
  fleet.set_controls(0, pulse);
  for (int k = 0; k < 12; ++k) fleet.advance(kFrameS);  // 0.2 s
  fleet.set_controls(0, trim);

  // q for 8 s after the pulse, at 600 Hz
  std::vector<double> q;
  for (int k = 0; k < 4800; ++k) {
    fleet.advance(1.0 / 600);
    q.push_back(fleet.snapshot(0).body_rates_rps.y());
  }
  auto peak = [&](double from_s, double to_s) {
    double m = 0;
    for (auto k = static_cast<std::size_t>(from_s * 600); k < static_cast<std::size_t>(to_s * 600);
         ++k) {
      m = std::max(m, std::abs(q[k]));
    }
    return m;
  };
  const double early = peak(0, 1.5), late = peak(4, 8);
  EXPECT_GT(early, 0.01);  // a real disturbance
  constexpr double kDecayRatio = 0.05;
  EXPECT_LT(late, kDecayRatio * early);

  // the period between the first downward and the next downward zero crossings of q, against
  // the short-period approximation from the derivatives (Nelson, Flight Stability, 4.3)
  std::vector<double> crossings_s;
  for (std::size_t k = 1; k < 1800; ++k) {
    if (q[k - 1] > 0 && q[k] <= 0) crossings_s.push_back(static_cast<double>(k) / 600);
  }
  ASSERT_GE(crossings_s.size(), 2u);
  const double period_s = crossings_s[1] - crossings_s[0];

  const AircraftSpec spec = test::a4_spec();
  const double u0 = 150, qbar_s = 0.5 * isa(1000).density_kgpm3 * u0 * u0 * spec.area_m2;
  const double c = spec.chord_m, iyy = spec.iyy_kgm2;
  const double z_alpha = -(spec.aero.cl_alpha + spec.aero.cd0) * qbar_s / spec.mass_kg;
  const double m_alpha = spec.aero.cm_alpha * qbar_s * c / iyy;
  const double m_q = spec.aero.cm_q * (c / (2 * u0)) * qbar_s * c / iyy;
  const double m_alpha_dot = spec.aero.cm_alpha_dot * (c / (2 * u0)) * qbar_s * c / iyy;
  const double omega_n = std::sqrt(z_alpha * m_q / u0 - m_alpha);
  const double zeta = -(m_q + m_alpha_dot + z_alpha / u0) / (2 * omega_n);
  const double approx_period_s = 2 * std::numbers::pi / (omega_n * std::sqrt(1 - zeta * zeta));
  constexpr double kPeriodRelTol = 0.1;  // the approximation neglects CL-alpha-dot and speed
  EXPECT_NEAR(period_s, approx_period_s, kPeriodRelTol * approx_period_s);
}

TEST(Fleet, BodyDroppedFromRestFallsFreelyAndStaysFinite) {
  InitialState init = test::a4_cruise();
  init.velocity_body_mps = Eigen::Vector3d::Zero();
  init.position_ned_m = {0, 0, -3000};
  init.heading_rad = 0;
  init.trim = false;
  Fleet fleet;
  fleet.add(test::a4_spec(), init);

  // while Vt is tiny the aerodynamics are negligible: z = g t^2 / 2
  for (int k = 0; k < 15; ++k) fleet.advance(kFrameS);  // 0.25 s, Vt < 2.5 m/s
  const double t = fleet.time_s();
  constexpr double kFreeFallRelTol = 1e-3;
  EXPECT_NEAR(fleet.snapshot(0).position_ned_m.z() + 3000, 0.5 * kGravityMps2 * t * t,
              kFreeFallRelTol * 0.5 * kGravityMps2 * t * t);

  // and whatever it does afterwards, for 60 s, every number stays finite
  for (int k = 15; k < 3600; ++k) {
    fleet.advance(kFrameS);
    const Snapshot s = fleet.snapshot(0);
    ASSERT_TRUE(is_finite(fleet.state(0))) << "at " << fleet.time_s() << " s";
    ASSERT_TRUE(std::isfinite(s.alpha_rad + s.beta_rad + s.airspeed_mps + s.thrust_n +
                              s.euler.psi_rad + s.euler.theta_rad + s.euler.phi_rad +
                              s.acceleration_ned_mps2.sum()));
  }
  EXPECT_EQ(fleet.freeze_reason(0), nullptr);
}

TEST(Fleet, AddRejectsWhatCannotTrimOrFly) {
  Fleet fleet;
  InitialState slow = test::a4_cruise();
  slow.velocity_body_mps = {40, 0, 0};
  EXPECT_THROW(fleet.add(test::a4_spec(), slow), TrimError);
  InitialState turn = test::a4_cruise();
  turn.status = FlightStatus::g_turn;
  turn.bank_rad = 0;
  turn.load_factor = 3;  // no steady climbing turn pulls 3 g with the wings level
  EXPECT_THROW(fleet.add(test::a4_spec(), turn), ScriptError);
  EXPECT_EQ(fleet.size(), 0u);
}

TEST(Fleet, ControlsAreClampedAndMustBeFinite) {
  Fleet fleet = trimmed_a4();
  EXPECT_GT(fleet.controls(0).throttle, 0);  // the trimmed controls
  fleet.set_controls(0, Controls{-3, 2, 0.5, 7});
  EXPECT_EQ(fleet.controls(0).elevator, -1);
  EXPECT_EQ(fleet.controls(0).aileron, 1);
  EXPECT_EQ(fleet.controls(0).rudder, 0.5);
  EXPECT_EQ(fleet.controls(0).throttle, 1);
  EXPECT_EQ(fleet.snapshot(0).elevator_rad, -0.5236);

  // a non-finite control is bad input (exit 2 in the program), named in one line
  try {
    fleet.set_controls(0, Controls{0, 0, std::nan(""), 0});
    ADD_FAILURE() << "a NaN rudder was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "aircraft " + std::to_string(test::a4_cruise().id) + ": controls must be finite");
  }
  EXPECT_EQ(fleet.controls(0).rudder, 0.5);  // the controls before stay
}

TEST(Fleet, SnapshotColumnsAreConsistent) {
  Fleet fleet = trimmed_a4();
  Controls c = fleet.controls(0);
  c.aileron = 0.2;
  c.elevator -= 0.05;
  fleet.set_controls(0, c);
  for (int k = 0; k < 90; ++k) fleet.advance(kFrameS);
  const Snapshot a = fleet.snapshot(0);
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(a.attitude.norm(), 1, 1e-9);
  EXPECT_LT((dcm_from_euler(a.euler) - dcm_from_quaternion(a.attitude)).cwiseAbs().maxCoeff(),
            1e-9);
  EXPECT_NEAR(a.airspeed_mps, a.velocity_body_mps.norm(), kTol * 150);
  EXPECT_NEAR(a.alpha_rad, std::atan2(a.velocity_body_mps.z(), a.velocity_body_mps.x()), kTol);
  EXPECT_NEAR(a.beta_rad, std::atan2(a.velocity_body_mps.y(), a.velocity_body_mps.x()), kTol);
  // world velocity and acceleration against differences of the positions and velocities
  const double dt = 1e-3;
  fleet.advance(dt);
  const Snapshot b = fleet.snapshot(0);
  constexpr double kDifferenceTol = 1e-3;
  EXPECT_LT(
      ((b.position_ned_m - a.position_ned_m) / dt - 0.5 * (a.velocity_ned_mps + b.velocity_ned_mps))
          .cwiseAbs()
          .maxCoeff(),
      kDifferenceTol);
  EXPECT_LT(((b.velocity_ned_mps - a.velocity_ned_mps) / dt -
             0.5 * (a.acceleration_ned_mps2 + b.acceleration_ned_mps2))
                .cwiseAbs()
                .maxCoeff(),
            kDifferenceTol);
}

TEST(Fleet, LoopByBothMethodsAgreesAwayFromTheVertical) {
  // a symmetric A-4 loop at 250 m/s with a steady pull (P = R = 0 throughout); the Euler
  // method's own skip is shown exactly in model_test's kinematic loop
  InitialState init = test::a4_cruise();
  init.velocity_body_mps = {250, 0, 0};
  init.heading_rad = 0;
  Fleet fleet;
  fleet.add(test::a4_spec(), init, OrientationMethod::quaternion);
  fleet.add(test::a4_spec(), init, OrientationMethod::euler);
  Controls pull = fleet.controls(0);
  pull.elevator -= 0.4;
  fleet.set_controls(0, pull);
  fleet.set_controls(1, pull);

  double max_theta = 0, max_gap_before = 0, max_gap = 0;
  bool inverted = false, crossed = false;
  for (int k = 0; k < 1200 && !(inverted && fleet.snapshot(0).euler.theta_rad > 0.3); ++k) {
    fleet.advance(kFrameS);
    const Snapshot q = fleet.snapshot(0), e = fleet.snapshot(1);
    max_theta = std::max(max_theta, q.euler.theta_rad);
    if (std::abs(q.euler.phi_rad) > std::numbers::pi / 2) inverted = true;  // over the top
    const double gap =
        rotation_angle_between(dcm_from_quaternion(q.attitude), dcm_from_quaternion(e.attitude));
    max_gap = std::max(max_gap, gap);
    // the Euler method's own pitch never sits inside the band around 90 deg
    const double euler_theta = fleet.state(1).euler.theta_rad;
    EXPECT_GE(std::abs(euler_theta - std::numbers::pi / 2), kGimbalBandRad * (1 - 1e-9));
    if (euler_theta > std::numbers::pi / 2) crossed = true;
    if (!crossed) max_gap_before = std::max(max_gap_before, gap);
  }
  EXPECT_TRUE(inverted);
  EXPECT_TRUE(crossed);
  // the quaternion method reached vertical; frames are 0.6 deg of pitch apart
  constexpr double kVerticalTolRad = 0.5 * std::numbers::pi / 180;
  EXPECT_NEAR(max_theta, std::numbers::pi / 2, kVerticalTolRad);

  // before the vertical the two differ by the quaternion's integration error only; over the
  // whole loop by at most the skip (0.02 deg) and that error, grown a little by the dynamics
  constexpr double kAgreeTolRad = 1e-5, kLoopTolRad = 0.05 * std::numbers::pi / 180;
  EXPECT_LT(max_gap_before, kAgreeTolRad);
  EXPECT_LT(max_gap, kLoopTolRad);
  EXPECT_TRUE(is_finite(fleet.state(0)));
  EXPECT_TRUE(is_finite(fleet.state(1)));
}

TEST(Fleet, LevelTurnClosesItsCircle) {
  InitialState init = test::a4_cruise();
  init.status = FlightStatus::level_turn;
  init.bank_rad = 30 * std::numbers::pi / 180;
  init.velocity_body_mps = {100, 0, 0};
  Fleet fleet;
  fleet.add(test::a4_spec(), init);
  const double omega = kGravityMps2 * std::tan(init.bank_rad) / 100;
  const double period_s = 2 * std::numbers::pi / omega;
  const int frames = static_cast<int>(std::lround(period_s / kFrameS));
  double furthest_m = 0, worst_altitude_m = 0;
  for (int k = 0; k < frames; ++k) {
    fleet.advance(kFrameS);
    const Snapshot s = fleet.snapshot(0);
    furthest_m = std::max(furthest_m, (s.position_ned_m - init.position_ned_m).norm());
    worst_altitude_m = std::max(worst_altitude_m, std::abs(s.position_ned_m.z() + 1000));
  }
  fleet.advance(period_s - frames * kFrameS);  // the last part of a frame
  const Snapshot end = fleet.snapshot(0);
  constexpr double kCircleTolM = 0.5, kAltitudeTolM = 0.01;
  EXPECT_NEAR(furthest_m, 2 * 100 / omega, kCircleTolM);  // the diameter
  EXPECT_LT((end.position_ned_m - init.position_ned_m).norm(), kCircleTolM);
  EXPECT_LT(worst_altitude_m, kAltitudeTolM);
  EXPECT_NEAR(end.euler.phi_rad, init.bank_rad, 1e-6);
  EXPECT_NEAR(std::remainder(end.euler.psi_rad - init.heading_rad, 2 * std::numbers::pi), 0, 1e-5);
}

TEST(Fleet, ClimbingTurnClimbsAtItsLoadFactor) {
  InitialState init = test::a4_cruise();
  init.status = FlightStatus::g_turn;
  init.bank_rad = 60 * std::numbers::pi / 180;
  init.load_factor = 1.5;
  init.velocity_body_mps = {120, 0, 0};
  Fleet fleet;
  fleet.add(test::a4_spec(), init);
  const Snapshot s0 = fleet.snapshot(0);
  for (int k = 0; k < 600; ++k) fleet.advance(kFrameS);
  const Snapshot s1 = fleet.snapshot(0);

  // the load factor: the specific force (kinematic acceleration - gravity) normal to the path
  // over g, from the snapshot; along the path it is thrust - drag = g sin(gamma)
  const Eigen::Vector3d specific_force =
      s1.acceleration_ned_mps2 - Eigen::Vector3d(0, 0, kGravityMps2);
  const Eigen::Vector3d path = s1.velocity_ned_mps.normalized();
  const Eigen::Vector3d normal_force = specific_force - specific_force.dot(path) * path;
  constexpr double kLoadTol = 1e-9;
  EXPECT_NEAR(normal_force.norm() / kGravityMps2, 1.5, kLoadTol);
  // climbing steadily at V sin(gamma) with cos(gamma) = n cos(bank)
  const double climb_mps = 120 * std::sin(std::acos(1.5 * 0.5));
  constexpr double kClimbTolM = 0.01;
  EXPECT_NEAR(s0.position_ned_m.z() - s1.position_ned_m.z(), climb_mps * 10, kClimbTolM);
  // and the specific force lies in the body's plane of symmetry: no sideslip force
  const Eigen::Vector3d body_force = dcm_from_quaternion(s1.attitude).transpose() * specific_force;
  EXPECT_NEAR(body_force.y(), 0, 1e-9);
}

TEST(Fleet, NonFiniteStateFreezesTheAircraftAtItsLastFiniteState) {
  // frames of 1,000 s in 1,000 sub-steps of 1 s are far beyond the model's stability: the state
  // overflows within the first frame, before its end could find it running away
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = 100;
  Fleet fleet({.ground_down_m = kNoGround});  // it would reach the ground before
  fleet.add(spec, test::a4_cruise());
  Controls c = fleet.controls(0);
  c.elevator = -1;
  fleet.set_controls(0, c);
  fleet.advance(1000.0);
  ASSERT_NE(fleet.freeze_reason(0), nullptr);
  EXPECT_NE(std::string(fleet.freeze_reason(0)).find("non-finite"), std::string::npos)
      << fleet.freeze_reason(0);
  const std::vector<double> frozen = numbers_of(fleet.state(0));
  EXPECT_TRUE(is_finite(fleet.state(0)));
  fleet.advance(kFrameS);
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), frozen));  // never propagated again
  const Snapshot s = fleet.snapshot(0);
  EXPECT_TRUE(s.frozen);
  EXPECT_TRUE(std::isfinite(s.alpha_rad + s.airspeed_mps + s.thrust_n + s.euler.theta_rad));
  // the others fly on
  EXPECT_FALSE(trimmed_a4().snapshot(0).frozen);
}

TEST(Fleet, ARunawayStateStopsWhereItIsAtRest) {
  // an untrimmed aircraft at 1,500 m/s with nose-down stick: past kRunawaySpeedMps after its
  // first frame, and frozen there, still and finite; a cruising one beside it flies on
  Fleet fleet({.ground_down_m = kNoGround});
  InitialState fast = test::a4_cruise();
  fast.trim = false;
  fast.velocity_body_mps = {1500.0, 0.0, 0.0};
  fleet.add(test::a4_spec(), fast);
  fleet.add(test::a4_spec(), test::a4_cruise());
  const Eigen::Vector3d start = fleet.state(0).position_ned_m;
  fleet.advance(kFrameS);
  ASSERT_NE(fleet.freeze_reason(0), nullptr);
  EXPECT_NE(std::string(fleet.freeze_reason(0)).find("1400 m/s"), std::string::npos);
  EXPECT_TRUE(is_finite(fleet.state(0)));
  EXPECT_EQ(fleet.state(0).velocity_body_mps, Eigen::Vector3d::Zero());
  EXPECT_EQ(fleet.state(0).body_rates_rps, Eigen::Vector3d::Zero());
  // where it was at the end of the frame: about a frame's flight from its start
  EXPECT_NEAR((fleet.state(0).position_ned_m - start).norm(), 1500.0 * kFrameS, 5.0);
  const std::vector<double> frozen = numbers_of(fleet.state(0));
  fleet.advance(kFrameS);
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), frozen));
  EXPECT_TRUE(fleet.snapshot(0).frozen);
  EXPECT_EQ(fleet.freeze_reason(1), nullptr);
}

TEST(Fleet, SameRunTwiceIsBitIdentical) {
  auto run = [] {
    Fleet fleet;
    fleet.add(test::a4_spec(), test::a4_cruise());
    fleet.add(test::a4_spec(), test::a4_cruise(), OrientationMethod::euler);
    InitialState turn = test::a4_cruise();
    turn.status = FlightStatus::level_turn;
    turn.bank_rad = 0.5;
    fleet.add(test::a4_spec(), turn);
    std::vector<double> numbers;
    for (int k = 0; k < 600; ++k) {
      for (std::size_t i = 0; i < fleet.size(); ++i) {
        Controls c = fleet.controls(i);
        c.aileron = 0.3 * std::sin(0.01 * k);
        c.elevator += 0.001 * std::cos(0.02 * k);
        fleet.set_controls(i, c);
      }
      fleet.advance(kFrameS);
      for (std::size_t i = 0; i < fleet.size(); ++i) {
        const std::vector<double> x = numbers_of(fleet.state(i));
        numbers.insert(numbers.end(), x.begin(), x.end());
      }
    }
    return numbers;
  };
  const std::vector<double> a = run(), b = run();
  EXPECT_EQ(a.size(), 600u * 3 * 17);
  EXPECT_TRUE(bit_identical(a, b));
}

TEST(Fleet, AHeldAircraftStaysWhereItIsWhileTheOthersFly) {
  // eight A-4s, one batch: the fourth held; the others fly as a fleet without it would
  Fleet fleet, without;
  for (int k = 0; k < 8; ++k) {
    fleet.add(test::a4_spec(), test::a4_cruise());
    if (k != 3) without.add(test::a4_spec(), test::a4_cruise());
  }
  fleet.hold(3);
  const std::vector<double> held_state = numbers_of(fleet.state(3));
  for (int k = 0; k < 300; ++k) {
    fleet.advance(kFrameS);
    without.advance(kFrameS);
  }
  EXPECT_TRUE(fleet.held(3));
  EXPECT_FALSE(fleet.held(2));
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(3)), held_state));
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(2)), numbers_of(without.state(2))));
  EXPECT_GT((fleet.snapshot(2).position_ned_m - fleet.snapshot(3).position_ned_m).norm(),
            0.99 * 150 * 5);  // 5 s at 150 m/s
}

TEST(Fleet, ARestartedAircraftFliesAsANewOneWould) {
  // a scripted aircraft disabled (so flying the model, engine dead, stick forward) until it
  // crashes, then restarted as a piloted one: from then on it flies as one added at that moment
  // to a fleet of its own (a second fleet, the oracle)
  Fleet fleet;
  InitialState turn = test::a4_cruise();
  turn.status = FlightStatus::level_turn;
  turn.bank_rad = 0.5;
  fleet.add(test::a4_spec(), turn);
  fleet.disable(0, Controls{.elevator = -0.5, .aileron = 0.3, .rudder = 0, .throttle = 0});
  for (int k = 0; k < 6000 && fleet.ground_contact(0).touchdown == Touchdown::none; ++k) {
    fleet.advance(kFrameS);
  }
  ASSERT_EQ(fleet.ground_contact(0).touchdown, Touchdown::crashed);
  fleet.hold(0);

  fleet.restart(0, test::a4_spec(), test::a4_cruise());
  Fleet fresh = trimmed_a4();
  EXPECT_FALSE(fleet.held(0));
  EXPECT_FALSE(fleet.disabled(0));
  EXPECT_EQ(fleet.ground_contact(0).touchdown, Touchdown::none);
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), numbers_of(fresh.state(0))));
  for (int k = 0; k < 120; ++k) {
    fleet.advance(kFrameS);
    fresh.advance(kFrameS);
  }
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), numbers_of(fresh.state(0))));
  // its controls move it again (it is no longer disabled)
  Controls c = fleet.controls(0);
  c.throttle = 0.123;
  fleet.set_controls(0, c);
  EXPECT_DOUBLE_EQ(fleet.controls(0).throttle, 0.123);
}

TEST(Fleet, EachAircraftFliesAsIfAlone) {
  // thirteen aircraft added interleaved: nine piloted A-4s on quaternions (a batch of eight and
  // one left over), one on Euler angles, one scripted, two propeller aircraft; each at its own
  // speed (so with its own sub-steps per frame) and with its own moving controls
  AircraftSpec prop = test::a4_spec();
  prop.type = 7;
  prop.propulsion = Propulsion::propeller;
  prop.power_w = 1.5e6;
  prop.propeller_diameter_m = 3;
  struct Entry {
    AircraftSpec spec;
    InitialState initial;
    OrientationMethod method = OrientationMethod::quaternion;
  };
  std::vector<Entry> entries;
  for (int k = 0; k < 13; ++k) {
    const bool propeller = k % 5 == 3;
    Entry e{propeller ? prop : test::a4_spec(), test::a4_cruise()};
    e.initial.id = k;
    e.initial.velocity_body_mps = {propeller ? 60.0 + 5 * k : 130.0 + 7 * k, 0, 0};
    e.initial.position_ned_m = {100.0 * k, 0, -1000.0 - 50 * k};
    if (k == 4) e.method = OrientationMethod::euler;
    if (k == 6) {
      e.initial.status = FlightStatus::level_turn;
      e.initial.bank_rad = 0.4;
    }
    entries.push_back(e);
  }
  // aircraft k's controls in a frame; i is its index in the fleet
  auto fly = [](Fleet& fleet, std::size_t i, std::size_t k, int frame) {
    Controls c = fleet.controls(i);
    c.aileron = 0.2 * std::sin(0.05 * frame + static_cast<double>(k));
    c.elevator += 0.002 * std::cos(0.03 * frame * static_cast<double>(k + 1));
    fleet.set_controls(i, c);
  };

  Fleet together;
  std::vector<Fleet> alone(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    together.add(entries[i].spec, entries[i].initial, entries[i].method);
    alone[i].add(entries[i].spec, entries[i].initial, entries[i].method);
  }
  for (int frame = 0; frame < 300; ++frame) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      fly(together, i, i, frame);
      fly(alone[i], 0, i, frame);
      alone[i].advance(kFrameS);
    }
    together.advance(kFrameS);
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_TRUE(bit_identical(numbers_of(together.state(i)), numbers_of(alone[i].state(0))))
        << "aircraft " << i;
    EXPECT_FALSE(together.snapshot(i).frozen) << "aircraft " << i;
  }
}

}  // namespace
}  // namespace disnode::dyn

namespace disnode::dyn {
namespace {

// a body at rest, wings level, `height_m` above the ground, to be dropped
InitialState at_rest_above_ground(double height_m, double bank_rad = 0) {
  InitialState init = test::a4_cruise();
  init.velocity_body_mps = Eigen::Vector3d::Zero();
  init.position_ned_m = {5, 7, -height_m};
  init.heading_rad = 0;
  init.roll_rad = bank_rad;
  init.trim = false;
  return init;
}

// the frame (1-based) at which a drop from rest from height_m first reaches the ground, and the
// descent rate then: z = g t^2 / 2 (the aerodynamics of a few m/s are negligible)
std::pair<int, double> free_fall_contact(double height_m) {
  int frame = 1;
  while (0.5 * kGravityMps2 * std::pow(frame * kFrameS, 2) < height_m) ++frame;
  return {frame, kGravityMps2 * frame * kFrameS};
}

TEST(Ground, AGentleDropLandsAndStopsOnTheGround) {
  Fleet fleet;
  fleet.add(test::a4_spec(), at_rest_above_ground(0.3));
  const auto [frame, descent_mps] = free_fall_contact(0.3);
  ASSERT_LT(descent_mps, kMaxLandingDescentMps);
  for (int k = 1; k < frame; ++k) fleet.advance(kFrameS);
  EXPECT_EQ(fleet.ground_contact(0).touchdown, Touchdown::none);
  fleet.advance(kFrameS);

  const GroundContact& g = fleet.ground_contact(0);
  EXPECT_EQ(g.touchdown, Touchdown::landed);
  EXPECT_NEAR(g.time_s, frame * kFrameS, 1e-12);
  EXPECT_NEAR(g.descent_rate_mps, descent_mps, 0.01 * descent_mps);
  // where it was dropped (the aerodynamics of a few m/s move it by a fraction of a mm), on the
  // ground
  EXPECT_LT((g.position_ned_m.head<2>() - Eigen::Vector2d(5, 7)).norm(), 1e-3);
  EXPECT_EQ(g.position_ned_m.z(), 0.0);
  EXPECT_EQ(fleet.freeze_reason(0), nullptr);  // not frozen for a non-finite state

  // at rest on the ground from then on
  for (int k = 0; k < 60; ++k) fleet.advance(kFrameS);
  const Snapshot s = fleet.snapshot(0);
  EXPECT_EQ(s.touchdown, Touchdown::landed);
  EXPECT_EQ(s.position_ned_m, g.position_ned_m);
  EXPECT_EQ(s.velocity_ned_mps, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.acceleration_ned_mps2, Eigen::Vector3d::Zero());
}

TEST(Ground, AHardDropOrABankedOneCrashes) {
  // from 1 m the descent is 4.4 m/s, beyond a landing's
  Fleet hard;
  hard.add(test::a4_spec(), at_rest_above_ground(1.0));
  const auto [frame, descent_mps] = free_fall_contact(1.0);
  ASSERT_GT(descent_mps, kMaxLandingDescentMps);
  for (int k = 0; k < frame; ++k) hard.advance(kFrameS);
  EXPECT_EQ(hard.ground_contact(0).touchdown, Touchdown::crashed);
  EXPECT_NEAR(hard.ground_contact(0).descent_rate_mps, descent_mps, 0.01 * descent_mps);

  // gently, but banked 30 deg
  Fleet banked;
  banked.add(test::a4_spec(), at_rest_above_ground(0.3, std::numbers::pi / 6));
  for (int k = 0; k < free_fall_contact(0.3).first; ++k) banked.advance(kFrameS);
  EXPECT_EQ(banked.ground_contact(0).touchdown, Touchdown::crashed);
  EXPECT_NEAR(banked.ground_contact(0).attitude.phi_rad, std::numbers::pi / 6, 1e-3);
}

TEST(Ground, ADiveCrashesWhereTheFlightWithoutGroundCrossesIt) {
  // the hostile round's dive: stick at 0.15, throttle closed, from 1000 m
  Fleet fleet, no_ground({.ground_down_m = kNoGround});
  for (Fleet* f : {&fleet, &no_ground}) {
    f->add(test::a4_spec(), test::a4_cruise());
    Controls c = f->controls(0);
    c.elevator = 0.15;
    c.throttle = 0;
    f->set_controls(0, c);
  }
  int frames = 0;
  while (no_ground.snapshot(0).position_ned_m.z() < 0 && frames < 60 * 120) {
    no_ground.advance(kFrameS);
    fleet.advance(kFrameS);
    ++frames;
  }
  ASSERT_LT(frames, 60 * 120) << "the dive never reached the ground";
  const GroundContact& g = fleet.ground_contact(0);
  ASSERT_EQ(g.touchdown, Touchdown::crashed);
  EXPECT_NEAR(g.time_s, frames * kFrameS, 1e-9);  // the same frame
  // where it hit: the flight without ground at that frame, on the ground
  const Eigen::Vector3d crossed = no_ground.snapshot(0).position_ned_m;
  EXPECT_EQ(g.position_ned_m.head<2>(), crossed.head<2>());
  EXPECT_EQ(g.position_ned_m.z(), 0.0);
  EXPECT_GT(g.descent_rate_mps, kMaxLandingDescentMps);

  // frozen there: later frames change nothing
  const std::vector<double> frozen = numbers_of(fleet.state(0));
  for (int k = 0; k < 600; ++k) fleet.advance(kFrameS);
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), frozen));
  EXPECT_EQ(fleet.snapshot(0).touchdown, Touchdown::crashed);
}

TEST(Ground, AFlightAboveTheGroundIsUntouchedByIt) {
  Fleet fleet, no_ground({.ground_down_m = kNoGround});
  for (Fleet* f : {&fleet, &no_ground}) f->add(test::a4_spec(), test::a4_cruise());
  for (int k = 0; k < 600; ++k) {
    fleet.advance(kFrameS);
    no_ground.advance(kFrameS);
  }
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(0)), numbers_of(no_ground.state(0))));
  EXPECT_EQ(fleet.ground_contact(0).touchdown, Touchdown::none);
}

TEST(Ground, AircraftFlownTogetherReachItEachAtItsOwnFrameAsAlone) {
  // four drops of one airframe fly in one batch of lanes; each stops at its own frame, as the
  // same drop flown by itself does, and at the frame free fall gives
  const std::vector<double> heights_m = {0.3, 1.0, 2.0, 5.0};
  Fleet together;
  for (const double h : heights_m) together.add(test::a4_spec(), at_rest_above_ground(h));
  for (int k = 0; k < 120; ++k) together.advance(kFrameS);
  for (std::size_t i = 0; i < heights_m.size(); ++i) {
    SCOPED_TRACE(testing::Message() << "dropped from " << heights_m[i] << " m");
    Fleet alone;
    alone.add(test::a4_spec(), at_rest_above_ground(heights_m[i]));
    for (int k = 0; k < 120; ++k) alone.advance(kFrameS);
    const GroundContact &g = together.ground_contact(i), &a = alone.ground_contact(0);
    ASSERT_NE(g.touchdown, Touchdown::none);
    EXPECT_EQ(g.touchdown, a.touchdown);
    EXPECT_EQ(g.time_s, a.time_s);
    EXPECT_EQ(g.descent_rate_mps, a.descent_rate_mps);
    EXPECT_EQ(g.position_ned_m, a.position_ned_m);
    EXPECT_NEAR(g.time_s, free_fall_contact(heights_m[i]).first * kFrameS, 1e-12);
  }
}

TEST(Ground, TheGroundIsWhereTheOptionsSay) {
  // ground 200 m below the origin, the body dropped from 0.1 m above it
  Fleet fleet({.ground_down_m = 200});
  fleet.add(test::a4_spec(), at_rest_above_ground(-199.9));  // 0.1 m above that ground
  for (int k = 0; k < 60; ++k) fleet.advance(kFrameS);
  EXPECT_EQ(fleet.ground_contact(0).touchdown, Touchdown::landed);
  EXPECT_EQ(fleet.snapshot(0).position_ned_m.z(), 200.0);
}

TEST(Fleet, ANonFiniteStepInABatchFreezesThatAircraftAlone) {
  // eight A-4s in one batch; the sixth (in the second half of the lanes, where a clone flies
  // the batch in two groups) starts with a roll rate whose square overflows
  Fleet fleet({.ground_down_m = kNoGround});
  for (int k = 0; k < 8; ++k) {
    InitialState init = test::a4_cruise();
    init.id = k;
    init.position_ned_m = {100.0 * k, 0, -1000};
    if (k == 5) {
      init.trim = false;
      init.body_rates_rps = {1e200, 0, 0};
    }
    fleet.add(test::a4_spec(), init);
  }
  const std::vector<double> before = numbers_of(fleet.state(5));
  fleet.advance(kFrameS);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(fleet.freeze_reason(k) != nullptr, k == 5) << k;
    EXPECT_TRUE(is_finite(fleet.state(k))) << k;
  }
  EXPECT_TRUE(bit_identical(numbers_of(fleet.state(5)), before));
}

}  // namespace
}  // namespace disnode::dyn
