#include "dynamics/send_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "dynamics/geodesy.hpp"
#include "dynamics/units.hpp"

namespace disnode::dyn {
namespace {

constexpr double kStandardGravityMps2 = 9.80665;
constexpr double kFrameStepS = 1.0 / 60.0;
constexpr double kSpeedMps = 200.0;

// truth built in ECEF through the tangent plane: rounding at ECEF magnitudes
constexpr double kEcefVectorTol = 1e-9;
// a receiver's error may exceed a threshold by no more than the DR rounding
constexpr double kThresholdSlack = 1e-6;

// the exercise origin: the scripted flights are flown in its NED plane and sent in ECEF
const TangentPlane kPlane({36.597 * kRadPerDeg, -121.874 * kRadPerDeg, 0.0});

using Flight = std::function<EntityTruth(double)>;

EntityTruth from_plane(double t, const Eigen::Vector3d& position_ned,
                       const Eigen::Vector3d& velocity_ned, const Eigen::Vector3d& accel_ned,
                       const Eigen::Quaterniond& body_to_ned, const Eigen::Vector3d& body_rates) {
  return {t,
          kPlane.ecef_from_ned(position_ned),
          kPlane.ecef_vector_from_ned(velocity_ned),
          kPlane.ecef_vector_from_ned(accel_ned),
          kPlane.orientation_from_attitude(body_to_ned),
          body_rates};
}

Eigen::Quaterniond yaw(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}

// level flight at 200 m/s on heading 30 deg, 3000 m up
EntityTruth straight_flight(double t) {
  const double heading = 30 * kRadPerDeg;
  const Eigen::Vector3d v = kSpeedMps * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
  return from_plane(t, Eigen::Vector3d(0, 0, -3000) + v * t, v, Eigen::Vector3d::Zero(),
                    yaw(heading), Eigen::Vector3d::Zero());
}

// a level coordinated turn at 200 m/s and 30 deg of bank: 1.6 deg/s, radius 7 km
EntityTruth coordinated_turn(double t) {
  const double bank = 30 * kRadPerDeg, rate = kStandardGravityMps2 * std::tan(bank) / kSpeedMps;
  const double heading0 = 30 * kRadPerDeg, heading = heading0 + rate * t;
  const double radius = kSpeedMps / rate;
  const Eigen::Vector3d position(radius * (std::sin(heading) - std::sin(heading0)),
                                 -radius * (std::cos(heading) - std::cos(heading0)), -3000);
  const Eigen::Vector3d velocity =
      kSpeedMps * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
  const Eigen::Vector3d accel =
      kSpeedMps * rate * Eigen::Vector3d(-std::sin(heading), std::cos(heading), 0);
  const Eigen::Quaterniond q = yaw(heading) * Eigen::AngleAxisd(bank, Eigen::Vector3d::UnitX());
  // body rates of a heading rate with the wings banked: (0, sin(bank), cos(bank)) * rate
  return from_plane(t, position, velocity, accel, q,
                    rate * Eigen::Vector3d(0, std::sin(bank), std::cos(bank)));
}

// straight flight that starts rolling at 10 deg/s at t = 2 s (the path stays straight)
constexpr double kRollStepS = 2.0;
constexpr double kRollRateRps = 10 * kRadPerDeg;
EntityTruth roll_step(double t) {
  EntityTruth truth = straight_flight(t);
  if (t < kRollStepS) return truth;
  truth.orientation = truth.orientation *
                      Eigen::AngleAxisd(kRollRateRps * (t - kRollStepS), Eigen::Vector3d::UnitX());
  truth.body_rates_rps = {kRollRateRps, 0, 0};
  return truth;
}

struct Send {
  double time_s;
  SendReason reason;
};

std::vector<Send> fly_policy(const SendPolicy& policy, const Flight& flight, double duration_s) {
  SendScheduler scheduler(policy);
  std::vector<Send> sends;
  const int frames = static_cast<int>(std::lround(duration_s / kFrameStepS));
  for (int k = 0; k <= frames; ++k) {
    const double t = k * kFrameStepS;
    const SendReason reason = scheduler.update(flight(t));
    if (reason != SendReason::none) sends.push_back({t, reason});
  }
  return sends;
}

int count(const std::vector<Send>& sends, SendReason reason) {
  int n = 0;
  for (const Send& s : sends) n += s.reason == reason ? 1 : 0;
  return n;
}

// asserts the sends are the initial one and then heartbeats every heartbeat_s
void expect_only_heartbeats(const std::vector<Send>& sends, double duration_s, double heartbeat_s) {
  ASSERT_FALSE(sends.empty());
  EXPECT_EQ(sends[0].reason, SendReason::initial);
  EXPECT_EQ(sends[0].time_s, 0.0);
  const int expected = static_cast<int>(std::floor(duration_s / heartbeat_s + 1e-9));
  ASSERT_EQ(static_cast<int>(sends.size()), expected + 1);
  for (int i = 1; i <= expected; ++i) {
    EXPECT_EQ(sends[i].reason, SendReason::heartbeat)
        << to_string(sends[i].reason) << " at " << sends[i].time_s;
    EXPECT_NEAR(sends[i].time_s, i * heartbeat_s, 0.5 * kFrameStepS);
  }
}

SendPolicy announcing(DrAlgorithm algorithm) {
  SendPolicy policy;
  policy.algorithm = algorithm;
  return policy;
}

TEST(SendPolicyStraightFlight, SendsOnlyHeartbeats) {
  for (DrAlgorithm algorithm :
       {DrAlgorithm::rvb, DrAlgorithm::rpb, DrAlgorithm::fpw, DrAlgorithm::rvw}) {
    SCOPED_TRACE(static_cast<int>(algorithm));
    expect_only_heartbeats(fly_policy(announcing(algorithm), straight_flight, 30.0), 30.0, 5.0);
  }
}

TEST(SendPolicySteadyTurn, RotatingBodyAlgorithmsSendOnlyHeartbeats) {
  for (DrAlgorithm algorithm : {DrAlgorithm::rvb, DrAlgorithm::rpb}) {
    SCOPED_TRACE(static_cast<int>(algorithm));
    expect_only_heartbeats(fly_policy(announcing(algorithm), coordinated_turn, 60.0), 60.0, 5.0);
  }
}

TEST(SendPolicySteadyTurn, FpwSendsOften) {
  const std::vector<Send> sends = fly_policy(announcing(DrAlgorithm::fpw), coordinated_turn, 60.0);
  const int position = count(sends, SendReason::position_error);
  const int orientation = count(sends, SendReason::orientation_error);
  std::printf("60 s coordinated turn: FPW sends %d times (%d position, %d orientation), RVB %zu\n",
              static_cast<int>(sends.size()), position, orientation,
              fly_policy(announcing(DrAlgorithm::rvb), coordinated_turn, 60.0).size());
  // 1 m of error builds up in about 0.6 s at 5.7 m/s^2 of centripetal acceleration
  EXPECT_GT(position, 60);
  EXPECT_EQ(count(sends, SendReason::heartbeat), 0);
}

TEST(SendPolicyRateChange, RollRateStepTriggersASend) {
  const std::vector<Send> sends = fly_policy(announcing(DrAlgorithm::rvb), roll_step, 20.0);
  ASSERT_GE(sends.size(), 2u);
  EXPECT_EQ(sends[1].reason, SendReason::rate_change);
  EXPECT_NEAR(sends[1].time_s, kRollStepS, 1e-9);
  // with the new rate announced the roll is dead-reckoned exactly: heartbeats from then on
  for (std::size_t i = 2; i < sends.size(); ++i) {
    EXPECT_EQ(sends[i].reason, SendReason::heartbeat) << sends[i].time_s;
    EXPECT_NEAR(sends[i].time_s - sends[i - 1].time_s, 5.0, 0.5 * kFrameStepS);
  }
}

TEST(SendPolicyRateChange, SwitchedOffTheOrientationErrorCatchesTheRollLater) {
  SendPolicy policy = announcing(DrAlgorithm::rvb);
  policy.rate_change_threshold_dps = 0;
  const std::vector<Send> sends = fly_policy(policy, roll_step, 20.0);
  ASSERT_GE(sends.size(), 2u);
  EXPECT_EQ(count(sends, SendReason::rate_change), 0);
  // 3 deg at 10 deg/s: 0.3 s after the step
  EXPECT_EQ(sends[1].reason, SendReason::orientation_error);
  EXPECT_NEAR(sends[1].time_s, kRollStepS + 0.3, 1.5 * kFrameStepS);
}

TEST(SendPolicyTakeBack, ARefusedSendIsDecidedAgainTheNextFrame) {
  // the roll step's rate-change PDU is refused by the network: the receivers still hold the
  // report before it, so the next frame sends again, for the same reason, with its own state
  SendScheduler scheduler(announcing(DrAlgorithm::rvb));
  ASSERT_EQ(scheduler.update(roll_step(0)), SendReason::initial);
  scheduler.take_back();
  EXPECT_FALSE(scheduler.has_sent());
  ASSERT_EQ(scheduler.update(roll_step(kFrameStepS)), SendReason::initial);
  const DrKinematics held = scheduler.last_sent();

  const int step_frame = static_cast<int>(std::lround(kRollStepS / kFrameStepS));
  for (int k = 2; k < step_frame; ++k) {
    ASSERT_EQ(scheduler.update(roll_step(k * kFrameStepS)), SendReason::none) << k;
  }
  ASSERT_EQ(scheduler.update(roll_step(step_frame * kFrameStepS)), SendReason::rate_change);
  scheduler.take_back();
  EXPECT_EQ(scheduler.last_sent().body_rates_rps, held.body_rates_rps);
  EXPECT_EQ(scheduler.last_send_time_s(), kFrameStepS);
  const EntityTruth next = roll_step((step_frame + 1) * kFrameStepS);
  ASSERT_EQ(scheduler.update(next), SendReason::rate_change);
  EXPECT_EQ(scheduler.last_send_time_s(), next.time_s);

  // taken back, the next PDU's content is that frame's truth, as if the refused one never was
  SendScheduler never_refused(announcing(DrAlgorithm::rvb));
  never_refused.update(roll_step(kFrameStepS));
  ASSERT_EQ(never_refused.update(next), SendReason::rate_change);
  EXPECT_EQ(scheduler.last_sent().location_ecef_m, never_refused.last_sent().location_ecef_m);
  EXPECT_EQ(scheduler.last_sent().body_rates_rps, never_refused.last_sent().body_rates_rps);
}

TEST(SendPolicyFixedRate, SendsAtThatRate) {
  // every other rule off
  SendPolicy policy{.algorithm = DrAlgorithm::rvb,
                    .position_threshold_m = 0,
                    .orientation_threshold_deg = 0,
                    .rate_change_threshold_dps = 0,
                    .heartbeat_s = 0,
                    .fixed_rate_hz = 10.0};
  std::vector<Send> sends = fly_policy(policy, coordinated_turn, 10.0);
  ASSERT_EQ(sends.size(), 101u);
  for (std::size_t i = 1; i < sends.size(); ++i) {
    EXPECT_EQ(sends[i].reason, SendReason::fixed_rate);
    EXPECT_NEAR(sends[i].time_s, 0.1 * static_cast<double>(i), 1e-9);
  }

  // a rate that is no divisor of the frame rate still averages out
  policy.fixed_rate_hz = 7.0;
  sends = fly_policy(policy, coordinated_turn, 60.0);
  EXPECT_EQ(count(sends, SendReason::fixed_rate), 420);

  // with the other rules on, the fixed rate keeps the heartbeat from ever firing
  policy = announcing(DrAlgorithm::rvb);
  policy.fixed_rate_hz = 2.0;
  sends = fly_policy(policy, straight_flight, 30.0);
  EXPECT_EQ(count(sends, SendReason::fixed_rate), 60);
  EXPECT_EQ(count(sends, SendReason::heartbeat), 0);
}

TEST(SendPolicySwitches, ZeroTurnsEachRuleOff) {
  SendPolicy policy = announcing(DrAlgorithm::rvb);
  policy.heartbeat_s = 0;
  EXPECT_EQ(fly_policy(policy, straight_flight, 30.0).size(), 1u);  // the initial send alone

  policy = announcing(DrAlgorithm::fpw);
  policy.position_threshold_m = 0;
  std::vector<Send> sends = fly_policy(policy, coordinated_turn, 30.0);
  EXPECT_EQ(count(sends, SendReason::position_error), 0);
  EXPECT_GT(count(sends, SendReason::orientation_error), 5);

  policy = announcing(DrAlgorithm::fpw);
  policy.orientation_threshold_deg = 0;
  sends = fly_policy(policy, coordinated_turn, 30.0);
  EXPECT_EQ(count(sends, SendReason::orientation_error), 0);
  EXPECT_GT(count(sends, SendReason::position_error), 30);

  policy.position_threshold_m = 0;
  expect_only_heartbeats(fly_policy(policy, coordinated_turn, 30.0), 30.0, 5.0);

  policy = announcing(DrAlgorithm::rvb);
  EXPECT_EQ(count(fly_policy(policy, coordinated_turn, 30.0), SendReason::fixed_rate), 0);
}

TEST(SendPolicyPduContent, BodyAlgorithmsCarryBodyAxesAndTheBodyDerivative) {
  const EntityTruth truth = coordinated_turn(7.0);
  const DrKinematics body = kinematics_for_pdu(truth, DrAlgorithm::rvb);
  EXPECT_LT((body.velocity_dr_axes_mps - Eigen::Vector3d(kSpeedMps, 0, 0)).norm(), kEcefVectorTol);
  // a steady turn: d(v_b)/dt = 0 although the inertial acceleration is 5.7 m/s^2
  EXPECT_GT(truth.acceleration_ecef_mps2.norm(), 5.0);
  EXPECT_LT(body.acceleration_dr_axes_mps2.norm(), kEcefVectorTol);
  EXPECT_EQ(body.body_rates_rps, truth.body_rates_rps);
  EXPECT_EQ(body.location_ecef_m, truth.location_ecef_m);
  // and world_acceleration() puts the centripetal part back
  EXPECT_LT((world_acceleration(body.orientation, body.velocity_dr_axes_mps,
                                body.acceleration_dr_axes_mps2, body.body_rates_rps) -
             truth.acceleration_ecef_mps2)
                .norm(),
            kEcefVectorTol);

  const DrKinematics world = kinematics_for_pdu(truth, DrAlgorithm::fvw);
  EXPECT_EQ(world.velocity_dr_axes_mps, truth.velocity_ecef_mps);
  EXPECT_EQ(world.acceleration_dr_axes_mps2, truth.acceleration_ecef_mps2);
}

TEST(SendPolicyEndToEnd, AReceiverStaysWithinTheThresholds) {
  // a receiver restarts its track at every send and draws the track in between
  for (DrAlgorithm algorithm :
       {DrAlgorithm::fpw, DrAlgorithm::rvw, DrAlgorithm::rvb, DrAlgorithm::fvb}) {
    for (const Flight& flight : {Flight(coordinated_turn), Flight(roll_step)}) {
      const SendPolicy policy = announcing(algorithm);
      SendScheduler sender(policy);
      DrTrack receiver;
      double worst_m = 0, worst_deg = 0;
      for (int k = 0; k <= 1800; ++k) {
        const EntityTruth truth = flight(k * kFrameStepS);
        if (sender.update(truth) != SendReason::none)
          receiver.reset(sender.last_sent(), kFrameStepS);
        worst_m =
            std::max(worst_m, position_error_m(receiver.location_ecef_m(), truth.location_ecef_m));
        worst_deg =
            std::max(worst_deg,
                     orientation_error_rad(receiver.orientation(), truth.orientation) / kRadPerDeg);
        receiver.advance();
      }
      EXPECT_LE(worst_m, policy.position_threshold_m + kThresholdSlack)
          << static_cast<int>(algorithm);
      EXPECT_LE(worst_deg, policy.orientation_threshold_deg + kThresholdSlack)
          << static_cast<int>(algorithm);
    }
  }
}

// Right at a threshold the send rules decide as the exact error does (the distance's square
// root, the normalised attitude), to the last bit; due() says what update() then does. The
// truths lie a few units in the last place either side of the threshold, near the origin where
// the location resolves them; the attitude is not normalised.
struct AtThreshold {
  int over = 0, under = 0;
};

AtThreshold decide_at_threshold(const SendPolicy& policy,
                                const std::function<EntityTruth(const DrPose&, double)>& near) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const EntityTruth first{0.0,
                          Eigen::Vector3d(1, 2, 3),
                          Eigen::Vector3d(100, -20, 5),
                          Eigen::Vector3d(0.5, 0, -1),
                          Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized(),
                          Eigen::Vector3d::Zero()};
  AtThreshold counts;
  for (int n = 0; n < 20000; ++n) {
    SendScheduler scheduler(policy);
    scheduler.update(first);
    const double t = 0.25;
    const EntityTruth truth = near(dead_reckon(scheduler.last_sent(), t), 2e-15 * unit(random));
    const SendReason due =
        scheduler.due(t, truth.location_ecef_m, truth.orientation, truth.body_rates_rps);
    const DrPose dr = dead_reckon(scheduler.last_sent(), t);
    const bool exact = policy.position_threshold_m > 0
                           ? position_error_m(dr.location_ecef_m, truth.location_ecef_m) >
                                 policy.position_threshold_m
                           : std::abs(dr.orientation.dot(truth.orientation.normalized())) <
                                 std::cos(0.5 * policy.orientation_threshold_deg * kRadPerDeg);
    EXPECT_EQ(due != SendReason::none, exact) << n;
    EXPECT_EQ(scheduler.update(truth), due) << n;
    ++(exact ? counts.over : counts.under);
  }
  return counts;
}

TEST(SendPolicyThresholds, PositionRightAtTheThresholdIsDecidedAsTheExactDistance) {
  for (const double threshold_m : {0.5, 1.0, 2.5}) {
    const SendPolicy policy{.algorithm = DrAlgorithm::fvw,
                            .position_threshold_m = threshold_m,
                            .orientation_threshold_deg = 0,
                            .rate_change_threshold_dps = 0,
                            .heartbeat_s = 0};
    const Eigen::Vector3d direction = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
    const AtThreshold counts = decide_at_threshold(policy, [&](const DrPose& dr, double r) {
      return EntityTruth{0.25, dr.location_ecef_m + threshold_m * (1 + r) * direction};
    });
    EXPECT_GT(counts.over, 1000) << threshold_m;
    EXPECT_GT(counts.under, 1000) << threshold_m;
  }
}

TEST(SendPolicyThresholds, OrientationRightAtTheThresholdIsDecidedAsTheExactAngle) {
  for (const double threshold_deg : {0.5, 3.0, 10.0}) {
    const SendPolicy policy{.algorithm = DrAlgorithm::rvw,
                            .position_threshold_m = 0,
                            .orientation_threshold_deg = threshold_deg,
                            .rate_change_threshold_dps = 0,
                            .heartbeat_s = 0};
    const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.6, 0.7).normalized();
    const AtThreshold counts = decide_at_threshold(policy, [&](const DrPose& dr, double r) {
      const Eigen::Quaterniond turned =
          dr.orientation *
          Eigen::Quaterniond(Eigen::AngleAxisd(threshold_deg * kRadPerDeg * (1 + 1e3 * r), axis));
      EntityTruth truth{0.25, dr.location_ecef_m};
      truth.orientation.coeffs() = 1.0003 * turned.coeffs();  // not of unit norm
      return truth;
    });
    EXPECT_GT(counts.over, 1000) << threshold_deg;
    EXPECT_GT(counts.under, 1000) << threshold_deg;
  }
}

TEST(SendPolicyReasons, NamesAreDistinct) {
  std::set<std::string> names;
  for (SendReason r : {SendReason::none, SendReason::initial, SendReason::position_error,
                       SendReason::orientation_error, SendReason::rate_change,
                       SendReason::heartbeat, SendReason::fixed_rate}) {
    names.insert(to_string(r));
  }
  EXPECT_EQ(names.size(), 7u);
}

}  // namespace
}  // namespace disnode::dyn
