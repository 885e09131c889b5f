#pragma once
// Pcap files of UDP/IPv4 datagrams (libpcap): the writer frames each payload as a raw IPv4/UDP
// packet (LINKTYPE_RAW, microsecond timestamps) that Wireshark decodes as DIS on port 3000;
// the reader returns the UDP payloads of a pcap or pcapng file, live captures included
// (Ethernet as on the Linux loopback, Linux cooked SLL and SLL2 as on "any", raw IPv4).

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dynamics/error.hpp"

// libpcap's handles, declared so that this header need not include <pcap/pcap.h>
struct pcap;
struct pcap_dumper;

namespace disnode::node {

// An IPv4 address and UDP port.
struct Ipv4Endpoint {
  std::array<std::uint8_t, 4> address{};  // in wire order: {127, 0, 0, 1}
  std::uint16_t port = 0;

  friend bool operator==(const Ipv4Endpoint&, const Ipv4Endpoint&) = default;
};

// "a.b.c.d:port".
std::string to_string(const Ipv4Endpoint& endpoint);

// A pcap file that cannot be opened or read, or holds what it should not; what() starts with the
// path. A write that fails is a RunError.
class PcapError : public InputError {
 public:
  PcapError(const std::filesystem::path& path, const std::string& message);
  // The file concerned.
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

// The largest UDP payload an IPv4 packet can carry: 65535 - 20 - 8 bytes.
inline constexpr std::size_t kMaxUdpPayload = 65507;

// Writes UDP datagrams to a new pcap file as raw IPv4 packets.
class PcapWriter {
 public:
  // Creates (or truncates) the file; throws PcapError.
  explicit PcapWriter(const std::filesystem::path& path);
  ~PcapWriter() = default;
  PcapWriter(PcapWriter&&) noexcept = default;
  PcapWriter& operator=(PcapWriter&&) noexcept = default;

  // Appends one datagram stamped time_s (s, >= 0: simulation time or UNIX time) with a valid
  // IPv4 header checksum and UDP checksum 0; throws PcapError on a bad time, a payload over
  // kMaxUdpPayload or a write error.
  void write(double time_s, const Ipv4Endpoint& source, const Ipv4Endpoint& destination,
             std::span<const std::byte> payload);
  // Pushes buffered records to the file; throws PcapError on failure.
  void flush();
  // Datagrams written so far.
  std::uint64_t records() const noexcept { return records_; }

 private:
  struct Closer {
    void operator()(pcap* handle) const noexcept;
    void operator()(pcap_dumper* dumper) const noexcept;
  };
  std::filesystem::path path_;
  std::unique_ptr<pcap, Closer> handle_;
  std::unique_ptr<pcap_dumper, Closer> dumper_;
  std::vector<std::byte> packet_;  // the IPv4 packet being written, reused
  std::uint64_t records_ = 0;
};

// One UDP datagram read back; payload points into the reader and stays valid until its next
// call to next().
struct PcapRecord {
  double time_s = 0.0;  // the record's timestamp, s
  Ipv4Endpoint source;
  Ipv4Endpoint destination;
  std::span<const std::byte> payload;
};

// Reads the UDP/IPv4 datagrams of a pcap or pcapng file in order, skipping everything else.
class PcapReader {
 public:
  // Opens the file; throws PcapError if it cannot be opened, is no regular file (a directory, a
  // FIFO, a device), is not a capture or has a link type other than Ethernet, Linux SLL/SLL2 or
  // raw IP.
  explicit PcapReader(const std::filesystem::path& path);
  ~PcapReader() = default;
  PcapReader(PcapReader&&) noexcept = default;
  PcapReader& operator=(PcapReader&&) noexcept = default;

  // Fills record with the next UDP/IPv4 datagram; false at the end of the file. Throws
  // PcapError when the file is damaged (a record cut short, for instance).
  bool next(PcapRecord& record);
  // Records passed over so far: not IPv4, not UDP, fragments, truncated by the snap length.
  std::uint64_t skipped() const noexcept { return skipped_; }
  // The file's link-layer type (a libpcap DLT_ value).
  int link_type() const noexcept { return link_type_; }

 private:
  struct Closer {
    void operator()(pcap* handle) const noexcept;
  };
  std::filesystem::path path_;
  std::unique_ptr<pcap, Closer> handle_;
  int link_type_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace disnode::node
