// Tests of node/net/address.hpp: "a.b.c.d:port" as users write it, refused for anything else,
// and endpoints as pcap records hold them.

#include "node/net/address.hpp"

#include <gtest/gtest.h>

#include <string>

namespace disnode::node {
namespace {

using boost::asio::ip::make_address_v4;
using boost::asio::ip::udp;

TEST(ParseIpv4Endpoint, ReadsANumericAddressAndAPort) {
  EXPECT_EQ(parse_ipv4_endpoint("127.0.0.1:3000"),
            udp::endpoint(make_address_v4("127.0.0.1"), 3000));
  EXPECT_EQ(parse_ipv4_endpoint("0.0.0.0:1"), udp::endpoint(make_address_v4("0.0.0.0"), 1));
  EXPECT_EQ(parse_ipv4_endpoint("255.255.255.255:65535"),
            udp::endpoint(make_address_v4("255.255.255.255"), 65535));
  EXPECT_EQ(parse_ipv4_endpoint("239.1.2.3:0080"), udp::endpoint(make_address_v4("239.1.2.3"), 80));
}

TEST(ParseIpv4Endpoint, RefusesEverythingElse) {
  for (const std::string bad : {"",
                                ":",
                                "127.0.0.1",
                                "127.0.0.1:",
                                ":3000",
                                "127.0.0.1:0",
                                "127.0.0.1:65536",
                                "127.0.0.1:99999999999",
                                "127.0.0.1:-5",
                                "127.0.0.1:+80",
                                "127.0.0.1:30x",
                                "127.0.0.1: 80",
                                " 127.0.0.1:80",
                                "localhost:3000",
                                "1.2.3:80",
                                "256.1.1.1:80",
                                "::1:80",
                                "[::1]:80",
                                "127.0.0.1:80:90",
                                "garbage"}) {
    EXPECT_EQ(parse_ipv4_endpoint(bad), std::nullopt) << "'" << bad << "'";
  }
}

TEST(ToIpv4Endpoint, KeepsTheAddressInWireOrderAndThePort) {
  EXPECT_EQ(to_ipv4_endpoint(udp::endpoint(make_address_v4("10.1.2.3"), 65535)),
            (Ipv4Endpoint{{10, 1, 2, 3}, 65535}));
  EXPECT_EQ(to_string(to_ipv4_endpoint(udp::endpoint(make_address_v4("239.1.2.3"), 3000))),
            "239.1.2.3:3000");
}

}  // namespace
}  // namespace disnode::node
