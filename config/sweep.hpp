#pragma once
// The [sweep] table of a scenario file (an exercise file plus this table): the settings of a
// network-load experiment. Each axis holds one value or a list; the grid of configurations is
// the product of the lists. docs/network-load.md lists every key.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "dynamics/dead_reckoning.hpp"

namespace disnode::config {

// The most aircraft of a sweep's crowd.
inline constexpr long long kMaxCrowd = 1'000'000;

// A crowd of scripted aircraft spread at random over a square of the tangent plane (`disnode
// crowd`, and a sweep's [sweep.crowd]): the same settings, the same crowd.
struct Crowd {
  std::size_t count = 1000;  // aircraft
  double area_km = 100;      // the side of the square, centred on the origin
  std::uint64_t seed = 1;
};

// Every key of [sweep]. Absent thresholds take the [network] table's value; a 0 switches the
// rule off, as in [network].
struct SweepAxes {
  int line = 0;                    // where the [sweep] table starts, for messages
  int duration_line = 0;           // where duration_s is (the table's line if absent)
  double duration_s = 600;         // simulated time of each configuration
  double rate_hz = 60;             // frame rate of the owners and of the receiver
  std::uint64_t seed = 1;          // of the simulated network
  bool heartbeat_stagger = false;  // spread the aircraft's first heartbeats over one period
  std::vector<dyn::DrAlgorithm> dr_algorithm;  // empty: each aircraft's own
  std::vector<double> position_threshold_m;
  std::vector<double> orientation_threshold_deg;
  std::vector<double> rate_change_threshold_dps;
  std::vector<double> heartbeat_s;
  std::vector<double> fixed_rate_hz;
  std::vector<double> loss{0.0};        // fraction of PDUs lost, 0..1
  std::vector<double> latency_ms{0.0};  // fixed delay
  std::vector<double> jitter_ms{0.0};   // extra delay, uniform in [0, jitter)
  std::vector<double> duplicate{0.0};   // fraction delivered twice, 0..1
  std::vector<double> reorder{0.0};     // fraction delivered behind the next PDU, 0..1
  // area of interest: cell side (0: off, one group for everything) and radius; margin and
  // groups from [network.area_of_interest] (or its defaults)
  std::vector<double> aoi_cell_m{0.0};
  std::vector<double> aoi_radius_m{20000.0};
  std::optional<Crowd> crowd;  // [sweep.crowd]: senders beside the file's aircraft
};

}  // namespace disnode::config
