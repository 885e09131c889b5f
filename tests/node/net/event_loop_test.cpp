// Tests of node/net/event_loop.hpp on loopback only (interface 127.0.0.1, TTL 0, this process's
// own groups and ports): the stop signals arrive on the loop, and listen() ends at its duration
// or at a stop with every datagram read and a tick each whole second, one for a hold-up. The
// signals are raised in this process: were they not taken on the loop, it would end.

#include "node/net/event_loop.hpp"

#include <signal.h>

#include <gtest/gtest.h>

#include <boost/asio/steady_timer.hpp>
#include <thread>
#include <vector>

#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

namespace asio = boost::asio;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using testing::own_group;
using testing::own_port;

constexpr double kTickLateS = 0.25;  // how late a tick or a stop may come on a busy machine
constexpr double kSumTolS = 1e-9;    // listened seconds vs the duration: clock arithmetic only

TransportSettings own_multicast(int k) {
  TransportSettings settings;
  settings.group = own_group(k);
  settings.port = own_port(k);
  return settings;
}

// Datagram k (below 256): one byte holding k.
std::vector<std::byte> numbered_datagram(std::uint32_t k) {
  return {static_cast<std::byte>(k)};
}

std::uint32_t number_of(const Datagram& datagram) {
  return std::to_integer<std::uint32_t>(datagram.bytes.front());
}

double seconds_from(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(StopSignals, SigintAndSigtermStopTheLoopAndAreKept) {
  for (const int signal : {SIGINT, SIGTERM}) {
    asio::io_context io;
    const StopSignals signals(io);
    EXPECT_EQ(signals.signal(), 0);

    // a timer far ahead would hold the loop; the signal, raised 50 ms in, ends it
    asio::steady_timer far(io, 30s);
    far.async_wait([](const boost::system::error_code&) {});
    asio::steady_timer soon(io, 50ms);
    soon.async_wait([signal](const boost::system::error_code&) { ::raise(signal); });
    const Clock::time_point start = Clock::now();
    io.run();
    EXPECT_EQ(signals.signal(), signal);
    EXPECT_LT(seconds_from(start), 0.05 + kTickLateS);
  }
}

TEST(Listen, EndsAtItsDurationWithEveryDatagramAndATickEachSecond) {
  asio::io_context io;
  Transport listener(io, own_multicast(20));
  Transport sender(own_multicast(20));

  // three datagrams waiting before the loop runs, two sent half a second in
  for (std::uint32_t k = 0; k < 3; ++k) ASSERT_FALSE(sender.send(numbered_datagram(k)));
  asio::steady_timer later(io, 500ms);
  later.async_wait([&](const boost::system::error_code&) {
    for (std::uint32_t k = 3; k < 5; ++k) ASSERT_FALSE(sender.send(numbered_datagram(k)));
  });

  std::vector<std::uint32_t> received;
  std::vector<double> ticks_s;
  const Clock::time_point start = Clock::now();
  const double listened_s = listen(
      io, listener, 1.5, [&](const Datagram& d) { received.push_back(number_of(d)); },
      [&](double interval_s) { ticks_s.push_back(interval_s); });
  const double elapsed_s = seconds_from(start);

  EXPECT_EQ(received, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  ASSERT_EQ(ticks_s.size(), 1u);
  EXPECT_GE(ticks_s[0], 1.0);
  EXPECT_LT(ticks_s[0], 1.0 + kTickLateS);
  EXPECT_NEAR(listened_s, 1.5, kSumTolS);
  EXPECT_GE(elapsed_s, 1.5);
  EXPECT_LT(elapsed_s, 1.5 + kTickLateS);
}

TEST(Listen, AStopSignalEndsItAndWhatWasQueuedIsStillRead) {
  constexpr std::uint32_t kCount = 200;
  asio::io_context io;
  Transport listener(io, own_multicast(21));
  Transport sender(own_multicast(21));
  const StopSignals signals(io);

  // the burst and the signal in one handler: the stop may come before the socket's turn
  asio::steady_timer soon(io, 200ms);
  soon.async_wait([&](const boost::system::error_code&) {
    for (std::uint32_t k = 0; k < kCount; ++k) ASSERT_FALSE(sender.send(numbered_datagram(k)));
    ::raise(SIGINT);
  });

  std::vector<std::uint32_t> received;
  int ticks = 0;
  const double listened_s = listen(
      io, listener, std::nullopt, [&](const Datagram& d) { received.push_back(number_of(d)); },
      [&](double) { ++ticks; });

  EXPECT_EQ(signals.signal(), SIGINT);
  ASSERT_EQ(received.size(), kCount);
  for (std::uint32_t k = 0; k < kCount; ++k) EXPECT_EQ(received[k], k);
  EXPECT_EQ(ticks, 0);
  EXPECT_GE(listened_s, 0.2);
  EXPECT_LT(listened_s, 0.2 + kTickLateS);
}

TEST(Listen, AHoldUpGetsOneTickForTheWholeGap) {
  constexpr double kHoldS = 1.3;
  asio::io_context io;
  Transport listener(io, own_multicast(22));
  Transport sender(own_multicast(22));
  ASSERT_FALSE(sender.send(numbered_datagram(0)));

  // the first datagram holds the loop for 1.3 s: the tick due at 1 s comes at 1.3 s for the
  // whole gap, the next at 2 s as due, for the 0.7 s since
  std::vector<double> ticks_s;
  listen(
      io, listener, 2.5,
      [&](const Datagram&) { std::this_thread::sleep_for(std::chrono::duration<double>(kHoldS)); },
      [&](double interval_s) { ticks_s.push_back(interval_s); });

  ASSERT_EQ(ticks_s.size(), 2u);
  EXPECT_GE(ticks_s[0], kHoldS);
  EXPECT_LT(ticks_s[0], kHoldS + kTickLateS);
  EXPECT_NEAR(ticks_s[0] + ticks_s[1], 2.0, kTickLateS);
}

TEST(SteadyDuration, ConvertsSecondsAndCapsWhatTheClockCannotHold) {
  EXPECT_EQ(steady_duration(1.5), std::chrono::milliseconds(1500));
  EXPECT_EQ(steady_duration(-0.25), -std::chrono::milliseconds(250));
  const auto century = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(100 * 365.25 * 86400));
  EXPECT_EQ(steady_duration(1e30), century);
  EXPECT_EQ(steady_duration(-1e30), -century);
}

}  // namespace
}  // namespace disnode::node
