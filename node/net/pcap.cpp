#include "node/net/pcap.hpp"

#include <pcap/pcap.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>

#include "config/text.hpp"

namespace disnode::node {
namespace {

constexpr int kSnapLength = 65535;
constexpr std::size_t kIpv4HeaderSize = 20;  // without options
constexpr std::size_t kUdpHeaderSize = 8;
constexpr std::uint8_t kUdpProtocol = 17;
constexpr std::uint8_t kTimeToLive = 64;
constexpr std::uint16_t kEtherTypeIpv4 = 0x0800;
constexpr std::uint16_t kEtherTypeVlan = 0x8100;
constexpr std::uint16_t kEtherTypeQinQ = 0x88A8;

// big-endian fields of the packet headers
void put_u16(std::byte* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::byte>(v >> 8);
  p[1] = static_cast<std::byte>(v & 0xFF);
}

std::uint16_t get_u16(std::span<const std::byte> bytes, std::size_t at) noexcept {
  return static_cast<std::uint16_t>((std::to_integer<unsigned>(bytes[at]) << 8) |
                                    std::to_integer<unsigned>(bytes[at + 1]));
}

std::uint8_t get_u8(std::span<const std::byte> bytes, std::size_t at) noexcept {
  return std::to_integer<std::uint8_t>(bytes[at]);
}

// the IPv4 header checksum (RFC 791): ones' complement of the ones' complement sum of the words
std::uint16_t ipv4_checksum(std::span<const std::byte> header) noexcept {
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i + 1 < header.size(); i += 2) sum += get_u16(header, i);
  while (sum > 0xFFFF) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<std::uint16_t>(~sum & 0xFFFF);
}

// the IPv4 packet inside a link-layer frame, or nothing if the frame carries something else
std::optional<std::span<const std::byte>> ipv4_packet(int link_type,
                                                      std::span<const std::byte> frame) {
  std::size_t header = 0;
  std::uint16_t protocol = kEtherTypeIpv4;
  switch (link_type) {
    case DLT_RAW:
    case DLT_IPV4:
      break;
    case DLT_EN10MB:
      // destination, source, then an EtherType after any VLAN tags
      header = 12;
      if (frame.size() < header + 2) return std::nullopt;
      protocol = get_u16(frame, header);
      while ((protocol == kEtherTypeVlan || protocol == kEtherTypeQinQ) &&
             frame.size() >= header + 6) {
        header += 4;
        protocol = get_u16(frame, header);
      }
      header += 2;
      break;
    case DLT_LINUX_SLL:
      // packet type, address type and length, 8 address bytes, protocol
      if (frame.size() < 16) return std::nullopt;
      protocol = get_u16(frame, 14);
      header = 16;
      break;
    case DLT_LINUX_SLL2:
      // protocol first, then reserved, interface index, address fields
      if (frame.size() < 20) return std::nullopt;
      protocol = get_u16(frame, 0);
      header = 20;
      break;
    default:
      return std::nullopt;
  }
  if (protocol != kEtherTypeIpv4 || frame.size() <= header) return std::nullopt;
  return frame.subspan(header);
}

bool supported_link_type(int link_type) noexcept {
  return link_type == DLT_RAW || link_type == DLT_IPV4 || link_type == DLT_EN10MB ||
         link_type == DLT_LINUX_SLL || link_type == DLT_LINUX_SLL2;
}

// the UDP datagram of an unfragmented IPv4 packet, or nothing
std::optional<PcapRecord> udp_datagram(std::span<const std::byte> ip) {
  // IPv4 header: version 4, a length that fits, UDP, not a fragment
  if (ip.size() < kIpv4HeaderSize || get_u8(ip, 0) >> 4 != 4) return std::nullopt;
  const std::size_t header = std::size_t{get_u8(ip, 0) & 0x0Fu} * 4;
  const std::size_t total = get_u16(ip, 2);
  if (header < kIpv4HeaderSize || total < header + kUdpHeaderSize || total > ip.size()) {
    return std::nullopt;
  }
  if (get_u8(ip, 9) != kUdpProtocol || (get_u16(ip, 6) & 0x3FFF) != 0) return std::nullopt;

  // UDP header: its length bounds the payload (Ethernet may pad the frame beyond it)
  const std::span<const std::byte> udp = ip.subspan(header, total - header);
  const std::size_t udp_length = get_u16(udp, 4);
  if (udp_length < kUdpHeaderSize || udp_length > udp.size()) return std::nullopt;

  PcapRecord record;
  for (std::size_t i = 0; i < 4; ++i) {
    record.source.address[i] = get_u8(ip, 12 + i);
    record.destination.address[i] = get_u8(ip, 16 + i);
  }
  record.source.port = get_u16(udp, 0);
  record.destination.port = get_u16(udp, 2);
  record.payload = udp.subspan(kUdpHeaderSize, udp_length - kUdpHeaderSize);
  return record;
}

}  // namespace

std::string to_string(const Ipv4Endpoint& e) {
  return std::to_string(e.address[0]) + "." + std::to_string(e.address[1]) + "." +
         std::to_string(e.address[2]) + "." + std::to_string(e.address[3]) + ":" +
         std::to_string(e.port);
}

PcapError::PcapError(const std::filesystem::path& path, const std::string& message)
    : InputError(path.string() + ": " + message), path_(path) {}

void PcapWriter::Closer::operator()(pcap* handle) const noexcept {
  pcap_close(handle);
}
void PcapWriter::Closer::operator()(pcap_dumper* dumper) const noexcept {
  pcap_dump_close(dumper);
}
void PcapReader::Closer::operator()(pcap* handle) const noexcept {
  pcap_close(handle);
}

PcapWriter::PcapWriter(const std::filesystem::path& path)
    : path_(path),
      handle_(
          pcap_open_dead_with_tstamp_precision(DLT_RAW, kSnapLength, PCAP_TSTAMP_PRECISION_MICRO)) {
  if (!handle_) throw PcapError(path_, "cannot set up libpcap");
  dumper_.reset(pcap_dump_open(handle_.get(), path_.c_str()));
  if (!dumper_) throw PcapError(path_, std::string("cannot create: ") + pcap_geterr(handle_.get()));
}

void PcapWriter::write(double time_s, const Ipv4Endpoint& source, const Ipv4Endpoint& destination,
                       std::span<const std::byte> payload) {
  if (!(time_s >= 0.0) || !std::isfinite(time_s)) {
    throw PcapError(path_, "record time must be finite and >= 0, not " + std::to_string(time_s));
  }
  if (payload.size() > kMaxUdpPayload) {
    throw PcapError(path_, "UDP payload of " + std::to_string(payload.size()) + " bytes is over " +
                               std::to_string(kMaxUdpPayload));
  }

  // IPv4 header (RFC 791): no options, not fragmented, the record count as identification
  const std::size_t udp_length = kUdpHeaderSize + payload.size();
  const std::size_t total = kIpv4HeaderSize + udp_length;
  packet_.assign(total, std::byte{0});
  std::byte* ip = packet_.data();
  ip[0] = std::byte{0x45};  // version 4, 5 words
  put_u16(ip + 2, static_cast<std::uint16_t>(total));
  put_u16(ip + 4, static_cast<std::uint16_t>(records_ & 0xFFFF));
  ip[8] = std::byte{kTimeToLive};
  ip[9] = std::byte{kUdpProtocol};
  std::memcpy(ip + 12, source.address.data(), 4);
  std::memcpy(ip + 16, destination.address.data(), 4);
  put_u16(ip + 10, ipv4_checksum({ip, kIpv4HeaderSize}));

  // UDP header (RFC 768): checksum 0 means "none", legal over IPv4
  std::byte* udp = ip + kIpv4HeaderSize;
  put_u16(udp, source.port);
  put_u16(udp + 2, destination.port);
  put_u16(udp + 4, static_cast<std::uint16_t>(udp_length));
  if (!payload.empty()) std::memcpy(udp + kUdpHeaderSize, payload.data(), payload.size());

  // record header: whole seconds and microseconds, rounded
  const double whole_s = std::floor(time_s);
  auto micros = static_cast<long>(std::lround((time_s - whole_s) * 1e6));
  auto seconds = static_cast<long>(whole_s);
  if (micros >= 1'000'000) {
    micros -= 1'000'000;
    seconds += 1;
  }
  pcap_pkthdr header{};
  header.ts.tv_sec = seconds;
  header.ts.tv_usec = micros;
  header.caplen = static_cast<bpf_u_int32>(total);
  header.len = static_cast<bpf_u_int32>(total);
  pcap_dump(reinterpret_cast<u_char*>(dumper_.get()), &header,
            reinterpret_cast<const u_char*>(packet_.data()));
  if (std::ferror(pcap_dump_file(dumper_.get())) != 0)
    throw RunError(path_.string() + ": write failed");
  ++records_;
}

void PcapWriter::flush() {
  if (pcap_dump_flush(dumper_.get()) != 0) throw RunError(path_.string() + ": write failed");
}

PcapReader::PcapReader(const std::filesystem::path& path) : path_(path) {
  // a regular file only (a FIFO or a device would block or never end); read as it goes, so any
  // size
  config::InputFile file;
  try {
    file = config::open_input_file(path_, std::numeric_limits<std::uintmax_t>::max());
  } catch (const config::ParseError& error) {
    throw PcapError(path_, error.message());
  }
  char error[PCAP_ERRBUF_SIZE] = {};
  handle_.reset(
      pcap_fopen_offline_with_tstamp_precision(file.get(), PCAP_TSTAMP_PRECISION_NANO, error));
  if (!handle_) throw PcapError(path_, error);
  file.release();  // pcap_close closes it
  link_type_ = pcap_datalink(handle_.get());
  if (!supported_link_type(link_type_)) {
    const char* name = pcap_datalink_val_to_name(link_type_);
    throw PcapError(path_, "link type " + std::to_string(link_type_) + " (" +
                               (name != nullptr ? name : "unknown") + ") is not supported");
  }
}

bool PcapReader::next(PcapRecord& record) {
  while (true) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int status = pcap_next_ex(handle_.get(), &header, &data);
    if (status == PCAP_ERROR_BREAK) return false;
    if (status != 1) throw PcapError(path_, pcap_geterr(handle_.get()));

    // a frame cut by the snap length cannot hold the whole datagram
    if (header->caplen < header->len) {
      ++skipped_;
      continue;
    }
    const std::span<const std::byte> frame(reinterpret_cast<const std::byte*>(data),
                                           header->caplen);
    const auto ip = ipv4_packet(link_type_, frame);
    auto datagram = ip ? udp_datagram(*ip) : std::nullopt;
    if (!datagram) {
      ++skipped_;
      continue;
    }
    record = *datagram;
    record.time_s = static_cast<double>(header->ts.tv_sec) +
                    static_cast<double>(header->ts.tv_usec) * 1e-9;  // nanoseconds, see open
    return true;
  }
}

}  // namespace disnode::node
