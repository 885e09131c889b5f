// A node's frames and summary, driven directly (no event loop): summary.json is strict JSON
// whatever peers report, and what it counts matches what was sent to it. Loopback only:
// interface 127.0.0.1, TTL 0.

#include "node/node.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pdu/timestamp.hpp"

namespace disnode::node {
namespace {

constexpr double kT0 = 1.8e9;
constexpr auto kWait = std::chrono::milliseconds(500);

TEST(NodeSummary, IsStrictJsonWhenAPeerReportsAbsurdLocations) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("disnode_node_summary_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  config::Exercise exercise;  // no aircraft of its own: a listener
  exercise.network.group = "239.77.4.1";
  exercise.network.port = 23230;
  exercise.network.site = 1;
  boost::asio::io_context io;
  NodeOptions options;
  options.log_dir = dir;
  Node node(io, exercise, options);
  TransportSettings settings;
  settings.group = "239.77.4.1";
  settings.port = 23230;
  settings.receive_buffer_bytes = 1;  // it hears itself on lo: drop that cheaply
  Transport sender(settings);

  // two reports of one entity, 1e308 m one way and then the other: the error overflows
  node.frame(kT0);
  for (const double x : {1e308, -1e308}) {
    pdu::EntityState pdu;
    pdu.entity_id = {2, 1, 7};
    pdu.location_ecef_m = {x, 0.0, 0.0};
    pdu.marking.assign("\x1b[2JBAD");
    pdu.header.timestamp =
        pdu::encode_timestamp(kT0 + (x > 0 ? 0.0 : 1.0), pdu::TimeReference::absolute);
    std::vector<std::byte> bytes(pdu::kEntityStateSize);
    pdu::encode_entity_state(pdu, bytes);
    ASSERT_FALSE(sender.send(bytes));
    ASSERT_TRUE(node.transport().wait_readable(kWait));
    node.frame(kT0 + (x > 0 ? 0.5 : 1.0));
  }
  node.finish(kT0 + 1.0);

  // nlohmann's parser takes no NaN, Infinity or bare control characters
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  std::filesystem::remove_all(dir);
  ASSERT_EQ(summary["pdus_received"], 2);
  ASSERT_EQ(summary["remote"].size(), 1u);
  const nlohmann::json& error = summary["remote"][0]["dr_error"];
  EXPECT_EQ(error["samples"], 1);
  EXPECT_TRUE(error["position_rms_m"].is_null()) << error.dump();
  EXPECT_TRUE(error["position_max_m"].is_null()) << error.dump();
  EXPECT_EQ(summary["remote"][0]["marking"], "\x1b[2JBAD");  // escaped in the file, as JSON
}

}  // namespace
}  // namespace disnode::node
