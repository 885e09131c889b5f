#pragma once
// IPv4 addresses and ports as users write them ("a.b.c.d:port": unicast peers, the web seat's
// address) and as pcap records hold them (Ipv4Endpoint).

#include <boost/asio/ip/udp.hpp>
#include <optional>
#include <string_view>

#include "node/net/pcap.hpp"

namespace disnode::node {

// "a.b.c.d:port", a numeric IPv4 address and a port in 1..65535, split as
// config::split_host_port splits it; nullopt for anything else (no port, port 0 or 65536, an
// empty host, a name, an IPv6 address, other characters).
std::optional<boost::asio::ip::udp::endpoint> parse_ipv4_endpoint(std::string_view text);

// An IPv4 endpoint as a pcap record holds it.
Ipv4Endpoint to_ipv4_endpoint(const boost::asio::ip::udp::endpoint& endpoint);

}  // namespace disnode::node
