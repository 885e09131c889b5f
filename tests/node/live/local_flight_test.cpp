// LocalFlight::next_frame, the step every frame loop takes: the aircraft move on with the
// controls of the frame before, then take the schedule's controls at the new frame's time.

#include "node/live/local_flight.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "config/controls.hpp"
#include "config/exercise.hpp"

namespace disnode::node {
namespace {

// the controls CSV read by hand: the last row at or before t, its empty cells the trim's
dyn::Controls scheduled_at(const config::ControlSchedule& schedule, double t_s,
                           const dyn::Controls& trim) {
  dyn::Controls c = trim;
  for (const config::ControlSchedule::Step& step : schedule.steps()) {
    if (step.t_s > t_s) break;
    const double row[4] = {step.controls.elevator, step.controls.aileron, step.controls.rudder,
                           step.controls.throttle};
    const double before[4] = {trim.elevator, trim.aileron, trim.rudder, trim.throttle};
    double* out[4] = {&c.elevator, &c.aileron, &c.rudder, &c.throttle};
    for (int i = 0; i < 4; ++i) *out[i] = (step.from_before >> i) & 1 ? before[i] : row[i];
  }
  return c;
}

bool same_bits(const dyn::Snapshot& a, const dyn::Snapshot& b) {
  return std::memcmp(a.position_ned_m.data(), b.position_ned_m.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.velocity_body_mps.data(), b.velocity_body_mps.data(), 3 * sizeof(double)) ==
             0 &&
         std::memcmp(a.attitude.data(), b.attitude.data(), 4 * sizeof(double)) == 0 &&
         a.elevator_rad == b.elevator_rad && a.throttle == b.throttle;
}

TEST(LocalFlightNextFrame, StepsWithTheLastControlsThenTakesTheScheduleAtTheNewTime) {
  const config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  const config::ControlSchedule schedule =
      config::load_controls(exercise.aircraft.at(0).controls_path);
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  LocalFlight by_hand(exercise, dyn::OrientationMethod::quaternion);
  const dyn::Controls trim = flight.trim_controls(0);

  const double dt_s = 1.0 / 60;
  flight.apply_controls(0.0);
  by_hand.fleet().set_controls(0, scheduled_at(schedule, 0.0, trim));
  int changes = 0;
  for (int k = 1; k <= 900; ++k) {  // 15 s: through maneuver.csv's first pulses
    const double t_s = k * dt_s;
    const double before_s = flight.fleet().time_s();
    flight.next_frame(dt_s, t_s);
    EXPECT_EQ(flight.fleet().time_s(), before_s + dt_s);

    by_hand.fleet().advance(dt_s);
    const dyn::Controls expected = scheduled_at(schedule, t_s, trim);
    if (expected.elevator != by_hand.fleet().controls(0).elevator) ++changes;
    by_hand.fleet().set_controls(0, expected);

    const dyn::Controls flown = flight.fleet().controls(0);
    ASSERT_EQ(flown.elevator, expected.elevator) << "t = " << t_s;
    ASSERT_EQ(flown.aileron, expected.aileron) << "t = " << t_s;
    ASSERT_EQ(flown.rudder, expected.rudder) << "t = " << t_s;
    ASSERT_EQ(flown.throttle, expected.throttle) << "t = " << t_s;
    ASSERT_TRUE(same_bits(flight.fleet().snapshot(0), by_hand.fleet().snapshot(0)))
        << "t = " << t_s;
  }
  EXPECT_GT(changes, 0) << "the schedule should move the elevator within 15 s";
}

}  // namespace
}  // namespace disnode::node
