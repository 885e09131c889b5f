#include "node/tools/record.hpp"

#include <boost/asio/io_context.hpp>
#include <cinttypes>
#include <cstdio>

#include "config/text.hpp"
#include "node/net/address.hpp"
#include "node/net/event_loop.hpp"
#include "node/net/pcap.hpp"
#include "node/net/transport.hpp"
#include "node/net/unix_clock.hpp"

namespace disnode::node {

int record(const RecordOptions& options) {
  // the socket first: bad network settings leave no empty file behind
  boost::asio::io_context io;
  Transport transport(io, options.network);
  PcapWriter writer(options.out);
  const Ipv4Endpoint destination =
      to_ipv4_endpoint({boost::asio::ip::make_address_v4(options.network.group),
                        static_cast<std::uint16_t>(options.network.port)});
  const StopSignals signals(io);
  std::fprintf(stderr, "record: capturing %s into %s\n", to_string(destination).c_str(),
               options.out.c_str());

  // each datagram as the kernel stamped it; the file is flushed each second
  std::uint64_t bytes = 0;
  const double listened_s = listen(
      io, transport, options.duration_s,
      [&](const Datagram& d) {
        writer.write(unix_s(d.received_at), to_ipv4_endpoint(d.source), destination, d.bytes);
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
