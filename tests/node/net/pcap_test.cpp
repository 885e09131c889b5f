#include "node/net/pcap.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <pcap/pcap.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace disnode::node {
namespace {

using Bytes = std::vector<std::byte>;

constexpr double kTimeTolS = 0.5e-6;  // the writer keeps microseconds
const Ipv4Endpoint kLocal{{127, 0, 0, 1}, 3000};
const Ipv4Endpoint kGroup{{239, 1, 2, 3}, 3000};

// a file in the test's temporary directory, removed at the end
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("disnode_pcap_test_" + std::to_string(::getpid()) + "_" + name)) {}
  ~TempFile() { std::filesystem::remove(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

Bytes payload_of(std::size_t size, unsigned seed) {
  Bytes out(size);
  for (std::size_t i = 0; i < size; ++i) out[i] = static_cast<std::byte>((i * 31 + seed) & 0xFF);
  return out;
}

Bytes read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), {});
  Bytes out(chars.size());
  std::memcpy(out.data(), chars.data(), chars.size());
  return out;
}

unsigned u8(const Bytes& b, std::size_t at) {
  return std::to_integer<unsigned>(b[at]);
}
unsigned be16(const Bytes& b, std::size_t at) {
  return u8(b, at) << 8 | u8(b, at + 1);
}
std::uint32_t le32(const Bytes& b, std::size_t at) {
  return u8(b, at) | u8(b, at + 1) << 8 | u8(b, at + 2) << 16 | std::uint32_t{u8(b, at + 3)} << 24;
}

std::vector<PcapRecord> read_all(PcapReader& reader, std::vector<Bytes>& payloads) {
  std::vector<PcapRecord> records;
  PcapRecord record;
  while (reader.next(record)) {
    payloads.emplace_back(record.payload.begin(), record.payload.end());
    records.push_back(record);
  }
  return records;
}

// the writer's bytes, checked field by field against RFC 791 / 768 and the pcap file format
TEST(PcapWriter, WritesRawIpv4UdpRecords) {
  TempFile file("layout.pcap");
  const Bytes payload = payload_of(144, 5);
  {
    PcapWriter writer(file.path());
    writer.write(12.25, kLocal, kGroup, payload);
    EXPECT_EQ(writer.records(), 1u);
  }
  const Bytes b = read_file(file.path());
  ASSERT_EQ(b.size(), 24u + 16 + 20 + 8 + 144);

  // global header (written in host order, little-endian here): microseconds, LINKTYPE_RAW
  EXPECT_EQ(le32(b, 0), 0xA1B2C3D4u);
  EXPECT_EQ(le32(b, 20), 101u);

  // record header: 12 s 250000 us, captured whole
  EXPECT_EQ(le32(b, 24), 12u);
  EXPECT_EQ(le32(b, 28), 250000u);
  EXPECT_EQ(le32(b, 32), 172u);
  EXPECT_EQ(le32(b, 36), 172u);

  // IPv4 header
  const std::size_t ip = 40;
  EXPECT_EQ(u8(b, ip), 0x45u);              // version 4, 20 bytes
  EXPECT_EQ(be16(b, ip + 2), 172u);         // total length
  EXPECT_EQ(be16(b, ip + 6) & 0x3FFF, 0u);  // not a fragment
  EXPECT_GT(u8(b, ip + 8), 0u);             // time to live
  EXPECT_EQ(u8(b, ip + 9), 17u);            // UDP
  const unsigned addresses[] = {127, 0, 0, 1, 239, 1, 2, 3};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(u8(b, ip + 12 + i), addresses[i]);
  // a correct checksum makes the ones' complement sum of the header words 0xFFFF
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < 20; i += 2) sum += be16(b, ip + i);
  while (sum > 0xFFFF) sum = (sum & 0xFFFF) + (sum >> 16);
  EXPECT_EQ(sum, 0xFFFFu);

  // UDP header: ports, length, no checksum; then the payload
  const std::size_t udp = ip + 20;
  EXPECT_EQ(be16(b, udp), 3000u);
  EXPECT_EQ(be16(b, udp + 2), 3000u);
  EXPECT_EQ(be16(b, udp + 4), 152u);
  EXPECT_EQ(be16(b, udp + 6), 0u);
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), b.begin() + udp + 8));
}

TEST(PcapWriter, ReaderGetsBackWhatWasWritten) {
  TempFile file("round_trip.pcap");
  const std::size_t sizes[] = {0, 1, 144, 1400, 8192, kMaxUdpPayload};
  const double times[] = {0.0, 0.999999, 1.0000004, 59.5, 1.7e9 + 0.123456, 3600.25};
  const Ipv4Endpoint sources[] = {kLocal, {{10, 1, 2, 3}, 65535}, {{192, 168, 0, 9}, 1}};
  {
    PcapWriter writer(file.path());
    for (std::size_t i = 0; i < std::size(sizes); ++i) {
      writer.write(times[i], sources[i % 3], kGroup,
                   payload_of(sizes[i], static_cast<unsigned>(i)));
    }
    writer.flush();
    EXPECT_EQ(writer.records(), std::size(sizes));
  }
  PcapReader reader(file.path());
  EXPECT_EQ(reader.link_type(), DLT_RAW);
  std::vector<Bytes> payloads;
  const std::vector<PcapRecord> records = read_all(reader, payloads);
  ASSERT_EQ(records.size(), std::size(sizes));
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_NEAR(records[i].time_s, times[i], kTimeTolS * (times[i] > 1e9 ? 1000 : 1)) << i;
    EXPECT_EQ(records[i].source, sources[i % 3]);
    EXPECT_EQ(records[i].destination, kGroup);
    EXPECT_EQ(payloads[i], payload_of(sizes[i], static_cast<unsigned>(i))) << i;
  }
  EXPECT_EQ(reader.skipped(), 0u);
}

// frames of every supported link type, built by hand and dumped with libpcap itself
Bytes ipv4_udp(std::size_t payload_size, std::uint8_t protocol = 17, std::uint16_t fragment = 0) {
  Bytes p(28 + payload_size);
  const std::size_t total = p.size();
  p[0] = std::byte{0x45};
  p[2] = static_cast<std::byte>(total >> 8);
  p[3] = static_cast<std::byte>(total & 0xFF);
  p[6] = static_cast<std::byte>(fragment >> 8);
  p[7] = static_cast<std::byte>(fragment & 0xFF);
  p[8] = std::byte{1};
  p[9] = std::byte{protocol};
  const std::uint8_t addresses[] = {127, 0, 0, 1, 239, 1, 2, 3};
  for (std::size_t i = 0; i < 8; ++i) p[12 + i] = std::byte{addresses[i]};
  p[20] = std::byte{0x0B};  // source port 3000
  p[21] = std::byte{0xB8};
  p[22] = std::byte{0x0B};  // destination port 3000
  p[23] = std::byte{0xB8};
  p[24] = static_cast<std::byte>((payload_size + 8) >> 8);
  p[25] = static_cast<std::byte>((payload_size + 8) & 0xFF);
  const Bytes payload = payload_of(payload_size, 9);
  std::copy(payload.begin(), payload.end(), p.begin() + 28);
  return p;
}

Bytes concat(Bytes head, const Bytes& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

Bytes ethernet(std::uint16_t ether_type, const Bytes& body, bool vlan = false) {
  Bytes frame(12, std::byte{0});
  if (vlan)
    frame.insert(frame.end(), {std::byte{0x81}, std::byte{0x00}, std::byte{0}, std::byte{5}});
  frame.push_back(static_cast<std::byte>(ether_type >> 8));
  frame.push_back(static_cast<std::byte>(ether_type & 0xFF));
  return concat(frame, body);
}

Bytes sll(std::uint16_t protocol, const Bytes& body) {
  Bytes header(16, std::byte{0});
  header[14] = static_cast<std::byte>(protocol >> 8);
  header[15] = static_cast<std::byte>(protocol & 0xFF);
  return concat(header, body);
}

Bytes sll2(std::uint16_t protocol, const Bytes& body) {
  Bytes header(20, std::byte{0});
  header[0] = static_cast<std::byte>(protocol >> 8);
  header[1] = static_cast<std::byte>(protocol & 0xFF);
  return concat(header, body);
}

void dump(const std::filesystem::path& path, int link_type, const std::vector<Bytes>& frames,
          std::size_t cut_last_to = 0) {
  pcap_t* handle = pcap_open_dead(link_type, 65535);
  ASSERT_NE(handle, nullptr);
  pcap_dumper_t* dumper = pcap_dump_open(handle, path.c_str());
  ASSERT_NE(dumper, nullptr) << pcap_geterr(handle);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pcap_pkthdr header{};
    header.ts.tv_sec = static_cast<long>(i);
    header.len = static_cast<bpf_u_int32>(frames[i].size());
    header.caplen = i + 1 == frames.size() && cut_last_to != 0
                        ? static_cast<bpf_u_int32>(cut_last_to)
                        : header.len;
    pcap_dump(reinterpret_cast<u_char*>(dumper), &header,
              reinterpret_cast<const u_char*>(frames[i].data()));
  }
  pcap_dump_close(dumper);
  pcap_close(handle);
}

struct LinkCase {
  int link_type;
  std::vector<Bytes> frames;
  std::size_t udp_frames;  // the first udp_frames frames hold a 144-byte UDP payload
};

TEST(PcapReader, ReadsEveryLinkTypeAndSkipsTheRest) {
  const Bytes udp = ipv4_udp(144);
  const Bytes ipv6 = concat(Bytes{std::byte{0x60}}, Bytes(60, std::byte{0}));
  const Bytes tcp = ipv4_udp(144, 6);
  const Bytes fragment = ipv4_udp(144, 17, 0x2000);                      // more fragments follow
  const Bytes padded = concat(ipv4_udp(2), Bytes(20, std::byte{0xEE}));  // Ethernet padding
  const std::vector<LinkCase> cases = {
      {DLT_RAW, {udp, ipv6, tcp, fragment, Bytes(10, std::byte{0x45})}, 1},
      {DLT_IPV4, {udp, tcp}, 1},
      {DLT_EN10MB,
       {ethernet(0x0800, udp), ethernet(0x0800, udp, true), ethernet(0x0806, Bytes(28)),
        ethernet(0x86DD, ipv6), ethernet(0x0800, fragment)},
       2},
      {DLT_LINUX_SLL, {sll(0x0800, udp), sll(0x86DD, ipv6), sll(0x0800, tcp)}, 1},
      {DLT_LINUX_SLL2, {sll2(0x0800, udp), sll2(0x0806, Bytes(28)), sll2(0x0800, tcp)}, 1},
  };
  for (const LinkCase& c : cases) {
    TempFile file("link_" + std::to_string(c.link_type) + ".pcap");
    dump(file.path(), c.link_type, c.frames);
    PcapReader reader(file.path());
    EXPECT_EQ(reader.link_type(), c.link_type);
    std::vector<Bytes> payloads;
    const auto records = read_all(reader, payloads);
    ASSERT_EQ(records.size(), c.udp_frames) << "link type " << c.link_type;
    for (std::size_t i = 0; i < records.size(); ++i) {
      EXPECT_EQ(payloads[i], payload_of(144, 9));
      EXPECT_EQ(records[i].source, kLocal);
      EXPECT_EQ(records[i].destination, kGroup);
      EXPECT_EQ(records[i].time_s, static_cast<double>(i));
    }
    EXPECT_EQ(reader.skipped(), c.frames.size() - c.udp_frames);
  }

  // Ethernet pads short frames: the UDP length, not the frame, bounds the payload
  TempFile file("padded.pcap");
  dump(file.path(), DLT_EN10MB, {ethernet(0x0800, padded)});
  PcapReader reader(file.path());
  std::vector<Bytes> payloads;
  ASSERT_EQ(read_all(reader, payloads).size(), 1u);
  EXPECT_EQ(payloads[0], payload_of(2, 9));
}

TEST(PcapReader, SkipsFramesCutBySnapLength) {
  TempFile file("snap.pcap");
  dump(file.path(), DLT_RAW, {ipv4_udp(144), ipv4_udp(144)}, 100);
  PcapReader reader(file.path());
  std::vector<Bytes> payloads;
  EXPECT_EQ(read_all(reader, payloads).size(), 1u);
  EXPECT_EQ(reader.skipped(), 1u);
}

// errors name the file
void expect_error_naming(const std::filesystem::path& path, auto&& action) {
  try {
    action();
    ADD_FAILURE() << "no PcapError for " << path;
  } catch (const PcapError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

TEST(PcapErrors, CarryThePath) {
  const std::filesystem::path missing = "/nonexistent/disnode/none.pcap";
  expect_error_naming(missing, [&] { PcapReader r(missing); });
  expect_error_naming(missing, [&] { PcapWriter w(missing); });

  TempFile text("not_a_pcap.txt");
  std::ofstream(text.path()) << "this is not a capture file, not even close\n";
  expect_error_naming(text.path(), [&] { PcapReader r(text.path()); });

  TempFile ppp("ppp.pcap");
  dump(ppp.path(), DLT_PPP, {});
  expect_error_naming(ppp.path(), [&] { PcapReader r(ppp.path()); });

  TempFile out("bad_writes.pcap");
  PcapWriter writer(out.path());
  expect_error_naming(out.path(), [&] { writer.write(-1.0, kLocal, kGroup, {}); });
  expect_error_naming(out.path(), [&] { writer.write(std::nan(""), kLocal, kGroup, {}); });
  const Bytes huge(kMaxUdpPayload + 1);
  expect_error_naming(out.path(), [&] { writer.write(0.0, kLocal, kGroup, huge); });
  EXPECT_EQ(writer.records(), 0u);
}

TEST(PcapErrors, DamagedFileThrowsAfterTheGoodRecords) {
  TempFile file("cut.pcap");
  {
    PcapWriter writer(file.path());
    writer.write(1.0, kLocal, kGroup, payload_of(144, 1));
    writer.write(2.0, kLocal, kGroup, payload_of(144, 2));
  }
  std::filesystem::resize_file(file.path(), std::filesystem::file_size(file.path()) - 50);
  PcapReader reader(file.path());
  PcapRecord record;
  ASSERT_TRUE(reader.next(record));
  expect_error_naming(file.path(), [&] { reader.next(record); });
}

TEST(PcapWriter, MovesKeepTheFileOpen) {
  TempFile file("moved.pcap");
  PcapWriter first(file.path());
  first.write(1.0, kLocal, kGroup, payload_of(10, 1));
  PcapWriter second = std::move(first);
  second.write(2.0, kLocal, kGroup, payload_of(10, 2));
  second.flush();
  PcapReader reader(file.path());
  std::vector<Bytes> payloads;
  EXPECT_EQ(read_all(reader, payloads).size(), 2u);
}

TEST(Ipv4Endpoint, PrintsDottedWithPort) {
  EXPECT_EQ(to_string(kGroup), "239.1.2.3:3000");
  EXPECT_EQ(to_string(Ipv4Endpoint{{255, 0, 10, 1}, 65535}), "255.0.10.1:65535");
}

// live captures on the loopback: what libpcap writes from "lo" (Ethernet) and "any" (SLL,
// SLL2) reads back; the datagram goes to 127.0.0.1 only
class LiveCapture {
 public:
  // opens device with the given link type (-1: the device's default); empty on failure
  LiveCapture(const char* device, int link_type, const std::string& filter) {
    char error[PCAP_ERRBUF_SIZE] = {};
    handle_ = pcap_create(device, error);
    if (handle_ == nullptr) return;
    pcap_set_snaplen(handle_, 65535);
    pcap_set_immediate_mode(handle_, 1);
    pcap_set_timeout(handle_, 50);
    if (pcap_activate(handle_) < 0 ||
        (link_type >= 0 && pcap_set_datalink(handle_, link_type) != 0)) {
      close();
      return;
    }
    bpf_program program{};
    if (pcap_compile(handle_, &program, filter.c_str(), 1, PCAP_NETMASK_UNKNOWN) != 0 ||
        pcap_setfilter(handle_, &program) != 0 || pcap_setnonblock(handle_, 1, error) != 0) {
      close();
    }
    pcap_freecode(&program);
  }
  ~LiveCapture() { close(); }
  pcap_t* handle() const { return handle_; }

 private:
  void close() {
    if (handle_ != nullptr) pcap_close(handle_);
    handle_ = nullptr;
  }
  pcap_t* handle_ = nullptr;
};

TEST(PcapReader, ReadsLiveLoopbackCaptures) {
  // a receiver on an ephemeral loopback port, so the datagram has somewhere to go
  const int receiver = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int sender = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(receiver, 0);
  ASSERT_GE(sender, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(receiver, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(receiver, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::uint16_t port = ntohs(address.sin_port);
  const std::string filter = "udp and dst port " + std::to_string(port);

  const struct {
    const char* device;
    int link_type;
  } captures[] = {{"lo", -1}, {"any", DLT_LINUX_SLL}, {"any", DLT_LINUX_SLL2}};
  int ran = 0;
  for (const auto& c : captures) {
    LiveCapture capture(c.device, c.link_type, filter);
    if (capture.handle() == nullptr) continue;  // no capture permission on this host
    ++ran;
    TempFile file(std::string("live_") + c.device + std::to_string(c.link_type) + ".pcap");
    pcap_dumper_t* dumper = pcap_dump_open(capture.handle(), file.path().c_str());
    ASSERT_NE(dumper, nullptr);

    // send a datagram every 100 ms until one shows up, for at most 2 s
    const Bytes payload = payload_of(144, static_cast<unsigned>(ran));
    int captured = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    for (int tick = 0; captured == 0 && std::chrono::steady_clock::now() < deadline; ++tick) {
      if (tick % 10 == 0) {
        ASSERT_EQ(::sendto(sender, payload.data(), payload.size(), 0,
                           reinterpret_cast<sockaddr*>(&address), sizeof address),
                  static_cast<ssize_t>(payload.size()));
      }
      const int n =
          pcap_dispatch(capture.handle(), -1, pcap_dump, reinterpret_cast<u_char*>(dumper));
      ASSERT_GE(n, 0) << pcap_geterr(capture.handle());
      captured += n;
      if (n == 0) ::usleep(10'000);
    }
    pcap_dump_close(dumper);
    ASSERT_GT(captured, 0) << c.device << " captured nothing";

    // "any" sees a loopback datagram leave and arrive: every copy must read the same
    PcapReader reader(file.path());
    EXPECT_EQ(reader.link_type(), c.link_type >= 0 ? c.link_type : DLT_EN10MB) << c.device;
    std::vector<Bytes> payloads;
    const auto records = read_all(reader, payloads);
    ASSERT_EQ(records.size(), static_cast<std::size_t>(captured)) << c.device;
    for (std::size_t i = 0; i < records.size(); ++i) {
      EXPECT_EQ(payloads[i], payload);
      EXPECT_EQ(records[i].source.address, kLocal.address);
      EXPECT_EQ(records[i].destination, (Ipv4Endpoint{{127, 0, 0, 1}, port}));
    }
  }
  ::close(sender);
  ::close(receiver);
  if (ran == 0) GTEST_SKIP() << "cannot capture on the loopback here (needs CAP_NET_RAW)";
}

}  // namespace
}  // namespace disnode::node
