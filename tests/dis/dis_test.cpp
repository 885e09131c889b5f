// The one header a user includes (dis/dis.hpp), used as its comment shows: an entity of one's own
// in NED, sent by the send policy, decoded and dead-reckoned by a receiver's table. The truth is
// written here in closed form (a straight line, a steady turn), not by the flight model.

#include "dis/dis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace disnode::dis {
namespace {

constexpr double kFirstFrameUnixS = 1.8e9 + 12.0;  // a UNIX time
constexpr double kFrameStepS = 1.0 / 60;
constexpr int kFrames = 12 * 60;
// platform, air, USA, attack/strike, A-4 (SISO-REF-010)
constexpr pdu::EntityType kA4{
    .kind = 1, .domain = 2, .country = 225, .category = 2, .subcategory = 1};
// beyond the send policy's threshold, what the wire's float velocity and rates and the
// receiver's frame-by-frame track may add over 5 s
constexpr double kWireTolM = 0.05;

const dyn::TangentPlane kPlane(dyn::Geodetic{.latitude_rad = 36.6 * std::numbers::pi / 180,
                                             .longitude_rad = -121.9 * std::numbers::pi / 180,
                                             .altitude_m = 0});

// level flight at speed_mps, turning right at yaw_rate_rps (straight when 0), 1000 m up
NedState turning(double t_s, double speed_mps, double yaw_rate_rps) {
  const double psi = yaw_rate_rps * t_s;
  NedState s;
  s.position_ned_m = yaw_rate_rps == 0
                         ? Eigen::Vector3d(speed_mps * t_s, 0, -1000)
                         : Eigen::Vector3d(speed_mps / yaw_rate_rps * std::sin(psi),
                                           speed_mps / yaw_rate_rps * (1 - std::cos(psi)), -1000);
  s.velocity_ned_mps = {speed_mps * std::cos(psi), speed_mps * std::sin(psi), 0};
  s.acceleration_ned_mps2 = {-speed_mps * yaw_rate_rps * std::sin(psi),
                             speed_mps * yaw_rate_rps * std::cos(psi), 0};
  s.attitude = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ());
  s.body_rates_rps = {0, 0, yaw_rate_rps};
  return s;
}

struct Exchange {
  std::vector<dyn::SendReason> reasons;  // of every PDU sent
  double max_error_m = 0;                // the receiver's dead reckoning against the truth
  pdu::EntityState last_received;
};

// Sends one entity, dead-reckoned by `algorithm`, for kFrames frames and receives every PDU it
// sends, frame by frame.
Exchange exchange(double speed_mps, double yaw_rate_rps,
                  dyn::DrAlgorithm algorithm = dyn::DrAlgorithm::rvb) {
  const LocalEntity me{.entity_id = {7, 3, 42},
                       .entity_type = kA4,
                       .force_id = 2,
                       .marking = "MINE",
                       .algorithm = algorithm};
  Announcer announcer(std::span(&me, 1), {.exercise_id = 9, .send_policy = dyn::SendPolicy{}});
  EntityTable table({.frame_step_s = kFrameStepS});
  Exchange out;
  const auto no_exit = [](const RemoteEntity&) { ADD_FAILURE() << "the entity left"; };
  for (int frame = 0; frame < kFrames; ++frame) {
    const double unix_s = kFirstFrameUnixS + frame * kFrameStepS;
    table.advance(unix_s, no_exit);
    const dyn::EntityTruth truth =
        ecef_truth(turning(frame * kFrameStepS, speed_mps, yaw_rate_rps), kPlane, unix_s);
    dyn::SendReason reason{};
    const std::span<const std::byte> bytes = announcer.update(0, truth, reason);
    if (!bytes.empty()) {
      out.reasons.push_back(reason);
      EXPECT_EQ(pdu::decode_entity_state(bytes, out.last_received).status, pdu::DecodeStatus::ok);
      table.apply(out.last_received, unix_s, no_exit);
    }
    EXPECT_EQ(table.size(), 1u);
    const double error_m =
        (table.track_of(table.entities()[0]).location_ecef_m() - truth.location_ecef_m).norm();
    out.max_error_m = std::max(out.max_error_m, error_m);
  }
  return out;
}

TEST(Dis, AStraightLineIsSentOnceAndThenOnlyByHeartbeat) {
  const Exchange x = exchange(100, 0);
  const std::vector<dyn::SendReason> expected = {
      dyn::SendReason::initial, dyn::SendReason::heartbeat, dyn::SendReason::heartbeat};
  EXPECT_EQ(x.reasons, expected);  // at 0, 5 and 10 s
  EXPECT_LT(x.max_error_m, kWireTolM);
}

TEST(Dis, ASteadyTurnIsDeadReckonedByRvbWithHeartbeatsOnly) {
  const Exchange x = exchange(150, 0.2);
  EXPECT_EQ(x.reasons.size(), 3u);
  EXPECT_LT(x.max_error_m, kWireTolM);
}

TEST(Dis, ATurnReckonedInAStraightLineKeepsTheReceiverWithinThePositionThreshold) {
  const Exchange x = exchange(150, 0.2, dyn::DrAlgorithm::fpw);
  const double threshold_m = dyn::SendPolicy{}.position_threshold_m;
  EXPECT_LT(x.max_error_m, threshold_m + kWireTolM);
  EXPECT_GT(x.max_error_m, 10 * kWireTolM);  // the receiver did drift from the truth
  EXPECT_GT(std::count(x.reasons.begin(), x.reasons.end(), dyn::SendReason::position_error), 20);
}

TEST(Dis, TheReceivedPduCarriesTheEntitysIdentity) {
  const Exchange x = exchange(100, 0);
  const pdu::EntityState& p = x.last_received;
  EXPECT_EQ(p.entity_id, (pdu::EntityId{7, 3, 42}));
  EXPECT_EQ(p.header.exercise_id, 9);
  EXPECT_EQ(p.force_id, 2);
  EXPECT_EQ(p.entity_type, kA4);
  EXPECT_EQ(p.marking.text(), "MINE");
  EXPECT_EQ(p.dead_reckoning.algorithm, static_cast<std::uint8_t>(dyn::DrAlgorithm::rvb));
}

TEST(Dis, NedStateAndSnapshotGiveOneTruth) {
  const NedState n = turning(3.0, 120, 0.1);
  dyn::Snapshot s;
  s.position_ned_m = n.position_ned_m;
  s.velocity_ned_mps = n.velocity_ned_mps;
  s.acceleration_ned_mps2 = n.acceleration_ned_mps2;
  s.attitude = {n.attitude.w(), n.attitude.x(), n.attitude.y(), n.attitude.z()};
  s.body_rates_rps = n.body_rates_rps;
  const dyn::EntityTruth a = ecef_truth(n, kPlane, kFirstFrameUnixS);
  const dyn::EntityTruth b = ecef_truth(s, kPlane, kFirstFrameUnixS);
  EXPECT_EQ(a.location_ecef_m, b.location_ecef_m);
  EXPECT_EQ(a.velocity_ecef_mps, b.velocity_ecef_mps);
  EXPECT_EQ(a.orientation.coeffs(), b.orientation.coeffs());
  // the NED position is where the plane says, 1000 m above its origin
  EXPECT_NEAR((a.location_ecef_m - kPlane.origin_ecef_m()).norm(),
              std::hypot(n.position_ned_m.x(), n.position_ned_m.y(), 1000.0), 1e-6);
}

}  // namespace
}  // namespace disnode::dis
