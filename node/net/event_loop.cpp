#include "node/net/event_loop.hpp"

#include <signal.h>

#include <algorithm>
#include <boost/asio/steady_timer.hpp>
#include <cmath>

namespace disnode::node {

namespace {

namespace asio = boost::asio;
using Clock = asio::steady_timer::clock_type;  // CLOCK_MONOTONIC

// The longest span steady_duration() gives, s: 100 years, far inside the clock's 292.
constexpr double kMaxSteadySpanS = 100 * 365.25 * 86400;

// The listening of one listen() call: a timer for the ticks and the end, the socket's readiness.
class Listening {
 public:
  Listening(asio::io_context& io, Transport& transport, std::optional<double> duration_s,
            const std::function<void(const Datagram&)>& on_datagram,
            const std::function<void(double)>& on_second)
      : io_(io),
        transport_(transport),
        on_datagram_(on_datagram),
        on_second_(on_second),
        timer_(io),
        start_(Clock::now()),
        end_(duration_s ? std::optional(start_ + steady_duration(*duration_s)) : std::nullopt),
        last_tick_(start_),
        next_tick_(start_ + std::chrono::seconds(1)) {}

  // the first wakeups: the next tick (or the end) and the first datagram
  void start() {
    schedule();
    await_datagrams();
  }

  // the seconds listened until now, or until the end if that has passed
  double listened_s() const {
    const Clock::time_point now = Clock::now();
    return std::chrono::duration<double>((end_ ? std::min(now, *end_) : now) - start_).count();
  }

 private:
  // the timer at the next tick or the end, whichever is first
  void schedule() {
    timer_.expires_at(end_ ? std::min(next_tick_, *end_) : next_tick_);
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) on_timer();
    });
  }

  // a tick per whole second; after a hold-up, one tick for the whole gap; at the end, the stop
  void on_timer() {
    const Clock::time_point now = Clock::now();
    if (now >= next_tick_) {
      on_second_(std::chrono::duration<double>(now - last_tick_).count());
      last_tick_ = now;
      next_tick_ =
          start_ + std::chrono::floor<std::chrono::seconds>(now - start_) + std::chrono::seconds(1);
    }
    if (end_ && now >= *end_) {
      io_.stop();
      return;
    }
    schedule();
  }

  // datagrams as they come, a batch a turn, so that the timer has its turns in a flood
  void await_datagrams() {
    transport_.async_wait_readable([this](const boost::system::error_code& ec) {
      if (ec) return;
      transport_.receive_all(on_datagram_, kListenBatch);
      await_datagrams();
    });
  }

  asio::io_context& io_;
  Transport& transport_;
  const std::function<void(const Datagram&)>& on_datagram_;
  const std::function<void(double)>& on_second_;
  asio::steady_timer timer_;
  Clock::time_point start_;
  std::optional<Clock::time_point> end_;
  Clock::time_point last_tick_, next_tick_;
};

}  // namespace

StopSignals::StopSignals(asio::io_context& io) : signals_(io, SIGINT, SIGTERM) {
  signals_.async_wait([this, &io](const boost::system::error_code& ec, int signal) {
    if (ec) return;
    signal_ = signal;
    io.stop();
  });
}

std::chrono::steady_clock::duration steady_duration(double seconds) {
  return std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::clamp(seconds, -kMaxSteadySpanS, kMaxSteadySpanS)));
}

double listen(asio::io_context& io, Transport& transport, std::optional<double> duration_s,
              const std::function<void(const Datagram&)>& on_datagram,
              const std::function<void(double interval_s)>& on_second) {
  Listening listening(io, transport, duration_s, on_datagram, on_second);
  listening.start();
  io.run();
  transport.cancel();

  // what the kernel already queued belongs to the capture too
  transport.receive_all(on_datagram, kListenFinalDrain);
  transport.update_drop_count();
  return listening.listened_s();
}

}  // namespace disnode::node
