// BM_BareReceiveLoop: the batched receive path of node/net/transport.hpp alone, on loopback
// multicast (interface 127.0.0.1, TTL 0, group 239.77.1.1), the limit the node's full receive
// path (BM_ReceiveLoopback) compares with.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <vector>

#include "node/net/transport.hpp"

namespace disnode::node {
namespace {

constexpr std::size_t kEspduBytes = 144;  // an Entity State PDU without articulation
constexpr auto kReceiveStallTimeout = std::chrono::milliseconds(200);

// Each iteration: the sender sends range(0) datagrams of 144 bytes with sendmmsg (not timed),
// then the receiver drains them with recvmmsg (timed). Stops with an error if any is lost.
void BM_BareReceiveLoop(benchmark::State& state) {
  const auto burst = static_cast<std::size_t>(state.range(0));
  TransportSettings settings;
  settings.group = "239.77.1.1";
  settings.port = 23200;
  Transport receiver(settings);

  // on lo the sender hears itself whatever `loop` says: a tiny buffer drops that copy cheaply
  settings.receive_buffer_bytes = 1;
  Transport sender(settings);

  // a burst of distinct datagrams
  std::vector<std::vector<std::byte>> storage(burst, std::vector<std::byte>(kEspduBytes));
  for (std::size_t i = 0; i < burst; ++i) std::memcpy(storage[i].data(), &i, sizeof i);
  const std::vector<std::span<const std::byte>> datagrams(storage.begin(), storage.end());

  std::size_t total = 0;
  std::size_t bytes = 0;
  double cycle_s = 0.0;
  for (auto _ : state) {
    const auto sending = std::chrono::steady_clock::now();
    if (sender.send_batch(datagrams)) {
      state.SkipWithError("send failed");
      break;
    }

    // drain the burst; loopback delivers within sendmmsg, so waiting is the exception
    const auto draining = std::chrono::steady_clock::now();
    std::size_t received = 0;
    while (received < burst) {
      const std::size_t read = receiver.receive_all(
          [&](const Datagram& datagram) { bytes += datagram.bytes.size(); }, burst - received);
      received += read;
      if (read == 0 && !receiver.wait_readable(kReceiveStallTimeout)) break;
    }
    const auto done = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(done - draining).count());
    cycle_s += std::chrono::duration<double>(done - sending).count();
    total += received;
    if (received != burst) {
      state.SkipWithError("datagrams lost");
      break;
    }
  }

  // nothing may be lost: the figure is for a loop that keeps up
  receiver.update_drop_count();
  if (receiver.counters().datagrams_dropped != 0) state.SkipWithError("kernel dropped datagrams");
  benchmark::DoNotOptimize(bytes);
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.counters["send_and_receive_per_s"] = static_cast<double>(total) / cycle_s;
  state.counters["buffer_granted_bytes"] =
      static_cast<double>(receiver.receive_buffer_bytes_granted());
}

// bounded: 2,000 bursts, at most 2 million datagrams a run
BENCHMARK(BM_BareReceiveLoop)->Arg(64)->Arg(1024)->Iterations(2000)->UseManualTime();

}  // namespace
}  // namespace disnode::node
