#pragma once
// The node's datagram transport over UDP (Boost.Asio) for multicast, broadcast or unicast peers:
// one socket receives on the exercise's port, with a batched, allocation-free receive path (Linux
// recvmmsg) that counts what the kernel dropped; another sends from a port of its own, so that the
// node knows its own datagrams by their source. docs/network.md lists every socket option and why
// it is set.

#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address_v4.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <ctime>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "dynamics/error.hpp"
#include "node/net/transport_settings.hpp"

namespace disnode::node {

// The largest DIS PDU (IEEE 1278.1 MAX_PDU_SIZE_OCTETS); longer datagrams are truncated.
inline constexpr std::size_t kMaxDatagramBytes = 8192;

// Datagrams read (or written) per recvmmsg (sendmmsg) call.
inline constexpr std::size_t kBatchDatagrams = 64;

// Running totals since the transport was opened.
struct TransportCounters {
  std::uint64_t datagrams_sent = 0;       // one per destination (each unicast peer counts)
  std::uint64_t bytes_sent = 0;           // UDP payload bytes
  std::uint64_t send_errors = 0;          // datagrams the kernel refused
  std::uint64_t datagrams_received = 0;   // including truncated ones
  std::uint64_t bytes_received = 0;       // UDP payload bytes kept (at most kMaxDatagramBytes each)
  std::uint64_t datagrams_truncated = 0;  // longer than kMaxDatagramBytes
  std::uint64_t datagrams_dropped = 0;    // lost in the socket buffer, as the kernel counts them
  std::uint64_t receive_errors = 0;       // recvmmsg failures other than "nothing waiting"
};

// One received datagram; the views stay valid until the next receive on the same transport.
struct Datagram {
  std::span<const std::byte> bytes;
  boost::asio::ip::udp::endpoint source;
  std::chrono::system_clock::time_point received_at;  // kernel receive time (UNIX clock)
  bool truncated = false;
};

class Transport {
 public:
  // Validates the settings and opens, configures and binds the socket on `io`, the event loop
  // whose handlers await its readiness; throws TransportError.
  Transport(boost::asio::io_context& io, const TransportSettings& settings);

  // The same on an event loop of the transport's own, for programs and tests that read the
  // socket synchronously (wait_readable, receive_batch) rather than on an event loop.
  explicit Transport(const TransportSettings& settings);

  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // Sends one datagram to the group, the broadcast address or every peer from the sending
  // socket (its own port on the interface's address), never blocking: a
  // datagram the kernel refuses (a full socket buffer: EAGAIN; a full device queue: ENOBUFS) is
  // counted in send_errors and the last error returned, never thrown.
  std::error_code send(std::span<const std::byte> datagram);

  // Sends several datagrams (sendmmsg, kBatchDatagrams per call) to every destination, never
  // blocking; errors are counted and the last one returned.
  std::error_code send_batch(std::span<const std::span<const std::byte>> datagrams);

  // Sends one datagram to another multicast group (an IPv4 address in host order) on the port,
  // as send() does to the exercise's.
  std::error_code send_to(std::span<const std::byte> datagram, std::uint32_t group);

  // Joins a multicast group (host order) on the interface, and leaves it: for a transport opened
  // with more_groups. A socket holds at most membership_limit() groups (the kernel's
  // net.ipv4.igmp_max_memberships), so past that the transport opens another receiving socket.
  // The kernel's refusal of a membership is returned; a socket that cannot be opened is a
  // TransportError. Joining a group held, or leaving one not held, does nothing.
  std::error_code join(std::uint32_t group);
  std::error_code leave(std::uint32_t group);
  // Groups joined by join() and held now.
  std::size_t groups_held() const { return memberships_.size(); }
  // Receiving sockets open (1 + those opened for more groups).
  std::size_t receiving_sockets() const { return receivers_.size(); }
  // Groups one socket holds at most, as the kernel says (20 unless changed).
  std::size_t membership_limit() const { return membership_limit_; }

  // Reads what is waiting, at most max_datagrams (capped at kBatchDatagrams), with one
  // non-blocking recvmmsg on one receiving socket; empty when nothing is waiting there. A batch
  // shorter than asked for emptied that socket: the next call reads the next one.
  std::span<const Datagram> receive_batch(std::size_t max_datagrams = kBatchDatagrams);

  // Calls on_datagram(const Datagram&) for each waiting datagram, batch by batch, until the
  // socket is empty or max_datagrams were read; returns how many were read.
  template <typename OnDatagram>
  std::size_t receive_all(OnDatagram&& on_datagram, std::size_t max_datagrams);

  // Blocks until a datagram is waiting (true) or the timeout or a signal ends the wait (false):
  // for synchronous readers; on an event loop, async_wait_readable.
  bool wait_readable(std::chrono::nanoseconds timeout);

  // Blocks until the sending socket takes datagrams again (true) or the timeout or a signal
  // ends the wait (false): for the last PDUs of a node, which must not be lost to a full buffer.
  bool wait_writable(std::chrono::nanoseconds timeout);

  // Calls handler(const boost::system::error_code&) on the event loop once a datagram is waiting
  // (without reading it); cancel() ends the wait with operation_aborted.
  template <typename Handler>
  void async_wait_readable(Handler&& handler) {
    readiness_.async_wait(boost::asio::posix::stream_descriptor::wait_read,
                          std::forward<Handler>(handler));
  }

  // Cancels a pending async_wait_readable.
  void cancel() { readiness_.cancel(); }

  // Where this transport's datagrams come from: the sending socket's address and port.
  const boost::asio::ip::udp::endpoint& sender() const { return sender_; }

  // Whether a received datagram is one this transport sent (heard back through the group, the
  // broadcast or a peer list naming this host).
  bool is_own(const Datagram& datagram) const { return datagram.source == sender_; }

  // Reads the kernel's drop counter directly (SO_MEMINFO), catching drops that came after the
  // last datagram received; one syscall, for summaries.
  void update_drop_count();

  // Running totals.
  const TransportCounters& counters() const { return counters_; }

  // The socket receive buffer the kernel granted, as getsockopt(SO_RCVBUF) reports it (Linux
  // doubles the request to cover its bookkeeping).
  std::size_t receive_buffer_bytes_granted() const { return receive_buffer_bytes_granted_; }

  // The IPv4 address of the interface in use (resolved from a name if one was given).
  boost::asio::ip::address_v4 interface_address() const { return interface_address_; }

  // The receiving socket's file descriptor, for poll loops and getsockopt.
  int native_handle() { return socket_.native_handle(); }
  // The sending socket's file descriptor, for getsockopt.
  int native_send_handle() { return send_socket_.native_handle(); }

 private:
  Transport(std::unique_ptr<boost::asio::io_context> own_io, const TransportSettings& settings);

  // the steps of opening: where datagrams go and which address the socket binds; the receiving
  // socket and its options; its bind and the group membership; the sending socket; the
  // preallocated message headers
  struct Addresses;
  Addresses plan_addresses(const TransportSettings& settings);
  void open_socket(boost::asio::ip::udp::socket& socket, const TransportSettings& settings);
  // watches a receiving socket's readiness and reads it in turn with the others
  void add_receiver(boost::asio::ip::udp::socket& socket);
  void bind_and_join(const TransportSettings& settings, const Addresses& addresses);
  void open_sender(const TransportSettings& settings, const Addresses& addresses);
  void prepare_messages();

  // adds receiver k's cumulative kernel drop count (wrapping u32) to the counters
  void note_kernel_drops(std::size_t k, std::uint32_t kernel_drops);

  // room for the SCM_TIMESTAMPNS and SO_RXQ_OVFL control messages of one datagram
  struct alignas(cmsghdr) ControlBuffer {
    std::array<std::byte, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))> bytes;
  };

  std::unique_ptr<boost::asio::io_context> own_io_;  // only when no event loop was given
  boost::asio::ip::udp::socket socket_;              // receives
  boost::asio::ip::udp::socket send_socket_;         // sends, bound to interface:ephemeral port
  boost::asio::ip::udp::endpoint sender_;            // send_socket_'s local address and port
  boost::asio::ip::address_v4 interface_address_;
  std::vector<sockaddr_in> destinations_;
  std::size_t receive_buffer_bytes_granted_ = 0;
  TransportCounters counters_;

  // every receiving socket (socket_ first, then those opened for more groups), the groups each
  // holds and the kernel's drop count each had; an epoll instance of them all, readable when one
  // of them is; where receive_batch reads next
  TransportSettings settings_;
  std::vector<boost::asio::ip::udp::socket*> receivers_;
  std::vector<std::unique_ptr<boost::asio::ip::udp::socket>> more_receivers_;
  std::vector<std::size_t> receiver_groups_;
  std::vector<std::uint32_t> kernel_drops_seen_;
  std::vector<std::pair<std::uint32_t, std::size_t>> memberships_;  // group, receiver; sorted
  std::size_t membership_limit_ = 20;
  boost::asio::posix::stream_descriptor readiness_;
  std::size_t next_receiver_ = 0;

  // receive path, preallocated: kBatchDatagrams buffers of kMaxDatagramBytes
  std::vector<std::byte> receive_storage_;
  std::array<mmsghdr, kBatchDatagrams> receive_headers_{};
  std::array<iovec, kBatchDatagrams> receive_iovecs_{};
  std::array<ControlBuffer, kBatchDatagrams> receive_controls_{};
  std::array<Datagram, kBatchDatagrams> received_{};

  // send path: one message per (datagram, destination) pair
  std::array<mmsghdr, kBatchDatagrams> send_headers_{};
  std::array<iovec, kBatchDatagrams> send_iovecs_{};
};

template <typename OnDatagram>
std::size_t Transport::receive_all(OnDatagram&& on_datagram, std::size_t max_datagrams) {
  std::size_t read = 0, empty = 0;
  while (read < max_datagrams && empty < receivers_.size()) {
    // a short batch means that socket is empty (receive_batch goes on to the next): no need for
    // a call that only says so; done when every one was
    const std::size_t wanted = std::min(max_datagrams - read, kBatchDatagrams);
    std::span<const Datagram> batch = receive_batch(wanted);
    for (const Datagram& datagram : batch) on_datagram(datagram);
    read += batch.size();
    empty = batch.size() < wanted ? empty + 1 : 0;
  }
  return read;
}

}  // namespace disnode::node
