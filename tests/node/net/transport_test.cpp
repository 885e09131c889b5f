// Tests of node/transport.hpp on loopback only: interface 127.0.0.1, TTL 0, this process's own
// groups and ports (tests/node/own_network.hpp), so ctest can run them in parallel.

#include "node/net/transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "tests/node/own_network.hpp"

namespace disnode::node {
namespace {

using namespace std::chrono_literals;
using testing::own_group;
using testing::own_port;

constexpr std::size_t kEspduBytes = 144;  // an Entity State PDU without articulation
constexpr auto kWait = 500ms;             // longest wait for a datagram that should come
constexpr auto kQuiet = 100ms;            // silence after which nothing more is expected
constexpr std::size_t kDrainCap = 100'000;

TransportSettings multicast(int port, const std::string& group) {
  TransportSettings settings;
  settings.group = group;
  settings.port = port;
  return settings;
}

TransportSettings unicast(int port, std::vector<std::string> peers) {
  TransportSettings settings;
  settings.mode = TransportMode::unicast;
  settings.port = port;
  settings.peers = std::move(peers);
  return settings;
}

// A datagram whose first four bytes are its sequence number, the rest a pattern of it.
std::vector<std::byte> numbered(std::uint32_t sequence, std::size_t size = kEspduBytes) {
  std::vector<std::byte> bytes(size);
  for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<std::byte>((sequence + i) & 0xFF);
  std::memcpy(bytes.data(), &sequence, sizeof sequence);
  return bytes;
}

std::uint32_t sequence_of(const Datagram& datagram) {
  std::uint32_t sequence = 0;
  std::memcpy(&sequence, datagram.bytes.data(), sizeof sequence);
  return sequence;
}

// Sequence numbers 0..count-1 shifted by first.
std::vector<std::uint32_t> sequences(std::uint32_t first, std::uint32_t count) {
  std::vector<std::uint32_t> result(count);
  std::iota(result.begin(), result.end(), first);
  return result;
}

// Sends datagrams numbered first..first+count-1 in one send_batch.
std::error_code send_numbered(Transport& sender, std::uint32_t first, std::uint32_t count) {
  std::vector<std::vector<std::byte>> storage;
  for (std::uint32_t i = 0; i < count; ++i) storage.push_back(numbered(first + i));
  std::vector<std::span<const std::byte>> views(storage.begin(), storage.end());
  return sender.send_batch(views);
}

// The sequence numbers received until `expected` arrived (plus any within kQuiet after) or
// nothing came for kWait.
std::vector<std::uint32_t> collect(Transport& receiver, std::size_t expected) {
  std::vector<std::uint32_t> received;
  while (receiver.wait_readable(received.size() < expected ? kWait : kQuiet)) {
    receiver.receive_all([&](const Datagram& d) { received.push_back(sequence_of(d)); }, kDrainCap);
  }
  return received;
}

// An option of the receiving socket (a descriptor: of the sending one).
int int_option(int fd, int level, int name) {
  int value = 0;
  socklen_t size = sizeof value;
  EXPECT_EQ(getsockopt(fd, level, name, &value, &size), 0);
  return value;
}
int int_option(Transport& transport, int level, int name) {
  return int_option(transport.native_handle(), level, name);
}

// An address option of the sending socket.
std::string ipv4_option(Transport& transport, int name) {
  in_addr address{};
  socklen_t size = sizeof address;
  EXPECT_EQ(getsockopt(transport.native_send_handle(), IPPROTO_IP, name, &address, &size), 0);
  return inet_ntoa(address);
}

// Sends one datagram to a fresh group and waits for it: empty if this host can do loopback
// multicast, else why not.
std::string loopback_multicast_failure() {
  try {
    Transport probe(multicast(own_port(0), own_group(100)));
    const std::vector<std::byte> datagram = numbered(0);
    if (const std::error_code error = probe.send(datagram)) return "send: " + error.message();
    if (!probe.wait_readable(kWait) || probe.receive_batch().empty()) return "nothing came back";
    return {};
  } catch (const TransportError& error) {
    return error.what();
  }
}

// Multicast tests skip (GTEST_SKIP, reported by ctest as skipped) where the probe fails.
class LoopbackMulticast : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { failure_ = loopback_multicast_failure(); }
  void SetUp() override {
    if (!failure_.empty()) GTEST_SKIP() << "no multicast on 127.0.0.1: " << failure_;
  }
  static inline std::string failure_;
};

TEST_F(LoopbackMulticast, TwoReceiversOnOnePortBothHearAThird) {
  Transport first(multicast(own_port(1), own_group(1)));
  Transport second(multicast(own_port(1), own_group(1)));
  Transport sender(multicast(own_port(1), own_group(1)));

  // each receiver gets every datagram once, with the sender's address (its sending socket's) and
  // the kernel's time of arrival, which comes before the receive call
  const auto before = std::chrono::system_clock::now();
  ASSERT_FALSE(send_numbered(sender, 0, 10));
  ASSERT_TRUE(first.wait_readable(kWait));
  const auto readable = std::chrono::system_clock::now();
  const std::span<const Datagram> batch = first.receive_batch();
  ASSERT_FALSE(batch.empty());
  EXPECT_EQ(batch[0].source.address().to_string(), "127.0.0.1");
  EXPECT_EQ(batch[0].source, sender.sender());
  EXPECT_EQ(batch[0].bytes.size(), kEspduBytes);
  EXPECT_FALSE(batch[0].truncated);
  EXPECT_LE(before, batch[0].received_at);
  EXPECT_LE(batch[0].received_at, readable);

  std::vector<std::uint32_t> heard_first;
  for (const Datagram& datagram : batch) heard_first.push_back(sequence_of(datagram));
  const std::vector<std::uint32_t> rest = collect(first, 10 - heard_first.size());
  heard_first.insert(heard_first.end(), rest.begin(), rest.end());
  EXPECT_EQ(heard_first, sequences(0, 10));
  EXPECT_EQ(collect(second, 10), sequences(0, 10));

  // the sender counts datagrams and payload bytes
  EXPECT_EQ(sender.counters().datagrams_sent, 10U);
  EXPECT_EQ(sender.counters().bytes_sent, 10 * kEspduBytes);
  EXPECT_EQ(sender.counters().send_errors, 0U);
  EXPECT_EQ(second.counters().datagrams_received, 10U);
  EXPECT_EQ(second.counters().bytes_received, 10 * kEspduBytes);
}

// On lo, IP_MULTICAST_LOOP = 0 is set but changes nothing: the kernel sends the datagram out
// through the loopback device, which delivers it to every member on the host, the sender too.
// The node must recognise its own PDUs by their source whatever `loop` says.
TEST_F(LoopbackMulticast, LoopOffIsSetButLoopbackStillDeliversToAll) {
  TransportSettings quiet = multicast(own_port(2), own_group(2));
  quiet.loop = false;
  Transport sender(quiet);
  Transport other(multicast(own_port(2), own_group(2)));
  EXPECT_EQ(int_option(sender.native_send_handle(), IPPROTO_IP, IP_MULTICAST_LOOP), 0);
  EXPECT_EQ(int_option(other.native_send_handle(), IPPROTO_IP, IP_MULTICAST_LOOP), 1);

  ASSERT_FALSE(send_numbered(sender, 0, 3));
  EXPECT_EQ(collect(sender, 3), sequences(0, 3));
  EXPECT_EQ(collect(other, 3), sequences(0, 3));
}

TEST_F(LoopbackMulticast, KnowsItsOwnDatagramsByTheirSourceNotTheirContent) {
  // two transports of one host on one group and port, sending the same bytes: each knows its
  // own by the address and port of its sending socket, which is the interface's and its own
  Transport a(multicast(own_port(18), own_group(18)));
  Transport b(multicast(own_port(18), own_group(18)));
  EXPECT_EQ(a.sender().address().to_string(), "127.0.0.1");
  EXPECT_NE(a.sender().port(), own_port(18));
  EXPECT_NE(a.sender(), b.sender());

  ASSERT_FALSE(a.send(numbered(1)));
  ASSERT_FALSE(b.send(numbered(1)));
  std::vector<bool> own_at_a;
  std::vector<bool> own_at_b;
  for (auto [transport, own] : {std::pair{&a, &own_at_a}, std::pair{&b, &own_at_b}}) {
    while (own->size() < 2 && transport->wait_readable(kWait)) {
      transport->receive_all([&](const Datagram& d) { own->push_back(transport->is_own(d)); },
                             kDrainCap);
    }
  }
  ASSERT_EQ(own_at_a.size(), 2U);
  ASSERT_EQ(own_at_b.size(), 2U);
  // in the order sent: a's, then b's
  EXPECT_EQ(own_at_a, std::vector<bool>({true, false}));
  EXPECT_EQ(own_at_b, std::vector<bool>({false, true}));
}

TEST_F(LoopbackMulticast, DifferentGroupsOnOnePortDoNotCross) {
  Transport a(multicast(own_port(3), own_group(3)));
  Transport b(multicast(own_port(3), own_group(4)));

  // each hears its own group (itself included) and nothing of the other
  ASSERT_FALSE(send_numbered(a, 0, 5));
  ASSERT_FALSE(send_numbered(b, 100, 5));
  EXPECT_EQ(collect(a, 5), sequences(0, 5));
  EXPECT_EQ(collect(b, 5), sequences(100, 5));
}

// Area of interest's groups: 40 joined on a transport whose sockets hold 20 each (the kernel's
// default), every one heard, none that was not joined or was left; one sender, to each group.
TEST_F(LoopbackMulticast, GroupsBeyondOneSocketsLimitAreHeldAndLeft) {
  TransportSettings settings = multicast(own_port(20), own_group(1));
  settings.more_groups = true;
  Transport receiver(settings);
  Transport sender(multicast(own_port(20), own_group(2)));
  const auto group = [](int k) {
    return boost::asio::ip::make_address_v4(own_group(100 + k)).to_uint();
  };
  constexpr int kGroups = 40;
  for (int k = 0; k < kGroups; ++k) ASSERT_FALSE(receiver.join(group(k))) << k;
  ASSERT_FALSE(receiver.join(group(0)));  // held already: nothing more
  EXPECT_EQ(receiver.groups_held(), static_cast<std::size_t>(kGroups));
  const std::size_t limit = receiver.membership_limit();
  // the exercise's group and 40 more, limit a socket
  EXPECT_EQ(receiver.receiving_sockets(), (kGroups + 1 + limit - 1) / limit);

  // one datagram to each joined group and to 10 others: the 40 come, once each, in any order
  const auto send_round = [&](std::uint32_t first) {
    for (int k = 0; k < kGroups + 10; ++k) {
      ASSERT_FALSE(sender.send_to(numbered(first + static_cast<std::uint32_t>(k)), group(k)));
    }
  };
  send_round(0);
  std::vector<std::uint32_t> got = collect(receiver, kGroups);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, sequences(0, kGroups));

  // the even ones left: only the odd ones come
  for (int k = 0; k < kGroups; k += 2) ASSERT_FALSE(receiver.leave(group(k)));
  EXPECT_EQ(receiver.groups_held(), static_cast<std::size_t>(kGroups / 2));
  send_round(1000);
  got = collect(receiver, kGroups / 2);
  std::sort(got.begin(), got.end());
  std::vector<std::uint32_t> odd;
  for (int k = 1; k < kGroups; k += 2) odd.push_back(1000 + static_cast<std::uint32_t>(k));
  EXPECT_EQ(got, odd);
  EXPECT_EQ(sender.counters().datagrams_sent, 2u * (kGroups + 10));
}

TEST(TransportUnicast, EachPeerReceivesOneCopy) {
  Transport sender(unicast(own_port(4), {("127.0.0.1:" + std::to_string(own_port(5))),
                                         ("127.0.0.1:" + std::to_string(own_port(6)))}));
  Transport b(unicast(own_port(5), {("127.0.0.1:" + std::to_string(own_port(4)))}));
  Transport c(unicast(own_port(6), {("127.0.0.1:" + std::to_string(own_port(4)))}));

  // two peers: every datagram is sent twice, once to each
  ASSERT_FALSE(send_numbered(sender, 0, 3));
  EXPECT_EQ(sender.counters().datagrams_sent, 6U);
  EXPECT_EQ(sender.counters().bytes_sent, 6 * kEspduBytes);
  EXPECT_EQ(collect(b, 3), sequences(0, 3));
  EXPECT_EQ(collect(c, 3), sequences(0, 3));
  EXPECT_TRUE(collect(sender, 0).empty());

  // the source is the sender's own address and the port of its sending socket
  ASSERT_FALSE(c.send(numbered(7)));
  ASSERT_TRUE(sender.wait_readable(kWait));
  const std::span<const Datagram> reply = sender.receive_batch();
  ASSERT_EQ(reply.size(), 1U);
  EXPECT_EQ(reply[0].source.address().to_string(), "127.0.0.1");
  EXPECT_EQ(reply[0].source, c.sender());
  EXPECT_FALSE(sender.is_own(reply[0]));
  EXPECT_EQ(sequence_of(reply[0]), 7U);
}

TEST(TransportBroadcast, LoopbackBroadcastReachesEveryListener) {
  TransportSettings settings;
  settings.mode = TransportMode::broadcast;
  settings.port = own_port(7);
  Transport sender(settings);
  Transport listener(settings);

  // probe: skip where the host does not deliver broadcasts on lo
  ASSERT_FALSE(sender.send(numbered(0)));
  if (collect(listener, 1).size() != 1) GTEST_SKIP() << "no broadcast on 127.255.255.255";

  // broadcasts, unlike multicast, have no loop option: the sender hears itself too
  ASSERT_FALSE(send_numbered(sender, 1, 10));
  EXPECT_EQ(collect(listener, 10), sequences(1, 10));
  EXPECT_EQ(collect(sender, 11), sequences(0, 11));
  EXPECT_EQ(int_option(sender.native_send_handle(), SOL_SOCKET, SO_BROADCAST), 1);
}

TEST_F(LoopbackMulticast, BurstIsReceivedInBatchesAndAddsUp) {
  constexpr std::uint32_t kRounds = 20;
  constexpr std::uint32_t kPerRound = 1000;  // fits the default 4 MiB buffer
  Transport receiver(multicast(own_port(8), own_group(8)));
  Transport sender(multicast(own_port(8), own_group(8)));

  // send a round with sendmmsg, then drain it with recvmmsg batches
  std::vector<std::uint32_t> received;
  std::size_t largest_batch = 0;
  for (std::uint32_t round = 0; round < kRounds; ++round) {
    ASSERT_FALSE(send_numbered(sender, round * kPerRound, kPerRound));
    while (received.size() < (round + 1) * kPerRound && receiver.wait_readable(kWait)) {
      const std::span<const Datagram> batch = receiver.receive_batch();
      largest_batch = std::max(largest_batch, batch.size());
      for (const Datagram& datagram : batch) received.push_back(sequence_of(datagram));
    }
  }
  const std::vector<std::uint32_t> rest = collect(receiver, 0);
  received.insert(received.end(), rest.begin(), rest.end());

  // every datagram once, in order, in full batches; nothing lost
  receiver.update_drop_count();
  EXPECT_EQ(received.size() + receiver.counters().datagrams_dropped, kRounds * kPerRound);
  EXPECT_EQ(receiver.counters().datagrams_dropped, 0U);
  EXPECT_EQ(received, sequences(0, kRounds * kPerRound));
  EXPECT_EQ(largest_batch, kBatchDatagrams);
  EXPECT_EQ(receiver.counters().bytes_received, received.size() * kEspduBytes);
  EXPECT_EQ(sender.counters().datagrams_sent, kRounds * kPerRound);
}

TEST_F(LoopbackMulticast, SmallReceiveBufferDropsAreCounted) {
  constexpr std::uint32_t kBurst = 20'000;
  TransportSettings small = multicast(own_port(9), own_group(9));
  small.receive_buffer_bytes = 64 * 1024;
  Transport receiver(small);
  Transport sender(multicast(own_port(9), own_group(9)));

  // a burst nobody reads overflows the buffer
  ASSERT_FALSE(send_numbered(sender, 0, kBurst));
  const std::vector<std::uint32_t> kept = collect(receiver, 1);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept, sequences(0, static_cast<std::uint32_t>(kept.size())));

  // the next datagram that fits carries the kernel's drop count (SO_RXQ_OVFL)
  ASSERT_FALSE(sender.send(numbered(kBurst)));
  EXPECT_EQ(collect(receiver, 1), sequences(kBurst, 1));
  const std::uint64_t dropped = receiver.counters().datagrams_dropped;
  EXPECT_GT(dropped, 0U);
  EXPECT_EQ(kept.size() + dropped, kBurst);

  // a second path to the same kernel counter (SO_MEMINFO) agrees
  receiver.update_drop_count();
  EXPECT_EQ(receiver.counters().datagrams_dropped, dropped);
}

TEST_F(LoopbackMulticast, DropsAfterTheLastDatagramAreFoundBySoMeminfo) {
  TransportSettings small = multicast(own_port(13), own_group(13));
  small.receive_buffer_bytes = 64 * 1024;
  Transport receiver(small);
  Transport sender(multicast(own_port(13), own_group(13)));

  // the control messages of the datagrams kept say nothing of the drops after them
  ASSERT_FALSE(send_numbered(sender, 0, 5000));
  const std::size_t kept = collect(receiver, 1).size();
  EXPECT_EQ(receiver.counters().datagrams_dropped, 0U);
  receiver.update_drop_count();
  EXPECT_EQ(kept + receiver.counters().datagrams_dropped, 5000U);
}

TEST_F(LoopbackMulticast, OversizeDatagramIsTruncatedAndCounted) {
  Transport receiver(multicast(own_port(10), own_group(10)));
  Transport sender(multicast(own_port(10), own_group(10)));
  const std::vector<std::byte> oversize = numbered(1, kMaxDatagramBytes + 808);
  const std::vector<std::byte> normal = numbered(2);
  ASSERT_FALSE(sender.send(oversize));
  ASSERT_FALSE(sender.send(normal));

  // the first kMaxDatagramBytes bytes arrive, flagged; the next datagram is whole
  ASSERT_TRUE(receiver.wait_readable(kWait));
  std::vector<Datagram> got;
  std::vector<std::vector<std::byte>> contents;
  receiver.receive_all(
      [&](const Datagram& d) {
        got.push_back(d);
        contents.emplace_back(d.bytes.begin(), d.bytes.end());
      },
      kDrainCap);
  ASSERT_EQ(got.size(), 2U);
  EXPECT_TRUE(got[0].truncated);
  EXPECT_EQ(contents[0],
            std::vector<std::byte>(oversize.begin(), oversize.begin() + kMaxDatagramBytes));
  EXPECT_FALSE(got[1].truncated);
  EXPECT_EQ(contents[1], normal);
  EXPECT_EQ(receiver.counters().datagrams_truncated, 1U);
  EXPECT_EQ(receiver.counters().bytes_received, kMaxDatagramBytes + kEspduBytes);
}

TEST_F(LoopbackMulticast, SendErrorsAreCountedNotThrown) {
  Transport sender(multicast(own_port(11), own_group(11)));
  const std::vector<std::byte> too_big(70'000);  // more than a UDP datagram can hold
  const std::vector<std::byte> fine = numbered(0);

  // alone: the error comes back as a value
  EXPECT_EQ(sender.send(too_big), std::errc::message_size);
  EXPECT_EQ(sender.counters().send_errors, 1U);
  EXPECT_EQ(sender.counters().datagrams_sent, 0U);

  // inside a batch: the others still go
  const std::vector<std::span<const std::byte>> batch{fine, too_big, fine};
  EXPECT_EQ(sender.send_batch(batch), std::errc::message_size);
  EXPECT_EQ(sender.counters().send_errors, 2U);
  EXPECT_EQ(sender.counters().datagrams_sent, 2U);
  EXPECT_EQ(collect(sender, 2), std::vector<std::uint32_t>({0, 0}));
}

// net.core.rmem_max: the most SO_RCVBUF grants without SO_RCVBUFFORCE.
std::size_t rmem_max_bytes() {
  std::ifstream file("/proc/sys/net/core/rmem_max");
  std::size_t bytes = 0;
  file >> bytes;
  return bytes;
}

TEST_F(LoopbackMulticast, SocketOptionsAreSet) {
  // above rmem_max, so that only SO_RCVBUFFORCE can grant it
  const std::size_t kRequested = rmem_max_bytes() + (1 << 20);
  TransportSettings settings = multicast(own_port(12), own_group(12));
  settings.receive_buffer_bytes = kRequested;
  Transport transport(settings);
  Transport sharing(settings);  // the port in use is no error

  // Linux's defaults are TTL 1 and no interface, so these values were set on the sending socket
  const int send_fd = transport.native_send_handle();
  EXPECT_EQ(int_option(send_fd, IPPROTO_IP, IP_MULTICAST_TTL), 0);
  EXPECT_EQ(ipv4_option(transport, IP_MULTICAST_IF), "127.0.0.1");
  EXPECT_EQ(int_option(send_fd, IPPROTO_IP, IP_MULTICAST_LOOP), 1);
  EXPECT_EQ(int_option(transport, IPPROTO_IP, IP_MULTICAST_ALL), 0);
  EXPECT_EQ(int_option(transport, SOL_SOCKET, SO_REUSEADDR), 1);
  EXPECT_EQ(int_option(transport, SOL_SOCKET, SO_RXQ_OVFL), 1);
  EXPECT_EQ(int_option(transport, SOL_SOCKET, SO_TIMESTAMPNS), 1);

  // bound to the group address and port
  sockaddr_in local{};
  socklen_t size = sizeof local;
  ASSERT_EQ(getsockname(transport.native_handle(), reinterpret_cast<sockaddr*>(&local), &size), 0);
  EXPECT_EQ(std::string(inet_ntoa(local.sin_addr)), own_group(12));
  EXPECT_EQ(ntohs(local.sin_port), own_port(12));

  // the buffer granted is what getsockopt says; as root SO_RCVBUFFORCE gets the full request,
  // which Linux doubles (socket(7))
  EXPECT_EQ(transport.receive_buffer_bytes_granted(),
            static_cast<std::size_t>(int_option(transport, SOL_SOCKET, SO_RCVBUF)));
  if (geteuid() == 0) {
    EXPECT_EQ(transport.receive_buffer_bytes_granted(), 2 * kRequested);
  }
}

TEST_F(LoopbackMulticast, InterfaceMayBeNamed) {
  TransportSettings settings = multicast(own_port(14), own_group(14));
  settings.interface = "lo";
  Transport transport(settings);
  EXPECT_EQ(transport.interface_address().to_string(), "127.0.0.1");
  EXPECT_EQ(ipv4_option(transport, IP_MULTICAST_IF), "127.0.0.1");
  ASSERT_FALSE(transport.send(numbered(5)));
  EXPECT_EQ(collect(transport, 1), sequences(5, 1));
}

TEST_F(LoopbackMulticast, WaitReadableTimesOutThenWakes) {
  constexpr auto kTimeout = 30ms;
  Transport transport(multicast(own_port(15), own_group(15)));

  // nothing waiting: false, after no less than the timeout; a negative timeout does not block
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(transport.wait_readable(kTimeout));
  EXPECT_GE(std::chrono::steady_clock::now() - start, kTimeout);
  EXPECT_FALSE(transport.wait_readable(-1s));
  EXPECT_TRUE(transport.receive_batch().empty());

  // a datagram waiting: true
  ASSERT_FALSE(transport.send(numbered(0)));
  EXPECT_TRUE(transport.wait_readable(kWait));
  EXPECT_EQ(transport.receive_batch().size(), 1U);
}

// The error message of the transport these settings make; empty when none is thrown.
std::string error_of(const TransportSettings& settings) {
  try {
    Transport transport(settings);
  } catch (const TransportError& error) {
    return error.what();
  }
  return {};
}

TEST(TransportValidation, BadSettingsHaveClearMessages) {
  const TransportSettings good = multicast(own_port(16), own_group(16));
  ASSERT_EQ(error_of(good), "");

  // (settings, what the message must say)
  std::vector<std::pair<TransportSettings, std::string>> cases;
  const auto add = [&](auto change, const std::string& expected) {
    TransportSettings settings = good;
    change(settings);
    cases.emplace_back(settings, expected);
  };
  add([](auto& s) { s.group = "10.1.2.3"; }, "'10.1.2.3' is not a multicast address (224.0.0.0/4)");
  add([](auto& s) { s.group = "240.0.0.1"; }, "'240.0.0.1' is not a multicast address");
  add([](auto& s) { s.group = "239.1.2"; }, "group '239.1.2' is not an IPv4 address");
  add([](auto& s) { s.interface = "10.255.255.254"; },
      "interface '10.255.255.254' is neither an IPv4 address nor the name of a local interface");
  add([](auto& s) { s.interface = "nosuch0"; }, "lo 127.0.0.1");
  add([](auto& s) { s.port = 0; }, "port 0 is out of range (1 to 65535)");
  add([](auto& s) { s.port = 65536; }, "port 65536 is out of range");
  add([](auto& s) { s.ttl = 256; }, "ttl 256 is out of range (0 to 255)");
  add([](auto& s) { s.receive_buffer_bytes = 0; }, "receive buffer of 0 bytes is out of range");
  add([](auto& s) { s.mode = TransportMode::unicast; }, "unicast mode needs at least one peer");
  for (const std::string& peer :
       std::vector<std::string>{"127.0.0.1", "127.0.0.1:0", "127.0.0.1:65536", "localhost:3000",
                                "127.0.0.1:30x", ":3000", "127.0.0.1:"}) {
    add(
        [&](auto& s) {
          s.mode = TransportMode::unicast;
          s.peers = {("127.0.0.1:" + std::to_string(own_port(17))), peer};
        },
        "peer '" + peer + "' is not host:port");
  }
  add(
      [](auto& s) {
        s.mode = TransportMode::unicast;
        s.peers = {(own_group(16) + ":" + std::to_string(own_port(16)))};
      },
      "peer '" + own_group(16) + ":" + std::to_string(own_port(16)) +
          "' is a multicast address: use the multicast mode");

  for (const auto& [settings, expected] : cases) {
    const std::string message = error_of(settings);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "message: '" << message << "', expected it to contain '" << expected << "'";
  }
}

}  // namespace
}  // namespace disnode::node
