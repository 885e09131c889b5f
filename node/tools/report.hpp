#pragma once
// `disnode report`: who saw whom among nodes run together, from the summary.json of each node's
// --log folder: which node held which aircraft, each aircraft's PDUs per second and the
// dead-reckoning error its viewers measured, and each node's frames, PDUs and drops.

#include <filesystem>
#include <string>
#include <vector>

#include "node/io/json_text.hpp"

namespace disnode::node {

struct ReportOptions {
  std::vector<std::filesystem::path> log_dirs;  // the --log folders of `disnode run`
};

// One node's summary and the name the report gives it (its folder's).
struct NodeSummary {
  std::string name;
  Json summary;
};

// The summary.json of each folder. Throws UsageError naming the file when one is missing, is
// no JSON object or lacks a key the report reads.
std::vector<NodeSummary> load_node_summaries(const std::vector<std::filesystem::path>& log_dirs);

// The report's text, and whether every node saw every other node's aircraft.
struct Report {
  std::string text;
  bool everyone_seen = false;
};

// The tables of the report. Throws UsageError naming the node when a summary's values are not
// of the types summary.json has.
Report make_report(const std::vector<NodeSummary>& nodes);

// Prints the report; returns 0 when every node saw every other node's aircraft, else 1. Throws
// UsageError on bad input.
int report(const ReportOptions& options);

}  // namespace disnode::node
