#pragma once
// How a node's sockets reach the others: the transport keys of the exercise file's [network]
// table, the --group, --port, --interface and --ttl options of the commands that listen or send,
// and what node/net/transport.hpp opens. Addresses stay text: the transport checks them against
// the operating system.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace disnode::config {

// Where datagrams go and come from.
enum class TransportMode : std::uint8_t {
  multicast,  // to and from `group`, joined on `interface`
  broadcast,  // to and from the broadcast address of `interface` (127.255.255.255 on lo)
  unicast,    // to each of `peers`, from anyone, on `interface`:`port`
};

// Each mode's name in the exercise file's [network] mode.
inline constexpr std::array<std::pair<std::string_view, TransportMode>, 3> kTransportModeNames = {
    {{"multicast", TransportMode::multicast},
     {"broadcast", TransportMode::broadcast},
     {"unicast", TransportMode::unicast}}};

// Transport settings; the defaults are the DIS example exercise on loopback.
struct TransportSettings {
  TransportMode mode = TransportMode::multicast;
  std::string group = "239.1.2.3";  // multicast only: an address in 224.0.0.0/4
  int port = 3000;                  // 1..65535, received on; shared with other nodes (SO_REUSEADDR)
  std::string interface = "127.0.0.1";  // an IPv4 address of a local interface, or its name
  int ttl = 0;                          // multicast hops, 0..255; 0 keeps datagrams on this host
  bool loop = true;  // multicast: IP_MULTICAST_LOOP; no effect on lo, which delivers to all anyway
  std::vector<std::string>
      peers;  // unicast only: "a.b.c.d:port" numeric IPv4 (node/net/address.hpp)
  std::size_t receive_buffer_bytes = std::size_t{4} << 20;  // SO_RCVBUF request
  // multicast: groups besides `group` will be joined (area of interest), so the receiving
  // sockets bind the port on every address and take the datagrams of the groups they joined
  bool more_groups = false;
};

}  // namespace disnode::config
