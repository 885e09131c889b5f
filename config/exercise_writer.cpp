#include "config/exercise_writer.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include <toml++/toml.h>

#include "config/parse_error.hpp"

namespace disnode::config {

namespace {

// a path the exercise names, made absolute (the text is loaded from elsewhere)
void make_absolute(toml::node* node, const std::filesystem::path& base) {
  if (node == nullptr) return;
  if (auto* text = node->as_string()) {
    const std::filesystem::path given(text->get());
    if (!given.is_absolute()) *text = (base / given).lexically_normal().string();
  }
}

// every key of [network] (docs/exercise-format.md)
toml::table network_table(const NetworkSettings& n) {
  const TransportSettings& t = n.transport;
  const auto mode = std::find_if(kTransportModeNames.begin(), kTransportModeNames.end(),
                                 [&](const auto& m) { return m.second == t.mode; });
  toml::table table;
  table.insert("mode", std::string(mode->first));
  table.insert("group", t.group);
  table.insert("port", static_cast<std::int64_t>(t.port));
  table.insert("interface", t.interface);
  table.insert("ttl", static_cast<std::int64_t>(t.ttl));
  table.insert("loop", t.loop);
  if (!t.peers.empty()) {
    toml::array peers;
    for (const std::string& peer : t.peers) peers.push_back(peer);
    table.insert("peers", std::move(peers));
  }
  table.insert("exercise_id", static_cast<std::int64_t>(n.exercise_id));
  table.insert("site", static_cast<std::int64_t>(n.site));
  table.insert("application", static_cast<std::int64_t>(n.application));
  table.insert("dis_version", static_cast<std::int64_t>(n.dis_version));
  table.insert("entity_limit", static_cast<std::int64_t>(n.entity_limit));
  table.insert("receive_buffer_bytes", static_cast<std::int64_t>(t.receive_buffer_bytes));
  const dyn::SendPolicy& p = n.send_policy;
  table.insert("dr_algorithm", dyn::to_string(p.algorithm));
  table.insert("position_threshold_m", p.position_threshold_m);
  table.insert("orientation_threshold_deg", p.orientation_threshold_deg);
  table.insert("rate_change_threshold_dps", p.rate_change_threshold_dps);
  table.insert("heartbeat_s", p.heartbeat_s);
  table.insert("fixed_rate_hz", p.fixed_rate_hz);
  return table;
}

}  // namespace

std::string rewritten_exercise(const std::filesystem::path& source, const NetworkSettings& network,
                               std::optional<dyn::DrAlgorithm> dr_algorithm) {
  toml::table root;
  try {
    root = toml::parse_file(source.string());
  } catch (const toml::parse_error& e) {
    throw ParseError({source, static_cast<int>(e.source().begin.line)},
                     "invalid TOML: " + std::string(e.description()));
  }

  // the paths, the aircraft's own algorithms
  const std::filesystem::path base = std::filesystem::absolute(source).parent_path();
  if (auto* files = root["exercise"]["aircraft_files"].as_array()) {
    for (toml::node& file : *files) make_absolute(&file, base);
  }
  if (auto* aircraft = root["aircraft"].as_array()) {
    for (toml::node& node : *aircraft) {
      toml::table* table = node.as_table();
      if (table == nullptr) continue;
      make_absolute(table->get("controls"), base);
      if (dr_algorithm && table->contains("dr_algorithm")) {
        table->insert_or_assign("dr_algorithm", dyn::to_string(*dr_algorithm));
      }
    }
  }

  // the tables replaced or left out
  root.erase("sweep");
  root.insert_or_assign("network", network_table(network));
  std::ostringstream text;
  text << root << "\n";
  return text.str();
}

}  // namespace disnode::config
