#include "node/sweep/simulated_network.hpp"

#include <algorithm>

namespace disnode::node {

namespace {

// splitmix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t link_seed(std::uint64_t seed, std::uint64_t configuration, std::uint64_t entity) {
  return mix(mix(mix(seed) ^ configuration) ^ entity);
}

SimulatedLink::SimulatedLink(const NetworkConditions& conditions, std::uint64_t seed)
    : conditions_(conditions), random_(seed) {}

double SimulatedLink::uniform() {
  return static_cast<double>(random_() >> 11) * 0x1.0p-53;
}

void SimulatedLink::enqueue(std::span<const std::byte> datagram, double arrival_s) {
  in_flight_.push_back({arrival_s, next_order_++, {datagram.begin(), datagram.end()}});
}

void SimulatedLink::send(std::span<const std::byte> datagram, double t_s) {
  // the four draws of every datagram, in this order
  const double u_loss = uniform();
  const double u_jitter = uniform();
  const double u_duplicate = uniform();
  const double u_reorder = uniform();
  ++counters_.sent;
  if (u_loss < conditions_.loss) {
    ++counters_.lost;
    return;
  }
  const double arrival_s = t_s + conditions_.latency_s + u_jitter * conditions_.jitter_s;
  const int copies = u_duplicate < conditions_.duplicate ? 2 : 1;
  if (copies == 2) ++counters_.duplicated;

  // a reordered datagram waits for the next one that is not
  if (u_reorder < conditions_.reorder) {
    ++counters_.reordered;
    for (int c = 0; c < copies; ++c)
      held_.push_back({arrival_s, 0, {datagram.begin(), datagram.end()}});
    return;
  }
  for (int c = 0; c < copies; ++c) enqueue(datagram, arrival_s);

  // the datagrams held back go right behind this one
  for (InFlight& held : held_) {
    held.arrival_s = std::max(held.arrival_s, arrival_s);
    held.order = next_order_++;
    in_flight_.push_back(std::move(held));
  }
  held_.clear();
}

}  // namespace disnode::node
