#include "node/tools/record.hpp"

#include <boost/asio/ip/address_v4.hpp>
#include <chrono>
#include <cinttypes>
#include <cstdio>

#include "config/text.hpp"
#include "node/net/listen.hpp"
#include "node/net/pcap.hpp"
#include "node/net/stop_signal.hpp"
#include "node/net/transport.hpp"

namespace disnode::node {

namespace {

Ipv4Endpoint endpoint_of(const boost::asio::ip::address_v4& address, std::uint16_t port) {
  const auto bytes = address.to_bytes();
  return {{bytes[0], bytes[1], bytes[2], bytes[3]}, port};
}

}  // namespace

int record(const RecordOptions& options) {
  // the socket first: bad network settings leave no empty file behind
  Transport transport(options.network);
  PcapWriter writer(options.out);
  const Ipv4Endpoint destination =
      endpoint_of(boost::asio::ip::make_address_v4(options.network.group),
                  static_cast<std::uint16_t>(options.network.port));
  install_stop_handlers();
  std::fprintf(stderr, "record: capturing %s into %s\n", to_string(destination).c_str(),
               options.out.c_str());

  // each datagram as the kernel stamped it; the file is flushed each second
  std::uint64_t bytes = 0;
  const double listened_s = listen(
      transport, options.duration_s,
      [&](const Datagram& d) {
        const double unix_s =
            std::chrono::duration<double>(d.received_at.time_since_epoch()).count();
        writer.write(unix_s, endpoint_of(d.source.address().to_v4(), d.source.port()), destination,
                     d.bytes);
        bytes += d.bytes.size();
      },
      [&](double) { writer.flush(); });
  writer.flush();

  const TransportCounters& c = transport.counters();
  std::printf("record: wrote %s (%s) to %s in %.2f s; the kernel dropped %" PRIu64 ", %" PRIu64
              " cut to %zu bytes\n",
              config::counted(writer.records(), "datagram", "datagrams").c_str(),
              config::counted(bytes, "byte", "bytes").c_str(), options.out.c_str(), listened_s,
              c.datagrams_dropped, c.datagrams_truncated, kMaxDatagramBytes);
  return 0;
}

}  // namespace disnode::node
