#pragma once
// The settings of a node (node/live/node.hpp) beyond its exercise file, apart from the node so
// that the command line that fills them needs no Boost.Asio.

#include <cstdint>
#include <filesystem>
#include <optional>

#include "node/live/render_output.hpp"
#include "node/live/run_logs.hpp"

namespace disnode::node {

// Settings of a node beyond its exercise file.
struct NodeOptions {
  double rate_hz = 60.0;                                  // frame rate
  std::optional<std::filesystem::path> log_dir;           // --log DIR
  std::uint64_t log_limit_bytes = kDefaultLogLimitBytes;  // --log-limit: the CSV files in all
  std::optional<std::uint16_t> site;                      // replaces [network] site
  std::optional<std::uint16_t> application;               // replaces [network] application
  std::optional<RenderOptions> render;                    // --render DIR and its settings
  bool wait_start = false;  // --wait-start: join frozen, fly on the first Start/Resume
  // area of interest: join the groups of the cells around the aircraft (a crowd, heard and not
  // listening, joins none)
  bool listen_to_cells = true;
};

}  // namespace disnode::node
