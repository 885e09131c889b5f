#pragma once
// `disnode sweep --live SECONDS`: each configuration's send policy run for real, by one
// `disnode run` process (this program's own executable) on loopback multicast (interface
// 127.0.0.1, TTL 0, the scenario's group and port), for a bounded time; its PDUs, counted from
// its summary.json, are set beside what the simulation sent in the same time, in live.csv.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "config/exercise.hpp"
#include "node/sweep/sweep_grid.hpp"

namespace disnode::node {

// One configuration to run live, with the PDUs the simulation sent in the first SECONDS.
struct LiveConfiguration {
  Configuration configuration;
  std::vector<std::uint64_t> simulated_pdus;  // per aircraft, frames 0 .. SECONDS
};

// The CSV header of live.csv.
inline constexpr const char* kLiveHeader =
    "config,entity,marking,live_pdus,live_pdus_per_s,simulated_pdus,simulated_pdus_per_s,ratio";

// Runs each configuration live for live_s seconds, one after the other, and writes
// dir/live.csv (and each run's exercise and logs under dir/live/config_N/). Throws
// RunError when a node fails.
void run_live(const std::filesystem::path& scenario, const config::Exercise& exercise,
              double live_s, const std::vector<LiveConfiguration>& configurations,
              const std::filesystem::path& dir, bool quiet);

}  // namespace disnode::node
