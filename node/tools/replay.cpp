#include "node/tools/replay.hpp"

#include <cassert>
#include <cinttypes>
#include <cstdio>

#include "config/text.hpp"
#include "node/net/pcap.hpp"
#include "node/net/stop_signal.hpp"
#include "node/net/transport.hpp"

namespace disnode::node {

namespace {

// Receive buffer of the sending socket, bytes: the kernel's minimum, so the copies of our own
// datagrams that loopback multicast hands back are dropped at once instead of piling up.
constexpr std::size_t kSenderReceiveBufferBytes = 1;

}  // namespace

int replay(const ReplayOptions& options) {
  assert(options.speed > 0);
  PcapReader reader(options.input);
  TransportSettings settings = options.network;
  settings.receive_buffer_bytes = kSenderReceiveBufferBytes;
  Transport transport(settings);
  install_stop_handlers();

  // record k goes out at start + (t_k - t_0) / speed on the monotonic clock
  PcapRecord record;
  double first_record_s = 0;
  double start_s = 0;
  std::uint64_t records = 0;
  std::error_code last_error;
  while (stop_signal() == 0 && reader.next(record)) {
    if (records == 0) {
      first_record_s = record.time_s;
      start_s = monotonic_now_s();
    }
    ++records;
    sleep_until_monotonic(start_s + (record.time_s - first_record_s) / options.speed);
    if (stop_signal() != 0) break;
    if (const std::error_code ec = transport.send(record.payload)) last_error = ec;
  }

  const TransportCounters& c = transport.counters();
  const double played_s = records == 0 ? 0.0 : monotonic_now_s() - start_s;
  std::printf("replay: sent %s (%s) from %s to %s:%d in %.2f s; %s skipped (not UDP/IPv4), %s\n",
              config::counted(c.datagrams_sent, "datagram", "datagrams").c_str(),
              config::counted(c.bytes_sent, "byte", "bytes").c_str(), options.input.c_str(),
              settings.group.c_str(), settings.port, played_s,
              config::counted(reader.skipped(), "record", "records").c_str(),
              config::counted(c.send_errors, "send error", "send errors").c_str());
  if (last_error) {
    std::fprintf(stderr, "replay: last send error: %s\n", last_error.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace disnode::node
