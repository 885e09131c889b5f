#include "node/sweep/sweep_grid.hpp"

#include <limits>
#include <string>
#include <vector>

#include "config/text.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {

namespace {

constexpr double kSecondsPerMs = 1e-3;

// the sizes of the axes, slowest first
std::vector<std::size_t> axis_sizes(const config::SweepAxes& a) {
  return {std::max<std::size_t>(a.dr_algorithm.size(), 1),
          a.position_threshold_m.size(),
          a.orientation_threshold_deg.size(),
          a.rate_change_threshold_dps.size(),
          a.heartbeat_s.size(),
          a.fixed_rate_hz.size(),
          a.loss.size(),
          a.latency_ms.size(),
          a.jitter_ms.size(),
          a.duplicate.size(),
          a.reorder.size(),
          a.aoi_cell_m.size(),
          a.aoi_radius_m.size()};
}

// the product of the sizes, saturating at SIZE_MAX
std::size_t saturating_product(const std::vector<std::size_t>& sizes) {
  std::size_t product = 1;
  for (std::size_t n : sizes) {
    if (n != 0 && product > std::numeric_limits<std::size_t>::max() / n) {
      return std::numeric_limits<std::size_t>::max();
    }
    product *= n;
  }
  return product;
}

}  // namespace

std::size_t grid_size(const config::SweepAxes& axes) {
  return saturating_product(axis_sizes(axes));
}

Configuration configuration_at(const config::SweepAxes& a, std::size_t index) {
  // mixed-radix digits of the index, the fastest axis last
  const std::vector<std::size_t> sizes = axis_sizes(a);
  std::vector<std::size_t> digit(sizes.size());
  std::size_t rest = index;
  for (std::size_t k = sizes.size(); k-- > 0;) {
    digit[k] = rest % sizes[k];
    rest /= sizes[k];
  }

  Configuration c;
  c.index = index;
  if (!a.dr_algorithm.empty()) c.algorithm = a.dr_algorithm[digit[0]];
  c.policy.position_threshold_m = a.position_threshold_m[digit[1]];
  c.policy.orientation_threshold_deg = a.orientation_threshold_deg[digit[2]];
  c.policy.rate_change_threshold_dps = a.rate_change_threshold_dps[digit[3]];
  c.policy.heartbeat_s = a.heartbeat_s[digit[4]];
  c.policy.fixed_rate_hz = a.fixed_rate_hz[digit[5]];
  c.network.loss = a.loss[digit[6]];
  c.latency_ms = a.latency_ms[digit[7]];
  c.jitter_ms = a.jitter_ms[digit[8]];
  c.network.latency_s = c.latency_ms * kSecondsPerMs;
  c.network.jitter_s = c.jitter_ms * kSecondsPerMs;
  c.network.duplicate = a.duplicate[digit[9]];
  c.network.reorder = a.reorder[digit[10]];
  c.aoi_cell_m = a.aoi_cell_m[digit[11]];
  c.aoi_radius_m = a.aoi_radius_m[digit[12]];
  return c;
}

std::optional<config::AreaOfInterest> area_of_interest(const Configuration& c,
                                                       const config::NetworkSettings& network) {
  if (c.aoi_cell_m <= 0) return std::nullopt;
  config::AreaOfInterest area = network.area_of_interest.value_or(config::AreaOfInterest{});
  area.cell_m = c.aoi_cell_m;
  area.radius_m = c.aoi_radius_m;
  return area;
}

Shard parse_shard(std::string_view text) {
  const auto slash = text.find('/');
  const auto part =
      slash == std::string_view::npos ? std::nullopt : config::parse_integer(text.substr(0, slash));
  const auto parts = slash == std::string_view::npos
                         ? std::nullopt
                         : config::parse_integer(text.substr(slash + 1));
  if (!part || !parts || *part < 1 || *parts < 1 || *part > *parts) {
    throw UsageError("--shard: expected K/N with 1 <= K <= N, got '" + std::string(text) + "'");
  }
  return {static_cast<std::size_t>(*part), static_cast<std::size_t>(*parts)};
}

IndexRange shard_range(const Shard& shard, std::size_t grid) {
  // floor(grid k / N) in 128 bits: grid k overflows 64 bits for large K and N
  __extension__ typedef unsigned __int128 Wide;
  const auto bound = [&](std::size_t k) {
    return static_cast<std::size_t>(static_cast<Wide>(grid) * k / shard.parts);
  };
  return {bound(shard.part - 1), bound(shard.part)};
}

}  // namespace disnode::node
