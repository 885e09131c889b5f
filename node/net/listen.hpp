#pragma once
// The receive loop of the commands that listen to an exercise (inspect, record): every datagram
// as it comes and a tick each second, until a duration ends or SIGINT/SIGTERM asks to stop.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

#include "node/net/stop_signal.hpp"
#include "node/net/transport.hpp"

namespace disnode::node {

// Most datagrams read between two looks at the clock, so ticks keep time during a flood.
inline constexpr std::size_t kListenBatch = 4096;

// Most datagrams read after the stop: more than a full socket buffer holds (8 MiB at Linux's
// >= 768 bytes of bookkeeping per datagram), so nothing the kernel queued is left behind.
inline constexpr std::size_t kListenFinalDrain = 100'000;

// Longest single wait, s: a stop signal that lands just before a wait is seen this late at most.
inline constexpr double kListenMaxWaitS = 0.1;

// Calls on_datagram(const Datagram&) for every datagram the transport receives and
// on_second(interval_s) when each whole second since the start has passed (interval_s is the
// time since the previous call, 1 s unless the process was held up), until duration_s has passed
// (never without one) or a stop signal came; then reads what is still waiting and updates the
// drop count. Call install_stop_handlers() first. Returns the seconds listened.
template <typename OnDatagram, typename OnSecond>
double listen(Transport& transport, std::optional<double> duration_s, OnDatagram&& on_datagram,
              OnSecond&& on_second) {
  const double start_s = monotonic_now_s();
  const double end_s = duration_s ? start_s + *duration_s : std::numeric_limits<double>::infinity();
  double last_tick_s = start_s;
  double next_tick_s = start_s + 1.0;
  double now_s = start_s;
  while (stop_signal() == 0) {
    now_s = monotonic_now_s();

    // a tick per whole second; after a hold-up, one tick for the whole gap
    if (now_s >= next_tick_s) {
      on_second(now_s - last_tick_s);
      last_tick_s = now_s;
      next_tick_s = start_s + std::floor(now_s - start_s) + 1.0;
    }
    if (now_s >= end_s) break;

    // wait for datagrams until the next tick, the end or kListenMaxWaitS, whichever is first
    const double wait_s = std::min({next_tick_s, end_s, now_s + kListenMaxWaitS}) - now_s;
    const auto wait =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait_s));
    if (transport.wait_readable(wait)) transport.receive_all(on_datagram, kListenBatch);
  }

  // what the kernel already queued belongs to the capture too
  transport.receive_all(on_datagram, kListenFinalDrain);
  transport.update_drop_count();
  return std::min(monotonic_now_s(), end_s) - start_s;
}

}  // namespace disnode::node
