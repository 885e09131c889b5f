#pragma once
// `disnode replay`: the UDP payloads of a pcap file sent again to a multicast group with their
// recorded timing, relative to the first record and scaled by a speed factor.

#include <filesystem>

#include "node/net/transport_settings.hpp"

namespace disnode::node {

struct ReplayOptions {
  std::filesystem::path input;  // pcap or pcapng; records that are not UDP/IPv4 are skipped
  TransportSettings network;    // group, port, interface and TTL to send with (loopback, TTL 0)
  double speed = 1.0;           // > 0: 2 plays twice as fast
};

// Sends the file's datagrams until its end or a stop signal and prints the counts; returns the
// exit status (1 when a send failed). Throws PcapError or TransportError on bad input.
int replay(const ReplayOptions& options);

}  // namespace disnode::node
