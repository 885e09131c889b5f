#pragma once
// `disnode sweep`: network-load experiments. Runs a scenario's aircraft under every
// configuration of its [sweep] grid in simulated time (node/sweep_engine.hpp) and writes, into
// one directory: results.csv, timeline.csv, sweep.json, live.csv (with --live), and report.md
// with PNG and SVG plots in plots/ (node/sweep_report.py). docs/network-load.md describes them.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "node/sweep/sweep_grid.hpp"

namespace disnode::node {

// Grids larger than this are refused unless --force.
inline constexpr std::size_t kMaxConfigurationsUnforced = 100000;

struct SweepOptions {
  std::filesystem::path scenario;            // empty with --merge
  std::optional<std::filesystem::path> out;  // default out/sweep/<scenario stem>/
  std::size_t jobs = 0;                      // 0: the number of cores
  Shard shard;                               // --shard K/N
  std::vector<std::filesystem::path> merge;  // --merge DIR...
  std::optional<double> live_s;              // --live SECONDS
  bool quiet = false;                        // no progress bar
  bool force = false;                        // allow grids over the limit
};

// Runs the sweep (or the merge); returns the exit status. Throws on bad input (see main.cpp).
int sweep(const SweepOptions& options);

}  // namespace disnode::node
