// Tests of node/net/unix_clock.hpp against fixed points of the UNIX clock and against time(2).

#include "node/net/unix_clock.hpp"

#include <gtest/gtest.h>

#include <ctime>

namespace disnode::node {
namespace {

using std::chrono::system_clock;

TEST(UnixClock, CountsSecondsSince1970) {
  EXPECT_EQ(unix_s(system_clock::time_point{}), 0.0);
  EXPECT_EQ(unix_s(system_clock::time_point{std::chrono::milliseconds(1500)}), 1.5);
  EXPECT_EQ(unix_s(system_clock::from_time_t(1'700'000'000)), 1.7e9);
}

TEST(UnixClock, NowIsTheTimeOfTheSystem) {
  const auto before = static_cast<double>(std::time(nullptr));
  const double now_s = unix_now_s();
  const auto after = static_cast<double>(std::time(nullptr));
  // time(2) truncates to the second
  EXPECT_GE(now_s, before);
  EXPECT_LT(now_s, after + 1.0);
}

}  // namespace
}  // namespace disnode::node
