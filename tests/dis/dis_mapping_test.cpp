// The NED world of the flight model to the wire and back: a local aircraft's truth, through the
// send scheduler's report, the encoder and decoder, to a receiver's dead-reckoning inputs.

#include "dis/dis_mapping.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "dynamics/orientation.hpp"
#include "dynamics/units.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::dis {
namespace {

constexpr double kF32Rel = 2e-7;  // relative rounding of an f32

dyn::Snapshot turning_aircraft() {
  dyn::Snapshot s;
  s.position_ned_m = {1200.0, -350.0, -1500.0};
  s.attitude = dyn::quaternion_from_euler(
      {.psi_rad = 20 * kRadPerDeg, .theta_rad = 10 * kRadPerDeg, .phi_rad = 30 * kRadPerDeg});
  s.velocity_body_mps = {150.0, 2.0, 5.0};
  s.body_rates_rps = {0.01, 0.05, 0.1};
  s.velocity_ned_mps = dyn::dcm_from_quaternion(s.attitude) * s.velocity_body_mps;
  s.acceleration_ned_mps2 = {0.5, 15.0, -0.2};
  return s;
}

const dyn::TangentPlane kNpsPlane(dyn::Geodetic{
    .latitude_rad = 36.597 * kRadPerDeg, .longitude_rad = -121.874 * kRadPerDeg, .altitude_m = 0});

class DisMappingRoundTrip : public testing::TestWithParam<dyn::DrAlgorithm> {};

TEST_P(DisMappingRoundTrip, ReceiverReadsWhatTheSenderReported) {
  const dyn::EntityTruth truth = ecef_truth(turning_aircraft(), kNpsPlane, 100.0);
  const dyn::DrKinematics sent = dyn::kinematics_for_pdu(truth, GetParam());

  pdu::EntityState pdu;
  write_kinematics(sent, pdu);
  std::array<std::byte, pdu::kEntityStateSize> bytes{};
  ASSERT_EQ(pdu::encode_entity_state(pdu, bytes), bytes.size());
  pdu::EntityState decoded;
  ASSERT_EQ(pdu::decode_entity_state(bytes, decoded).status, pdu::DecodeStatus::ok);
  const dyn::DrKinematics got = read_kinematics(decoded);

  EXPECT_EQ(got.algorithm, sent.algorithm);
  EXPECT_EQ(got.location_ecef_m, sent.location_ecef_m);  // f64 on the wire
  EXPECT_LT((got.velocity_dr_axes_mps - sent.velocity_dr_axes_mps).norm(),
            200.0 * 4 * kF32Rel + 1e-6);
  EXPECT_LT((got.acceleration_dr_axes_mps2 - sent.acceleration_dr_axes_mps2).norm(),
            20.0 * kF32Rel);
  EXPECT_LT((got.body_rates_rps - sent.body_rates_rps).norm(), 1e-8);
  EXPECT_LT(dyn::orientation_error_rad(got.orientation, sent.orientation), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(AllAlgorithms, DisMappingRoundTrip,
                         testing::Values(dyn::DrAlgorithm::static_, dyn::DrAlgorithm::fpw,
                                         dyn::DrAlgorithm::rvw, dyn::DrAlgorithm::rpb,
                                         dyn::DrAlgorithm::rvb, dyn::DrAlgorithm::fvb));

TEST(DisMapping, TruthLandsAtTheLocalPositionAndAttitude) {
  const dyn::Snapshot s = turning_aircraft();
  const dyn::EntityTruth truth = ecef_truth(s, kNpsPlane, 0.0);
  EXPECT_LT((kNpsPlane.ned_from_ecef(truth.location_ecef_m) - s.position_ned_m).norm(), 1e-6);
  EXPECT_LT((kNpsPlane.ned_vector_from_ecef(truth.velocity_ecef_mps) - s.velocity_ned_mps).norm(),
            1e-9);
  const Eigen::Quaterniond back = kNpsPlane.attitude_from_orientation(truth.orientation);
  const Eigen::Quaterniond local(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]);
  EXPECT_LT(dyn::orientation_error_rad(back, local), 1e-12);
}

TEST(DisMapping, UnknownAlgorithmIsReadAsStatic) {
  pdu::EntityState pdu;
  pdu.dead_reckoning.algorithm = 0;
  EXPECT_EQ(read_kinematics(pdu).algorithm, dyn::DrAlgorithm::static_);
  pdu.dead_reckoning.algorithm = 11;
  EXPECT_EQ(read_kinematics(pdu).algorithm, dyn::DrAlgorithm::static_);
}

TEST(DisMapping, TimestampAgeWrapsAroundTheHour) {
  const double unix_s = 3600.0 * 499999 + 0.25;  // just past an hour
  const auto ts = pdu::encode_timestamp(unix_s - 0.5, pdu::TimeReference::absolute);
  EXPECT_NEAR(timestamp_age_s(ts, unix_s), 0.5, 1e-5);
  EXPECT_NEAR(
      timestamp_difference_s(ts, pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute)), 0.5,
      1e-5);
  EXPECT_NEAR(
      timestamp_difference_s(pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute), ts), -0.5,
      1e-5);
}

}  // namespace
}  // namespace disnode::dis
