#pragma once
// The event loop of the commands that run until their work is done or they are told to stop
// (inspect, record, replay): one Boost.Asio io_context, as `disnode run` has (node/cli/run.cpp),
// on which SIGINT and SIGTERM arrive as events (StopSignals), a steady_timer keeps time and the
// transport's socket is awaited (listen).

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>

#include "node/net/transport.hpp"

namespace disnode::node {

// Most datagrams read per turn of the loop, so that ticks keep time during a flood.
inline constexpr std::size_t kListenBatch = 4096;

// Most datagrams read after the stop: more than a full socket buffer holds (8 MiB at Linux's
// >= 768 bytes of bookkeeping per datagram), so nothing the kernel queued is left behind.
inline constexpr std::size_t kListenFinalDrain = 100'000;

// SIGINT and SIGTERM on an event loop (asio::signal_set): while this lives they no longer end the
// process but stop the loop (io_context::stop), and the signal is kept.
class StopSignals {
 public:
  explicit StopSignals(boost::asio::io_context& io);

  // The signal that stopped the loop, or 0 while none has come.
  int signal() const { return signal_; }

 private:
  boost::asio::signal_set signals_;
  int signal_ = 0;
};

// A span of seconds as a duration of the loop's clock (CLOCK_MONOTONIC), capped at 100 years so
// that no time the clock can reach overflows.
std::chrono::steady_clock::duration steady_duration(double seconds);

// Runs io, the event loop `transport` was opened on: on_datagram(datagram) for every datagram as
// it comes (at most kListenBatch a turn) and on_second(interval_s) when each whole second since
// the start has passed (interval_s is the time since the previous call, 1 s unless the process
// was held up; after a hold-up, one call for the whole gap), until duration_s has passed (never
// without one) or something stops io (a StopSignals on it); then reads what is still waiting and
// updates the drop count. Returns the seconds listened.
double listen(boost::asio::io_context& io, Transport& transport, std::optional<double> duration_s,
              const std::function<void(const Datagram&)>& on_datagram,
              const std::function<void(double interval_s)>& on_second);

}  // namespace disnode::node
