#include "node/net/address.hpp"

#include <string>

#include "config/text.hpp"

namespace disnode::node {

std::optional<boost::asio::ip::udp::endpoint> parse_ipv4_endpoint(std::string_view text) {
  const std::optional<config::HostPort> split = config::split_host_port(text);
  if (!split) return std::nullopt;
  boost::system::error_code ec;
  const boost::asio::ip::address_v4 address =
      boost::asio::ip::make_address_v4(std::string(split->host), ec);
  if (ec) return std::nullopt;
  return boost::asio::ip::udp::endpoint(address, split->port);
}

Ipv4Endpoint to_ipv4_endpoint(const boost::asio::ip::udp::endpoint& endpoint) {
  const auto bytes = endpoint.address().to_v4().to_bytes();
  return {{bytes[0], bytes[1], bytes[2], bytes[3]}, endpoint.port()};
}

}  // namespace disnode::node
