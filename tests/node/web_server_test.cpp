// Tests of the web seat's pieces that need no browser (node/web_server.hpp, the live controls of
// node/local_flight.hpp); tests/integration/web_test.py and web_browser_test.py serve it.

#include "node/web_server.hpp"

#include <gtest/gtest.h>

#include "config/exercise.hpp"
#include "node/local_flight.hpp"
#include "node/usage_error.hpp"

namespace disnode::node {
namespace {

WebOptions parsed(const std::string& text) {
  WebOptions o;
  parse_web_address(text, o);
  return o;
}

TEST(WebAddress, PortAloneIsLoopback) {
  const WebOptions o = parsed("8080");
  EXPECT_EQ(o.address, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  const WebOptions any = parsed("0.0.0.0:1");
  EXPECT_EQ(any.address, "0.0.0.0");
  EXPECT_EQ(any.port, 1);
}

TEST(WebAddress, RefusesWhatIsNoAddressAndPort) {
  for (const char* bad : {"", ":", "0", "65536", "127.0.0.1:", "127.0.0.1:0", "x:80", "80x",
                          "1.2.3:80", "256.1.1.1:80", "::1:80", "127.0.0.1:-5"}) {
    EXPECT_THROW(parsed(bad), UsageError) << bad;
  }
}

TEST(WebAccess, BeyondLoopbackOnlyWithAToken) {
  WebOptions o = parsed("0.0.0.0:8080");
  EXPECT_THROW(check_web_access(o), UsageError);
  o.token = "";
  EXPECT_THROW(check_web_access(o), UsageError);
  o.token = "secret";
  EXPECT_NO_THROW(check_web_access(o));
  EXPECT_NO_THROW(check_web_access(parsed("8080")));
}

TEST(LiveControls, ReplaceTheScheduleUntilClearedThenTheScheduleIsBack) {
  const config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  LocalFlight scheduled(exercise, dyn::OrientationMethod::quaternion);
  const double t_s = 6.0;  // inside maneuver.csv's first pulse: the schedule is not the trim
  scheduled.apply_controls(t_s);
  const dyn::Controls schedule = scheduled.fleet().controls(0);
  ASSERT_NE(schedule.elevator, flight.trim_controls(0).elevator);

  const dyn::Controls live{.elevator = -0.4, .aileron = 0.25, .rudder = -0.1, .throttle = 0.9};
  flight.set_live_controls(0, live);
  flight.apply_controls(t_s);
  const dyn::Controls flown = flight.fleet().controls(0);
  EXPECT_EQ(flown.elevator, live.elevator);
  EXPECT_EQ(flown.aileron, live.aileron);
  EXPECT_EQ(flown.rudder, live.rudder);
  EXPECT_EQ(flown.throttle, live.throttle);

  flight.set_live_controls(0, std::nullopt);
  flight.apply_controls(t_s);
  EXPECT_EQ(flight.fleet().controls(0).elevator, schedule.elevator);
  EXPECT_EQ(flight.fleet().controls(0).throttle, schedule.throttle);
}

TEST(LiveControls, WithoutAScheduleTheAircraftHoldsItsTrimAgain) {
  config::Exercise exercise =
      config::load_exercise(DISNODE_SOURCE_DIR "/config/exercises/a4_solo.toml");
  exercise.aircraft[0].controls_path.clear();
  LocalFlight flight(exercise, dyn::OrientationMethod::quaternion);
  flight.set_live_controls(
      0, dyn::Controls{.elevator = 0.5, .aileron = 0, .rudder = 0, .throttle = 0.1});
  flight.apply_controls(1.0);
  EXPECT_EQ(flight.fleet().controls(0).elevator, 0.5);
  flight.set_live_controls(0, std::nullopt);
  flight.apply_controls(2.0);
  EXPECT_EQ(flight.fleet().controls(0).elevator, flight.trim_controls(0).elevator);
  EXPECT_EQ(flight.fleet().controls(0).throttle, flight.trim_controls(0).throttle);
}

}  // namespace
}  // namespace disnode::node
