#include "node/tools/replay.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cassert>
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "config/text.hpp"
#include "node/net/event_loop.hpp"
#include "node/net/pcap.hpp"
#include "node/net/transport.hpp"

namespace disnode::node {

namespace {

namespace asio = boost::asio;
using Clock = asio::steady_timer::clock_type;  // CLOCK_MONOTONIC

// Receive buffer of the sending socket, bytes: the kernel's minimum, so the copies of our own
// datagrams that loopback multicast hands back are dropped at once instead of piling up.
constexpr std::size_t kSenderReceiveBufferBytes = 1;

// The playing of one file on the event loop: record k goes out at start + (t_k - t_0) / speed on
// the monotonic clock, start being when the first record was read.
class Player {
 public:
  Player(asio::io_context& io, PcapReader& reader, Transport& transport, double speed)
      : io_(io), reader_(reader), transport_(transport), timer_(io), speed_(speed) {}

  // reads the next record and sets the timer for it; at the end of the file, stops the loop
  void next() {
    if (!reader_.next(record_)) {
      io_.stop();
      return;
    }
    if (records_ == 0) {
      first_record_s_ = record_.time_s;
      start_ = Clock::now();
    }
    ++records_;
    timer_.expires_at(start_ + steady_duration((record_.time_s - first_record_s_) / speed_));
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (ec) return;
      if (const std::error_code send_ec = transport_.send(record_.payload)) last_error_ = send_ec;
      next();
    });
  }

  // the seconds from the first record read until now (0 before it)
  double played_s() const {
    return records_ == 0 ? 0.0 : std::chrono::duration<double>(Clock::now() - start_).count();
  }

  // the last error a send returned
  const std::error_code& last_error() const { return last_error_; }

 private:
  asio::io_context& io_;
  PcapReader& reader_;
  Transport& transport_;
  asio::steady_timer timer_;
  double speed_;
  PcapRecord record_;
  double first_record_s_ = 0;
  Clock::time_point start_;
  std::uint64_t records_ = 0;
  std::error_code last_error_;
};

}  // namespace

int replay(const ReplayOptions& options) {
  assert(options.speed > 0);
  PcapReader reader(options.input);
  TransportSettings settings = options.network;
  settings.receive_buffer_bytes = kSenderReceiveBufferBytes;
  asio::io_context io;
  Transport transport(io, settings);
  const StopSignals signals(io);

  // until the end of the file or a signal
  Player player(io, reader, transport, options.speed);
  player.next();
  io.run();

  const TransportCounters& c = transport.counters();
  std::printf("replay: sent %s (%s) from %s to %s:%d in %.2f s; %s skipped (not UDP/IPv4), %s\n",
              config::counted(c.datagrams_sent, "datagram", "datagrams").c_str(),
              config::counted(c.bytes_sent, "byte", "bytes").c_str(), options.input.c_str(),
              settings.group.c_str(), settings.port, player.played_s(),
              config::counted(reader.skipped(), "record", "records").c_str(),
              config::counted(c.send_errors, "send error", "send errors").c_str());
  if (player.last_error()) {
    std::fprintf(stderr, "replay: last send error: %s\n", player.last_error().message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace disnode::node
