#pragma once
// `disnode run`: one node of an exercise in real time, until its duration ends or SIGINT/SIGTERM.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "node/io/json_text.hpp"
#include "node/live/node_options.hpp"
#include "node/live/render_output.hpp"
#include "node/tools/crowd.hpp"
#include "node/web/web_options.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

struct RunOptions {
  std::filesystem::path exercise;
  std::optional<double> duration_s;  // run until a signal when not given
  NodeOptions node;
  bool render = false;               // --render DIR given
  RenderOptions render_options;      // its settings, copied into node.render when it is
  std::optional<render::View> view;  // --view, for --render and --web; default_view() if not
  std::optional<double> fps;         // --fps, for --render and --web
  std::optional<WebOptions> web;     // --web [ADDRESS:]PORT given; its view and size as --render's
  std::optional<std::string> web_token;
  std::optional<std::filesystem::path> web_token_file;
  std::vector<std::string> web_hosts, web_origins;
  std::optional<config::Crowd> crowd;  // `disnode crowd`: the exercise's aircraft become a crowd
};

// Runs the node; returns the process exit status. Throws on bad input (see main.cpp). Without
// --log, ends with run_summary() on stderr.
int run(const RunOptions& options);

// One paragraph on a run, from its summary.json: frames (late, skipped), PDUs sent and
// received, remote entities, malformed and dropped datagrams, and identity conflicts where the
// summary counts them.
std::string run_summary(const Json& summary);

}  // namespace disnode::node
