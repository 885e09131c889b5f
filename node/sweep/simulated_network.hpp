#pragma once
// The network between one owner and one receiver in `disnode sweep`: seeded loss, delay
// (latency plus jitter), duplication and reordering of datagrams, in simulated time.

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <utility>
#include <vector>

namespace disnode::node {

// What the network does to each datagram; fractions in [0, 1], times in s.
struct NetworkConditions {
  double loss = 0;       // lost
  double latency_s = 0;  // delay of every datagram
  double jitter_s = 0;   // extra delay, uniform in [0, jitter_s)
  double duplicate = 0;  // delivered twice
  double reorder = 0;    // held back until the next datagram that is neither lost nor held
};

// The seed of the link of one entity in one configuration: a hash of the three, so a
// configuration's results do not depend on which other configurations run (sharding).
std::uint64_t link_seed(std::uint64_t seed, std::uint64_t configuration, std::uint64_t entity);

// What a link did so far.
struct LinkCounters {
  std::uint64_t sent = 0, lost = 0, duplicated = 0, reordered = 0, delivered = 0;
};

// One direction of one entity's traffic. Every datagram draws the same four numbers whatever
// the conditions, so configurations that differ only in one rate see the same draws.
class SimulatedLink {
 public:
  SimulatedLink(const NetworkConditions& conditions, std::uint64_t seed);

  // A datagram sent at time t_s.
  void send(std::span<const std::byte> datagram, double t_s);

  // Hands every datagram that has arrived by t_s to on_datagram(span<const byte>), in arrival
  // order (a reordered one right behind the datagram that overtook it).
  template <typename OnDatagram>
  void deliver_until(double t_s, OnDatagram&& on_datagram);

  // Whether no datagram is on its way (a held one waits for the next send).
  bool idle() const { return in_flight_.empty(); }

  const LinkCounters& counters() const { return counters_; }

 private:
  struct InFlight {
    double arrival_s = 0;
    std::uint64_t order = 0;  // ties in arrival time go by this
    std::vector<std::byte> bytes;
  };

  // a uniform number in [0, 1) from the next 53 bits of the generator
  double uniform();
  // puts a datagram in flight
  void enqueue(std::span<const std::byte> datagram, double arrival_s);

  NetworkConditions conditions_;
  std::mt19937_64 random_;
  std::vector<InFlight> in_flight_;  // unordered; few at a time
  std::vector<InFlight> held_;       // reordered: waiting for the next datagram
  std::uint64_t next_order_ = 0;
  LinkCounters counters_;
};

template <typename OnDatagram>
void SimulatedLink::deliver_until(double t_s, OnDatagram&& on_datagram) {
  while (!in_flight_.empty()) {
    // the earliest arrival, then the earliest enqueued
    std::size_t first = 0;
    for (std::size_t i = 1; i < in_flight_.size(); ++i) {
      const InFlight& a = in_flight_[i];
      const InFlight& b = in_flight_[first];
      if (a.arrival_s < b.arrival_s || (a.arrival_s == b.arrival_s && a.order < b.order)) {
        first = i;
      }
    }
    if (in_flight_[first].arrival_s > t_s) return;
    const InFlight datagram = std::move(in_flight_[first]);
    in_flight_[first] = std::move(in_flight_.back());
    in_flight_.pop_back();
    ++counters_.delivered;
    on_datagram(std::span<const std::byte>(datagram.bytes));
  }
}

}  // namespace disnode::node
