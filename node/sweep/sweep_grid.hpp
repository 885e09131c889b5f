#pragma once
// The grid of a sweep: the product of the [sweep] table's lists, one configuration per point,
// numbered from 0 in a fixed order (dr_algorithm slowest, aoi_radius_m fastest), and its shards.

#include <cstddef>
#include <optional>
#include <string_view>

#include "config/exercise.hpp"
#include "config/sweep.hpp"
#include "dynamics/send_policy.hpp"
#include "node/sweep/simulated_network.hpp"

namespace disnode::node {

// One point of the grid.
struct Configuration {
  std::size_t index = 0;
  std::optional<dyn::DrAlgorithm> algorithm;  // nullopt: each aircraft's own
  dyn::SendPolicy policy;                     // its algorithm is not used
  NetworkConditions network;
  double latency_ms = 0, jitter_ms = 0;     // network's, as the grid gives them (for the outputs)
  double aoi_cell_m = 0, aoi_radius_m = 0;  // area of interest (cells of 0: off)
};

// Configurations in the grid; saturates at SIZE_MAX.
std::size_t grid_size(const config::SweepAxes& axes);

// The configuration with this index (< grid_size).
Configuration configuration_at(const config::SweepAxes& axes, std::size_t index);

// The configuration's area of interest: [network.area_of_interest]'s margin and groups (or
// their defaults) with its cells and radius; nullopt when it has none (cells of 0).
std::optional<config::AreaOfInterest> area_of_interest(const Configuration& configuration,
                                                       const config::NetworkSettings& network);

// Part K of N of the grid (--shard K/N): configurations [begin, end).
struct Shard {
  std::size_t part = 1, parts = 1;
};

// "K/N" with 1 <= K <= N; throws UsageError naming --shard otherwise.
Shard parse_shard(std::string_view text);

// The configurations of a shard: [floor((K-1) M / N), floor(K M / N)).
struct IndexRange {
  std::size_t begin = 0, end = 0;
};
IndexRange shard_range(const Shard& shard, std::size_t grid);

}  // namespace disnode::node
