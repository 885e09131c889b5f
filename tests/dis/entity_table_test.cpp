// The entity table: joins, updates, duplicates, stale and deactivated reports, reports from the
// future, the limit, the timeout, and dead reckoning placed at the frame; checked against
// dyn::dead_reckon directly.

#include "dis/entity_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "dis/dis_mapping.hpp"
#include "pdu/timestamp.hpp"

namespace disnode::dis {
namespace {

constexpr double kT0 = 1.8e9 + 12.0;  // a UNIX time
constexpr double kStep = 1.0 / 60;
constexpr double kPosTol = 1e-6;  // m; the PDU carries velocity as f32

pdu::EntityState report(std::uint16_t entity, double unix_s) {
  pdu::EntityState pdu;
  pdu.entity_id = {2, 1, entity};
  pdu.location_ecef_m = {-2707135.985, -4353750.737, 3781611.558};
  pdu.linear_velocity_ecef_mps = {100.0F, -20.0F, 5.0F};
  pdu.orientation_rad = {0.3F, -0.9F, 2.5F};
  pdu.dead_reckoning.algorithm = static_cast<std::uint8_t>(dyn::DrAlgorithm::rvb);
  pdu.dead_reckoning.angular_velocity_body_rps = {0.01F, 0.02F, 0.1F};
  pdu.header.timestamp = pdu::encode_timestamp(unix_s, pdu::TimeReference::absolute);
  return pdu;
}

// the same report with another timestamp reference and time, and moved north by north_m (ECEF z
// for simplicity: far away is far away)
pdu::EntityState report_at(std::uint16_t entity, double time_s, pdu::TimeReference reference,
                           double north_m = 0) {
  pdu::EntityState pdu = report(entity, 0);
  pdu.header.timestamp = pdu::encode_timestamp(time_s, reference);
  pdu.location_ecef_m[2] += north_m;
  return pdu;
}

double location_z(const EntityTable& table) {
  return table.entities()[0].report.location_ecef_m.z();
}

struct Left {
  std::vector<pdu::EntityId> ids;
  void operator()(const RemoteEntity& e) { ids.push_back(e.id); }
};

TEST(EntityTable, JoinsThenUpdatesAndIgnoresDuplicatesAndStaleReports) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  EXPECT_EQ(table.apply(report(1, kT0), kT0, left), Arrival::joined);
  EXPECT_EQ(table.apply(report(1, kT0), kT0, left), Arrival::duplicate);
  EXPECT_EQ(table.apply(report(1, kT0 + 1), kT0 + 1, left), Arrival::updated);
  EXPECT_EQ(table.apply(report(1, kT0 + 0.5), kT0 + 1, left), Arrival::stale);
  EXPECT_EQ(table.size(), 1u);
  EXPECT_EQ(table.entities()[0].pdus, 2u);
  EXPECT_TRUE(left.ids.empty());
}

TEST(EntityTable, StalenessSurvivesTheHourWrapOfTimestamps) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const double before_hour = 3600.0 * 500000 - 0.5;  // timestamps wrap 0.5 s later
  ASSERT_EQ(table.apply(report(1, before_hour), before_hour, left), Arrival::joined);
  EXPECT_EQ(table.apply(report(1, before_hour + 1), before_hour + 1, left), Arrival::updated);
  EXPECT_EQ(table.apply(report(1, before_hour + 0.2), before_hour + 1, left), Arrival::stale);
}

TEST(EntityTable, AnAbsoluteTimestampFromTheFutureCannotHijackAnEntity) {
  // one report stamped 25 minutes ahead and 100 km away, between genuine ones: refused, and
  // every genuine report after it is taken
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto absolute = pdu::TimeReference::absolute;
  ASSERT_EQ(table.apply(report_at(1, kT0, absolute), kT0, left), Arrival::joined);
  const double genuine_z = location_z(table);
  EXPECT_EQ(table.apply(report_at(1, kT0 + 1500, absolute, 1e5), kT0 + 0.1, left), Arrival::future);
  EXPECT_EQ(location_z(table), genuine_z);
  EXPECT_EQ(table.apply(report_at(1, kT0 + 0.2, absolute), kT0 + 0.2, left), Arrival::updated);
  // nor can it bring in an entity of its own
  EXPECT_EQ(table.apply(report_at(2, kT0 + 1500, absolute), kT0 + 0.3, left), Arrival::future);
  EXPECT_EQ(table.size(), 1u);
}

TEST(EntityTable, GenuineUpdatesWinBackWithinTheBoundAfterATimestampJustInsideIt) {
  // a report just inside the bound is taken; the genuine reports are older for at most the
  // bound (1 s), well within a heartbeat (5 s)
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto absolute = pdu::TimeReference::absolute;
  ASSERT_EQ(table.apply(report_at(1, kT0, absolute), kT0, left), Arrival::joined);
  EXPECT_EQ(table.apply(report_at(1, kT0 + 0.1 + 0.95, absolute, 1e5), kT0 + 0.1, left),
            Arrival::updated);
  EXPECT_EQ(table.apply(report_at(1, kT0 + 0.5, absolute), kT0 + 0.5, left), Arrival::stale);
  EXPECT_EQ(table.apply(report_at(1, kT0 + 1.1, absolute), kT0 + 1.1, left), Arrival::updated);
  EXPECT_NEAR(location_z(table), report(1, 0).location_ecef_m[2], 1e-6);
}

TEST(EntityTable, TheFutureBoundHoldsAcrossTheHourWrap) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto absolute = pdu::TimeReference::absolute;
  const double before_hour = 3600.0 * 500000 - 0.5;  // timestamps wrap 0.5 s later
  // 0.7 s ahead: 0.2 s past the next hour, a small timestamp; taken
  ASSERT_EQ(table.apply(report_at(1, before_hour + 0.7, absolute), before_hour, left),
            Arrival::joined);
  // 25 minutes ahead, past the hour: refused on both sides of it
  EXPECT_EQ(table.apply(report_at(1, before_hour + 1500, absolute), before_hour, left),
            Arrival::future);
  EXPECT_EQ(table.apply(report_at(1, before_hour + 1.0 + 1500, absolute), before_hour + 1.0, left),
            Arrival::future);
  EXPECT_EQ(table.apply(report_at(1, before_hour + 1.0, absolute), before_hour + 1.0, left),
            Arrival::updated);
}

TEST(EntityTable, ARelativeTimestampMayRunAheadOfTheReportHeldOnlyAsFastAsThisClock) {
  // relative: the sender's own clock, judged against the report held and the time since
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto relative = pdu::TimeReference::relative;
  ASSERT_EQ(table.apply(report_at(1, 100.0, relative), kT0, left), Arrival::joined);
  EXPECT_EQ(table.apply(report_at(1, 100.0 + 1500, relative, 1e5), kT0 + 0.1, left),
            Arrival::future);
  EXPECT_EQ(table.apply(report_at(1, 100.2, relative), kT0 + 0.2, left), Arrival::updated);
  // 2 s of its clock in 1.5 s of this one: within the bound
  EXPECT_EQ(table.apply(report_at(1, 102.2, relative), kT0 + 1.7, left), Arrival::updated);
  EXPECT_EQ(table.apply(report_at(1, 102.0, relative), kT0 + 1.8, left), Arrival::stale);
}

TEST(EntityTable, ARelativeClockFarBehindTheReportHeldStartsTheEntityAgain) {
  // the lying report came first (or the sender restarted): a genuine report far behind it is no
  // late copy, and the entity restarts from it
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto relative = pdu::TimeReference::relative;
  ASSERT_EQ(table.apply(report_at(1, 1600.0, relative, 1e5), kT0, left), Arrival::joined);
  EXPECT_EQ(table.apply(report_at(1, 100.1, relative), kT0 + 0.1, left), Arrival::updated);
  EXPECT_NEAR(location_z(table), report(1, 0).location_ecef_m[2], 1e-6);
  EXPECT_EQ(table.apply(report_at(1, 100.3, relative), kT0 + 0.3, left), Arrival::updated);
}

TEST(EntityTable, RefusesNewEntitiesPastTheLimitWhileKnownOnesKeepWorking) {
  EntityTable table({.entity_limit = 3, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  for (std::uint16_t e = 1; e <= 3; ++e)
    EXPECT_EQ(table.apply(report(e, kT0), kT0, left), Arrival::joined);
  EXPECT_EQ(table.apply(report(4, kT0), kT0, left), Arrival::refused);
  EXPECT_EQ(table.apply(report(2, kT0 + 1), kT0 + 1, left), Arrival::updated);
  EXPECT_EQ(table.size(), 3u);
}

TEST(EntityTable, DeactivatedReportRemovesAtOnce) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  table.apply(report(1, kT0), kT0, left);
  table.apply(report(2, kT0), kT0, left);
  pdu::EntityState last = report(1, kT0 + 0.1);
  last.appearance |= kAppearanceDeactivated;
  EXPECT_EQ(table.apply(last, kT0 + 0.1, left), Arrival::left);
  ASSERT_EQ(left.ids.size(), 1u);
  EXPECT_EQ(left.ids[0].entity, 1);
  ASSERT_EQ(table.size(), 1u);
  EXPECT_EQ(table.entities()[0].id.entity, 2);
  // the moved entity is still found by its id
  EXPECT_EQ(table.apply(report(2, kT0 + 0.2), kT0 + 0.2, left), Arrival::updated);
}

TEST(EntityTable, AnEntityMovedIntoARemovedOnesPlaceKeepsItsOwnTrackAndLastHeardTime) {
  // the table keeps each entity's track apart from its report: three entities 1 km apart, heard
  // at different times; the first leaves, and the last moves into its place
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  const auto absolute = pdu::TimeReference::absolute;
  for (std::uint16_t k = 1; k <= 3; ++k) {
    table.apply(report_at(k, kT0 + 0.1 * k, absolute, 1000.0 * k), kT0 + 0.1 * k, left);
  }
  pdu::EntityState last = report_at(1, kT0 + 0.4, absolute, 1000.0);
  last.appearance |= kAppearanceDeactivated;
  ASSERT_EQ(table.apply(last, kT0 + 0.4, left), Arrival::left);
  const double frame_unix_s = kT0 + 0.5;
  table.advance(frame_unix_s, left);
  ASSERT_EQ(table.size(), 2u);
  for (const RemoteEntity& e : table.entities()) {
    SCOPED_TRACE(e.id.entity);
    const double heard_unix_s = kT0 + 0.1 * e.id.entity;
    EXPECT_EQ(table.last_heard_unix_s(e), heard_unix_s);
    // placed at the frame it was taken, then moved on by one frame
    const double age_s =
        timestamp_age_s(report_at(e.id.entity, heard_unix_s, absolute).header.timestamp,
                        heard_unix_s) +
        kStep;
    const dyn::DrPose expected = dyn::dead_reckon(e.report, age_s);
    EXPECT_LT((table.track_of(e).location_ecef_m() - expected.location_ecef_m).norm(), kPosTol);
    EXPECT_NEAR(e.report.location_ecef_m.z() - report(0, 0).location_ecef_m[2],
                1000.0 * e.id.entity, 1e-6);
  }
}

TEST(EntityTable, DeactivationAtTheHeldTimestampStillRemoves) {
  // a node's last frame may send an update and the deactivation with one timestamp
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  table.apply(report(1, kT0), kT0, left);
  pdu::EntityState last = report(1, kT0);
  last.appearance |= kAppearanceDeactivated;
  EXPECT_EQ(table.apply(last, kT0, left), Arrival::left);
  EXPECT_EQ(table.size(), 0u);
}

TEST(EntityTable, SilentEntitiesTimeOutAfterTheTimeoutOnly) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  table.apply(report(1, kT0), kT0, left);
  table.apply(report(2, kT0 + 6), kT0 + 6, left);
  table.advance(kT0 + 11.9, left);
  EXPECT_TRUE(left.ids.empty());
  table.advance(kT0 + 12.1, left);
  ASSERT_EQ(left.ids.size(), 1u);
  EXPECT_EQ(left.ids[0].entity, 1);
  EXPECT_EQ(table.size(), 1u);
}

TEST(EntityTable, TracksFollowTheClosedFormFromALateReport) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  // the report is 50 ms old when its frame takes it
  const pdu::EntityState pdu = report(1, kT0 - 0.05);
  table.apply(pdu, kT0, left);
  const dyn::DrKinematics sent = read_kinematics(pdu);
  const double age_s = timestamp_age_s(pdu.header.timestamp, kT0);  // 0.05 s to a unit
  ASSERT_NEAR(age_s, 0.05, 2 * pdu::kTimestampUnitS);
  for (int frame = 0; frame <= 120; ++frame) {
    if (frame > 0) table.advance(kT0 + frame * kStep, left);
    const dyn::DrPose expected = dyn::dead_reckon(sent, age_s + frame * kStep);
    const dyn::DrTrack& track = table.track_of(table.entities()[0]);
    EXPECT_LT((track.location_ecef_m() - expected.location_ecef_m).norm(), kPosTol);
    EXPECT_LT(dyn::orientation_error_rad(track.orientation(), expected.orientation), 1e-9);
  }
}

TEST(EntityTable, AReportTakenBetweenFramesIsPlacedBackAtTheLastFrame) {
  // the event loop takes a report stamped 10 ms after the table's last frame, before the next
  // frame: the track is dead-reckoned back 10 ms, and the next frame puts it where the report
  // says it is a frame later; a report stamped further ahead than a frame (but within
  // max_ahead_s) counts as one frame
  for (const double ahead_s : {0.01, kStep, 0.9}) {
    SCOPED_TRACE(ahead_s);
    EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
    Left left;
    const pdu::EntityState pdu = report(1, kT0 + ahead_s);
    table.apply(pdu, kT0, left);
    const dyn::DrKinematics sent = read_kinematics(pdu);
    const double age_s = std::max(-kStep, timestamp_age_s(pdu.header.timestamp, kT0));
    ASSERT_NEAR(age_s, -std::min(ahead_s, kStep), 2 * pdu::kTimestampUnitS);
    for (int frame = 0; frame <= 60; ++frame) {
      if (frame > 0) table.advance(kT0 + frame * kStep, left);
      const dyn::DrPose expected = dyn::dead_reckon(sent, age_s + frame * kStep);
      const dyn::DrTrack& track = table.track_of(table.entities()[0]);
      EXPECT_LT((track.location_ecef_m() - expected.location_ecef_m).norm(), kPosTol);
      EXPECT_LT(dyn::orientation_error_rad(track.orientation(), expected.orientation), 1e-9);
    }
  }
}

TEST(EntityTable, MeasuresDeadReckoningErrorAgainstTheNextReport) {
  EntityTable table({.entity_limit = 10, .frame_step_s = kStep, .timeout_s = 12});
  Left left;
  table.apply(report(1, kT0), kT0, left);
  // the next report puts it 3 m east of where dead reckoning says it is
  pdu::EntityState next = report(1, kT0 + 2);
  const dyn::DrPose predicted = dyn::dead_reckon(read_kinematics(report(1, kT0)), 2.0);
  next.location_ecef_m = {predicted.location_ecef_m.x() + 3.0, predicted.location_ecef_m.y(),
                          predicted.location_ecef_m.z()};
  table.apply(next, kT0 + 2, left);
  const DrErrorStats& error = table.entities()[0].error;
  EXPECT_EQ(error.samples, 1u);
  EXPECT_NEAR(error.max_position_m, 3.0, 1e-3);
  EXPECT_NEAR(error.rms_position_m(), 3.0, 1e-3);
}

}  // namespace
}  // namespace disnode::dis
