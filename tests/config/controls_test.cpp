#include "config/controls.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <string>
#include <vector>

#include "test_files.hpp"

namespace disnode::config {
namespace {

using testing::expect_error;
using testing::parse_error_of;

constexpr dyn::Controls kTrim{.elevator = -0.2, .aileron = 0.01, .rudder = -0.03, .throttle = 0.6};

void expect_controls(const dyn::Controls& actual, const dyn::Controls& expected) {
  EXPECT_EQ(actual.elevator, expected.elevator);
  EXPECT_EQ(actual.aileron, expected.aileron);
  EXPECT_EQ(actual.rudder, expected.rudder);
  EXPECT_EQ(actual.throttle, expected.throttle);
}

constexpr std::string_view kSchedule =
    "t,elevator,aileron,rudder,throttle\n"
    "1.0,0.1,0.2,0.3,0.4\n"
    "2.0,-0.5,,,\n"
    "# a comment between rows\n"
    "\n"
    "3.5,trim,-1,,1\n"
    "4.0,,trim,trim,trim\n";

TEST(ControlsTest, AFireColumnFiresOnceAtItsRowsTime) {
  const ControlSchedule schedule = parse_controls(
      "t,elevator,aileron,rudder,throttle,fire\n"
      "0,,,,,\n"
      "1.5,0.1,,,,gun\n"
      "2.0,,,,,\n"
      "3.0,,,,,missile\n",
      "c.csv");
  ASSERT_EQ(schedule.steps().size(), 4u);
  const auto fired = [&](double after_s, double upto_s) {
    std::vector<Weapon> weapons;
    schedule.fires_between(after_s, upto_s, [&](Weapon w) { weapons.push_back(w); });
    return weapons;
  };
  // each once, at its row's time: the interval is open below and closed above
  EXPECT_EQ(fired(-1, 1.4), std::vector<Weapon>{});
  EXPECT_EQ(fired(1.4, 1.5), std::vector<Weapon>{Weapon::gun});
  EXPECT_EQ(fired(1.5, 2.9), std::vector<Weapon>{});
  EXPECT_EQ(fired(-1, 10), (std::vector<Weapon>{Weapon::gun, Weapon::missile}));
  // a row that fires still sets its controls; an empty fire cell fires nothing
  ControlSchedule copy = schedule;
  EXPECT_EQ(copy.at(1.6, kTrim).elevator, 0.1);
  EXPECT_FALSE(schedule.steps()[2].fire.has_value());
}

TEST(ControlsTest, RowsHoldUntilTheNext) {
  ControlSchedule schedule = parse_controls(kSchedule, "c.csv");
  ASSERT_EQ(schedule.steps().size(), 4u);

  // before the first row: trim
  expect_controls(schedule.at(0.0, kTrim), kTrim);
  expect_controls(schedule.at(0.999, kTrim), kTrim);

  // a row holds from its own time on
  expect_controls(schedule.at(1.0, kTrim), {0.1, 0.2, 0.3, 0.4});
  expect_controls(schedule.at(1.7, kTrim), {0.1, 0.2, 0.3, 0.4});

  // empty cells keep the previous row's values
  expect_controls(schedule.at(2.0, kTrim), {-0.5, 0.2, 0.3, 0.4});

  // "trim" goes back to the trim value; the last row holds for ever
  expect_controls(schedule.at(3.5, kTrim), {kTrim.elevator, -1.0, 0.3, 1.0});
  expect_controls(schedule.at(1e6, kTrim), kTrim);
}

TEST(ControlsTest, EmptyCellsBeforeAnyValueAreTrim) {
  ControlSchedule schedule = parse_controls(
      "t,elevator,aileron,rudder,throttle\n"
      "2.0,0.25,,,\n",
      "c.csv");
  expect_controls(schedule.at(2.5, kTrim), {0.25, kTrim.aileron, kTrim.rudder, kTrim.throttle});
  // the trim given at the call is used, not one remembered from earlier calls
  const dyn::Controls other{.elevator = 0, .aileron = 0.5, .rudder = 0.5, .throttle = 0.5};
  expect_controls(schedule.at(2.5, other), {0.25, 0.5, 0.5, 0.5});
}

// the controls at t, worked out from the text's rows directly (a second code path)
dyn::Controls oracle(const std::vector<std::array<std::string, 5>>& rows, double t,
                     const dyn::Controls& trim) {
  std::array<double, 4> value = {trim.elevator, trim.aileron, trim.rudder, trim.throttle};
  const std::array<double, 4> trims = value;
  for (const auto& row : rows) {
    if (std::stod(row[0]) > t) break;
    for (std::size_t i = 0; i < 4; ++i) {
      if (row[i + 1] == "trim")
        value[i] = trims[i];
      else if (!row[i + 1].empty())
        value[i] = std::stod(row[i + 1]);
    }
  }
  return {value[0], value[1], value[2], value[3]};
}

TEST(ControlsTest, CursorAgreesWithDirectEvaluationForwardAndBack) {
  // a seeded random schedule
  std::mt19937 random(7);
  std::uniform_real_distribution<double> stick(-1, 1), unit(0, 1);
  std::vector<std::array<std::string, 5>> rows;
  std::string text = "t,elevator,aileron,rudder,throttle\n";
  double t = 0.5;
  for (int i = 0; i < 200; ++i) {
    std::array<std::string, 5> row;
    row[0] = std::to_string(t);
    for (std::size_t c = 1; c < 5; ++c) {
      const double pick = unit(random);
      row[c] = pick < 0.3   ? ""
               : pick < 0.4 ? "trim"
                            : std::to_string(c == 4 ? unit(random) : stick(random));
    }
    text += row[0] + "," + row[1] + "," + row[2] + "," + row[3] + "," + row[4] + "\n";
    rows.push_back(row);
    t += 0.05 + unit(random);
  }
  ControlSchedule schedule = parse_controls(text, "random.csv");

  // forward in frame steps, then random jumps both ways
  for (double now = 0; now < t + 2; now += 1.0 / 60) {
    expect_controls(schedule.at(now, kTrim), oracle(rows, now, kTrim));
  }
  std::uniform_real_distribution<double> anytime(-1, t + 1);
  for (int i = 0; i < 500; ++i) {
    const double now = anytime(random);
    expect_controls(schedule.at(now, kTrim), oracle(rows, now, kTrim));
  }
}

TEST(ControlsTest, CrLfAndSpacesAroundCells) {
  ControlSchedule schedule =
      parse_controls("t, elevator ,aileron,rudder,throttle\r\n 0 , 0.5 , , , 0.25 \r\n", "c.csv");
  expect_controls(schedule.at(0, kTrim), {0.5, kTrim.aileron, kTrim.rudder, 0.25});
}

class ControlsFileTest : public testing::TempDirTest {};

TEST_F(ControlsFileTest, LoadsFromDiskAndNamesMissingFiles) {
  const auto path = write("m.csv", kSchedule);
  EXPECT_EQ(load_controls(path).steps().size(), 4u);
  expect_error(parse_error_of([&] { load_controls(dir_ / "none.csv"); }), dir_ / "none.csv", 0,
               {"cannot open"});
}

// a bad schedule and the error it must give
struct BadSchedule {
  const char* text;
  int line;
  const char* expected;
};

class ControlsErrorTest : public ::testing::TestWithParam<BadSchedule> {};

TEST_P(ControlsErrorTest, NamesFileLineAndExpectation) {
  const BadSchedule& bad = GetParam();
  expect_error(parse_error_of([&] { parse_controls(bad.text, "bad.csv"); }), "bad.csv", bad.line,
               {bad.expected});
}

constexpr const char* kHeader = "t,elevator,aileron,rudder,throttle\n";

INSTANTIATE_TEST_SUITE_P(
    Schedules, ControlsErrorTest,
    ::testing::Values(
        BadSchedule{"", 0, "expected the header line t,elevator,aileron,rudder,throttle"},
        BadSchedule{"time,elevator,aileron,rudder,throttle\n1,0,0,0,0\n", 1,
                    "header: expected t,elevator,aileron,rudder,throttle (and ,fire or not), got "
                    "'time,elevator,aileron,rudder,throttle'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle,shoot\n1,0,0,0,0,gun\n", 1,
                    "header: expected"},
        BadSchedule{"t,elevator,aileron,rudder,throttle,fire\n1,0,0,0,0\n", 2,
                    "row: expected 6 comma-separated cells, got 5"},
        BadSchedule{"t,elevator,aileron,rudder,throttle,fire\n1,0,0,0,0,bomb\n", 2,
                    "fire: expected gun, missile or nothing, got 'bomb'"},
        BadSchedule{"t,elevator,aileron,throttle,rudder\n", 1, "header: expected"},
        BadSchedule{kHeader, 1, "expected at least one row"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n# c\n1,0,0,0\n", 3,
                    "row: expected 5 comma-separated cells, got 4"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n1,0,0,0,0,0\n", 2, "got 6"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\nsoon,0,0,0,0\n", 2,
                    "t: expected a number >= 0, got 'soon'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n,0,0,0,0\n", 2,
                    "t: expected a number >= 0"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n-1,0,0,0,0\n", 2, "got '-1'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n1,0,0,0,0\n1,0,0,0,0\n", 3,
                    "t: expected a time > 1 (times strictly increase), got '1'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n2,0,0,0,0\n\n1,0,0,0,0\n", 4,
                    "times strictly increase"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n0,1.5,0,0,0\n", 2,
                    "elevator: expected a number in [-1, 1] or \"trim\", got '1.5'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n0,0,-1.01,0,0\n", 2, "aileron: expected"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n0,0,0,nan,0\n", 2,
                    "rudder: expected a number in [-1, 1] or \"trim\", got 'nan'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n0,0,0,0,-0.1\n", 2,
                    "throttle: expected a number in [0, 1] or \"trim\", got '-0.1'"},
        BadSchedule{"t,elevator,aileron,rudder,throttle\n0,0,0,0,full\n", 2, "got 'full'"}));

}  // namespace
}  // namespace disnode::config
