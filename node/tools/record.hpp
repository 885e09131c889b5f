#pragma once
// `disnode record`: every datagram arriving on the exercise's group and port, into a pcap file
// (raw IPv4/UDP, UNIX-time stamps of the kernel's receive time, source as received, destination
// the group and port) that Wireshark and `disnode replay` read.

#include <filesystem>
#include <optional>

#include "node/net/transport_settings.hpp"

namespace disnode::node {

struct RecordOptions {
  std::filesystem::path out;         // the pcap file, created or truncated
  std::optional<double> duration_s;  // stop after this long, s; without it, at SIGINT/SIGTERM
  TransportSettings network;         // multicast group, port and interface to listen on
};

// Captures until the duration ends or a stop signal, writes out everything received and prints
// the counts; returns the exit status. Throws TransportError or PcapError on bad input.
int record(const RecordOptions& options);

}  // namespace disnode::node
