#include "node/net/transport.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <linux/sock_diag.h>
#include <poll.h>
#include <sys/epoll.h>

#include <boost/asio/ip/multicast.hpp>
#include <cerrno>
#include <climits>
#include <cstring>
#include <fstream>
#include <optional>

#include "node/net/address.hpp"

namespace disnode::node {

namespace {

namespace asio = boost::asio;
using asio::ip::address_v4;
using asio::ip::udp;

// One IPv4 address of a local interface.
struct LocalInterface {
  std::string name;
  address_v4 address;
  address_v4 netmask;
};

std::error_code last_errno() {
  return {errno, std::system_category()};
}

// Throws a TransportError "what: reason" when ec holds an error.
void check(const boost::system::error_code& ec, const std::string& what) {
  if (ec) throw TransportError(what + ": " + ec.message());
}

// Sets an integer socket option the Asio option types do not cover.
void set_native_option(int fd, int level, int name, int value, const std::string& what) {
  if (setsockopt(fd, level, name, &value, sizeof value) != 0) {
    throw TransportError("cannot set " + what + ": " + last_errno().message());
  }
}

std::optional<address_v4> parse_ipv4(const std::string& text) {
  boost::system::error_code ec;
  const address_v4 address = asio::ip::make_address_v4(text, ec);
  if (ec) return std::nullopt;
  return address;
}

// Every IPv4 address of every local interface (getifaddrs).
std::vector<LocalInterface> local_interfaces() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) {
    throw TransportError("cannot list the local interfaces: " + last_errno().message());
  }
  std::vector<LocalInterface> found;
  for (const ifaddrs* entry = list; entry != nullptr; entry = entry->ifa_next) {
    if (entry->ifa_addr == nullptr || entry->ifa_addr->sa_family != AF_INET) continue;
    sockaddr_in address{};
    sockaddr_in netmask{};
    std::memcpy(&address, entry->ifa_addr, sizeof address);
    if (entry->ifa_netmask != nullptr) std::memcpy(&netmask, entry->ifa_netmask, sizeof netmask);
    found.push_back({entry->ifa_name, address_v4(ntohl(address.sin_addr.s_addr)),
                     address_v4(ntohl(netmask.sin_addr.s_addr))});
  }
  freeifaddrs(list);
  return found;
}

// The local interface named by an IPv4 address or an interface name; throws when none matches.
LocalInterface resolve_interface(const std::string& wanted) {
  const std::vector<LocalInterface> interfaces = local_interfaces();
  const std::optional<address_v4> wanted_address = parse_ipv4(wanted);
  for (const LocalInterface& candidate : interfaces) {
    if (wanted_address ? candidate.address == *wanted_address : candidate.name == wanted) {
      return candidate;
    }
  }
  std::string known;
  for (const LocalInterface& candidate : interfaces) {
    known += (known.empty() ? "" : ", ") + candidate.name + " " + candidate.address.to_string();
  }
  throw TransportError(
      "interface '" + wanted +
      "' is neither an IPv4 address nor the name of a local interface (local: " + known + ")");
}

void validate_port(int port, const std::string& what) {
  if (port < 1 || port > 65535) {
    throw TransportError(what + " " + std::to_string(port) + " is out of range (1 to 65535)");
  }
}

sockaddr_in make_sockaddr(address_v4 address, int port) {
  sockaddr_in result{};
  result.sin_family = AF_INET;
  result.sin_port = htons(static_cast<std::uint16_t>(port));
  result.sin_addr.s_addr = htonl(address.to_uint());
  return result;
}

// A unicast peer "a.b.c.d:port"; throws when the text is anything else.
sockaddr_in parse_peer(const std::string& text) {
  const std::optional<udp::endpoint> peer = parse_ipv4_endpoint(text);
  if (!peer) {
    throw TransportError("peer '" + text +
                         "' is not host:port with a numeric IPv4 host and a port from 1 to 65535");
  }
  // a group address here would leave by the default route, not the interface: refuse it
  if (peer->address().is_multicast()) {
    throw TransportError("peer '" + text + "' is a multicast address: use the multicast mode");
  }
  return make_sockaddr(peer->address().to_v4(), peer->port());
}

// Whether fd became ready for `events` (POLLIN, POLLOUT) within the timeout.
bool wait_for(int fd, short events, std::chrono::nanoseconds timeout) {
  const auto wait = std::max(timeout, std::chrono::nanoseconds::zero());
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(wait);
  const timespec limit{static_cast<time_t>(seconds.count()),
                       static_cast<long>((wait - seconds).count())};
  pollfd descriptor{fd, events, 0};
  return ppoll(&descriptor, 1, &limit, nullptr) > 0 && (descriptor.revents & events) != 0;
}

// Groups one socket may join: net.ipv4.igmp_max_memberships (of this network namespace), or
// the kernel's default when it cannot be read.
std::size_t kernel_membership_limit() {
  std::ifstream file("/proc/sys/net/ipv4/igmp_max_memberships");
  std::size_t limit = 0;
  return file >> limit && limit > 0 ? limit : 20;
}

std::chrono::system_clock::time_point to_time_point(const timespec& time) {
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(
          std::chrono::seconds(time.tv_sec) + std::chrono::nanoseconds(time.tv_nsec)));
}

}  // namespace

// Where the datagrams of one transport go, and what it binds and joins.
struct Transport::Addresses {
  LocalInterface interface;
  address_v4 bind_address{};  // the group (or broadcast) address keeps other traffic out
  address_v4 group{};         // multicast only
};

Transport::Transport(asio::io_context& io, const TransportSettings& settings)
    : socket_(io), send_socket_(io), settings_(settings), readiness_(io) {
  const Addresses addresses = plan_addresses(settings);
  open_socket(socket_, settings);
  bind_and_join(settings, addresses);
  open_sender(settings, addresses);
  prepare_messages();

  // readiness: an epoll instance of the receiving sockets (one, until more groups need more)
  const int epoll = epoll_create1(EPOLL_CLOEXEC);
  if (epoll < 0) throw TransportError("cannot create an epoll instance: " + last_errno().message());
  readiness_.assign(epoll);
  add_receiver(socket_);
  if (settings.mode == TransportMode::multicast) receiver_groups_[0] = 1;  // the exercise's
  if (settings.more_groups) membership_limit_ = kernel_membership_limit();
}

Transport::Transport(const TransportSettings& settings)
    : Transport(std::make_unique<asio::io_context>(), settings) {}

Transport::Transport(std::unique_ptr<asio::io_context> own_io, const TransportSettings& settings)
    : Transport(*own_io, settings) {
  own_io_ = std::move(own_io);
}

Transport::Addresses Transport::plan_addresses(const TransportSettings& settings) {
  // settings every mode uses
  validate_port(settings.port, "port");
  if (settings.ttl < 0 || settings.ttl > 255) {
    throw TransportError("ttl " + std::to_string(settings.ttl) + " is out of range (0 to 255)");
  }
  if (settings.receive_buffer_bytes < 1 || settings.receive_buffer_bytes > INT_MAX) {
    throw TransportError("receive buffer of " + std::to_string(settings.receive_buffer_bytes) +
                         " bytes is out of range (1 to " + std::to_string(INT_MAX) + ")");
  }
  Addresses a{.interface = resolve_interface(settings.interface)};
  interface_address_ = a.interface.address;

  switch (settings.mode) {
    case TransportMode::multicast: {
      const std::optional<address_v4> parsed = parse_ipv4(settings.group);
      if (!parsed) {
        throw TransportError("multicast group '" + settings.group + "' is not an IPv4 address");
      }
      if (!parsed->is_multicast()) {
        throw TransportError("multicast group '" + settings.group +
                             "' is not a multicast address (224.0.0.0/4)");
      }
      a.group = *parsed;
      a.bind_address = a.group;
      destinations_.push_back(make_sockaddr(a.group, settings.port));
      break;
    }
    case TransportMode::broadcast: {
      // the directed broadcast address of the interface: 127.255.255.255 on lo (127.0.0.1/8)
      a.bind_address = address_v4(a.interface.address.to_uint() | ~a.interface.netmask.to_uint());
      destinations_.push_back(make_sockaddr(a.bind_address, settings.port));
      break;
    }
    case TransportMode::unicast: {
      if (settings.peers.empty()) throw TransportError("unicast mode needs at least one peer");
      for (const std::string& peer : settings.peers) destinations_.push_back(parse_peer(peer));
      a.bind_address = a.interface.address;
      break;
    }
  }
  return a;
}

void Transport::open_socket(udp::socket& socket, const TransportSettings& settings) {
  // the socket, shareable by several nodes on one host
  boost::system::error_code ec;
  socket.open(udp::v4(), ec);
  check(ec, "cannot open a UDP socket");
  const int fd = socket.native_handle();
  socket.set_option(udp::socket::reuse_address(true), ec);
  check(ec, "cannot set SO_REUSEADDR");

  // a receive buffer for bursts: SO_RCVBUFFORCE passes net.core.rmem_max (needs CAP_NET_ADMIN)
  const int buffer_bytes = static_cast<int>(settings.receive_buffer_bytes);
  if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &buffer_bytes, sizeof buffer_bytes) != 0) {
    socket.set_option(udp::socket::receive_buffer_size(buffer_bytes), ec);
    check(ec, "cannot set SO_RCVBUF");
  }
  // read natively: Asio halves SO_RCVBUF on Linux to hide the kernel's doubling
  int granted_bytes = 0;
  socklen_t granted_size = sizeof granted_bytes;
  if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &granted_bytes, &granted_size) != 0) {
    throw TransportError("cannot read SO_RCVBUF: " + last_errno().message());
  }
  receive_buffer_bytes_granted_ = static_cast<std::size_t>(granted_bytes);

  // per-datagram kernel drop counter and receive time, as control messages
  set_native_option(fd, SOL_SOCKET, SO_RXQ_OVFL, 1, "SO_RXQ_OVFL");
  set_native_option(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1, "SO_TIMESTAMPNS");

  // only the groups this socket joined, not every group joined on this port by anyone
  if (settings.mode == TransportMode::multicast) {
    set_native_option(fd, IPPROTO_IP, IP_MULTICAST_ALL, 0, "IP_MULTICAST_ALL");
  }
}

void Transport::add_receiver(udp::socket& socket) {
  epoll_event event{};
  event.events = EPOLLIN;
  if (epoll_ctl(readiness_.native_handle(), EPOLL_CTL_ADD, socket.native_handle(), &event) != 0) {
    throw TransportError("cannot watch a receiving socket (epoll): " + last_errno().message());
  }
  receivers_.push_back(&socket);
  receiver_groups_.push_back(0);
  kernel_drops_seen_.push_back(0);
}

void Transport::bind_and_join(const TransportSettings& settings, const Addresses& addresses) {
  boost::system::error_code ec;
  // with more groups to come, the port on every address: IP_MULTICAST_ALL off keeps out the
  // groups this socket did not join
  const address_v4 bind_address = settings.more_groups && settings.mode == TransportMode::multicast
                                      ? address_v4::any()
                                      : addresses.bind_address;
  const udp::endpoint local(bind_address, static_cast<std::uint16_t>(settings.port));
  socket_.bind(local, ec);
  check(ec, "cannot bind UDP " + bind_address.to_string() + ":" + std::to_string(settings.port));
  if (settings.mode == TransportMode::multicast) {
    socket_.set_option(
        asio::ip::multicast::join_group(addresses.group, addresses.interface.address), ec);
    check(ec, "cannot join " + addresses.group.to_string() + " on " +
                  addresses.interface.address.to_string());
  }
}

void Transport::open_sender(const TransportSettings& settings, const Addresses& addresses) {
  // a port of its own on the interface's address: the source of every datagram this transport
  // sends, and so how it knows them when they come back
  boost::system::error_code ec;
  send_socket_.open(udp::v4(), ec);
  check(ec, "cannot open a UDP socket");
  send_socket_.bind(udp::endpoint(addresses.interface.address, 0), ec);
  check(ec, "cannot bind UDP " + addresses.interface.address.to_string() + " for sending");
  sender_ = send_socket_.local_endpoint(ec);
  check(ec, "cannot read the sending socket's address");
  if (settings.mode == TransportMode::multicast) {
    send_socket_.set_option(asio::ip::multicast::outbound_interface(addresses.interface.address),
                            ec);
    check(ec, "cannot set IP_MULTICAST_IF to " + addresses.interface.address.to_string());
    send_socket_.set_option(asio::ip::multicast::hops(settings.ttl), ec);
    check(ec, "cannot set IP_MULTICAST_TTL");
    send_socket_.set_option(asio::ip::multicast::enable_loopback(settings.loop), ec);
    check(ec, "cannot set IP_MULTICAST_LOOP");
  }
  if (settings.mode == TransportMode::broadcast) {
    send_socket_.set_option(udp::socket::broadcast(true), ec);
    check(ec, "cannot set SO_BROADCAST");
  }
}

void Transport::prepare_messages() {
  // the message headers point once and for all into preallocated storage
  receive_storage_.resize(kBatchDatagrams * kMaxDatagramBytes);
  for (std::size_t i = 0; i < kBatchDatagrams; ++i) {
    receive_iovecs_[i] = {receive_storage_.data() + i * kMaxDatagramBytes, kMaxDatagramBytes};
    msghdr& header = receive_headers_[i].msg_hdr;
    header.msg_name = received_[i].source.data();
    header.msg_iov = &receive_iovecs_[i];
    header.msg_iovlen = 1;
    header.msg_control = receive_controls_[i].bytes.data();
    send_headers_[i].msg_hdr.msg_iov = &send_iovecs_[i];
    send_headers_[i].msg_hdr.msg_iovlen = 1;
    send_headers_[i].msg_hdr.msg_namelen = sizeof(sockaddr_in);
  }
}

std::error_code Transport::send_to(std::span<const std::byte> datagram, std::uint32_t group) {
  const sockaddr_in to = make_sockaddr(address_v4(group), settings_.port);
  ssize_t sent = 0;
  do {
    sent = sendto(send_socket_.native_handle(), datagram.data(), datagram.size(), MSG_DONTWAIT,
                  reinterpret_cast<const sockaddr*>(&to), sizeof to);
  } while (sent < 0 && errno == EINTR);
  if (sent < 0) {
    ++counters_.send_errors;
    return last_errno();
  }
  ++counters_.datagrams_sent;
  counters_.bytes_sent += static_cast<std::uint64_t>(sent);
  return {};
}

std::error_code Transport::join(std::uint32_t group) {
  const auto at =
      std::lower_bound(memberships_.begin(), memberships_.end(), std::pair(group, std::size_t{0}));
  if (at != memberships_.end() && at->first == group) return {};
  // the first socket with room, or a new one (bound as the first is)
  std::size_t k = 0;
  while (k < receivers_.size() && receiver_groups_[k] >= membership_limit_) ++k;
  if (k == receivers_.size()) {
    auto& socket =
        more_receivers_.emplace_back(std::make_unique<udp::socket>(readiness_.get_executor()));
    open_socket(*socket, settings_);
    boost::system::error_code ec;
    socket->bind(udp::endpoint(address_v4::any(), static_cast<std::uint16_t>(settings_.port)), ec);
    check(ec, "cannot bind UDP 0.0.0.0:" + std::to_string(settings_.port));
    add_receiver(*socket);
  }
  boost::system::error_code ec;
  receivers_[k]->set_option(asio::ip::multicast::join_group(address_v4(group), interface_address_),
                            ec);
  if (ec) return {ec.value(), std::system_category()};
  ++receiver_groups_[k];
  memberships_.insert(
      std::lower_bound(memberships_.begin(), memberships_.end(), std::pair(group, k)),
      std::pair(group, k));
  return {};
}

std::error_code Transport::leave(std::uint32_t group) {
  const auto at =
      std::lower_bound(memberships_.begin(), memberships_.end(), std::pair(group, std::size_t{0}));
  if (at == memberships_.end() || at->first != group) return {};
  const std::size_t k = at->second;
  memberships_.erase(at);
  --receiver_groups_[k];
  boost::system::error_code ec;
  receivers_[k]->set_option(asio::ip::multicast::leave_group(address_v4(group), interface_address_),
                            ec);
  return ec ? std::error_code(ec.value(), std::system_category()) : std::error_code{};
}

std::error_code Transport::send(std::span<const std::byte> datagram) {
  return send_batch(std::span<const std::span<const std::byte>>(&datagram, 1));
}

std::error_code Transport::send_batch(std::span<const std::span<const std::byte>> datagrams) {
  std::error_code last_error;
  const int fd = send_socket_.native_handle();

  // sends the first `count` prepared messages; a failed one is counted and skipped
  const auto flush = [&](std::size_t count) {
    std::size_t done = 0;
    while (done < count) {
      const int sent = sendmmsg(fd, send_headers_.data() + done,
                                static_cast<unsigned>(count - done), MSG_DONTWAIT);
      if (sent < 0) {
        if (errno == EINTR) continue;
        last_error = last_errno();
        ++counters_.send_errors;
        ++done;
        continue;
      }
      for (std::size_t i = done; i < done + static_cast<std::size_t>(sent); ++i) {
        counters_.bytes_sent += send_headers_[i].msg_len;
      }
      counters_.datagrams_sent += static_cast<std::uint64_t>(sent);
      done += static_cast<std::size_t>(sent);
    }
  };

  // one message per (datagram, destination) pair, kBatchDatagrams per call
  std::size_t prepared = 0;
  for (const std::span<const std::byte> datagram : datagrams) {
    for (sockaddr_in& destination : destinations_) {
      send_iovecs_[prepared] = {const_cast<std::byte*>(datagram.data()), datagram.size()};
      send_headers_[prepared].msg_hdr.msg_name = &destination;
      if (++prepared == kBatchDatagrams) {
        flush(prepared);
        prepared = 0;
      }
    }
  }
  flush(prepared);
  return last_error;
}

std::span<const Datagram> Transport::receive_batch(std::size_t max_datagrams) {
  const std::size_t wanted = std::min(max_datagrams, kBatchDatagrams);
  if (wanted == 0) return {};

  // the kernel shrinks these fields on each call: reset them
  for (std::size_t i = 0; i < wanted; ++i) {
    msghdr& header = receive_headers_[i].msg_hdr;
    header.msg_namelen = static_cast<socklen_t>(received_[i].source.capacity());
    header.msg_controllen = sizeof(ControlBuffer);
    header.msg_flags = 0;
  }
  // this receiving socket now; the next one after it once it is empty
  const std::size_t k = next_receiver_;
  int read = 0;
  do {
    read = recvmmsg(receivers_[k]->native_handle(), receive_headers_.data(),
                    static_cast<unsigned>(wanted), MSG_DONTWAIT, nullptr);
  } while (read < 0 && errno == EINTR);
  if (read < 0 || static_cast<std::size_t>(read) < wanted) {
    next_receiver_ = (k + 1) % receivers_.size();
  }
  if (read < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) ++counters_.receive_errors;
    return {};
  }

  // each datagram: its bytes, source, kernel time (or, without one, now) and the kernel's drop
  // count so far
  const auto batch_time = std::chrono::system_clock::now();
  const auto count = static_cast<std::size_t>(read);
  for (std::size_t i = 0; i < count; ++i) {
    msghdr& header = receive_headers_[i].msg_hdr;
    Datagram& datagram = received_[i];
    datagram.source.resize(header.msg_namelen);
    datagram.bytes = {receive_storage_.data() + i * kMaxDatagramBytes, receive_headers_[i].msg_len};
    datagram.truncated = (header.msg_flags & MSG_TRUNC) != 0;
    datagram.received_at = batch_time;
    for (cmsghdr* control = CMSG_FIRSTHDR(&header); control != nullptr;
         control = CMSG_NXTHDR(&header, control)) {
      if (control->cmsg_level != SOL_SOCKET) continue;
      if (control->cmsg_type == SCM_TIMESTAMPNS) {
        timespec time{};
        std::memcpy(&time, CMSG_DATA(control), sizeof time);
        datagram.received_at = to_time_point(time);
      } else if (control->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t kernel_drops = 0;
        std::memcpy(&kernel_drops, CMSG_DATA(control), sizeof kernel_drops);
        note_kernel_drops(k, kernel_drops);
      }
    }
    ++counters_.datagrams_received;
    counters_.bytes_received += datagram.bytes.size();
    if (datagram.truncated) ++counters_.datagrams_truncated;
  }
  return {received_.data(), count};
}

bool Transport::wait_readable(std::chrono::nanoseconds timeout) {
  return wait_for(readiness_.native_handle(), POLLIN, timeout);
}

bool Transport::wait_writable(std::chrono::nanoseconds timeout) {
  return wait_for(send_socket_.native_handle(), POLLOUT, timeout);
}

void Transport::update_drop_count() {
  for (std::size_t k = 0; k < receivers_.size(); ++k) {
    std::array<std::uint32_t, SK_MEMINFO_VARS> memory_info{};
    socklen_t size = sizeof memory_info;
    if (getsockopt(receivers_[k]->native_handle(), SOL_SOCKET, SO_MEMINFO, memory_info.data(),
                   &size) == 0 &&
        size > SK_MEMINFO_DROPS * sizeof(std::uint32_t)) {
      note_kernel_drops(k, memory_info[SK_MEMINFO_DROPS]);
    }
  }
}

void Transport::note_kernel_drops(std::size_t k, std::uint32_t kernel_drops) {
  // the count only grows (modulo 2^32); a queued datagram may carry a count older than one
  // already read through SO_MEMINFO, so only a step forward counts
  const auto step = static_cast<std::int32_t>(kernel_drops - kernel_drops_seen_[k]);
  if (step <= 0) return;
  counters_.datagrams_dropped += static_cast<std::uint64_t>(step);
  kernel_drops_seen_[k] = kernel_drops;
}

}  // namespace disnode::node
