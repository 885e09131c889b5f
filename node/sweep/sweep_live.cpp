#include "node/sweep/sweep_live.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config/exercise_writer.hpp"
#include "dynamics/error.hpp"
#include "node/io/child_process.hpp"
#include "node/io/csv_writer.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {

namespace {

// `disnode run` sends one more PDU at the end: each aircraft's deactivation
constexpr std::uint64_t kDeactivationPdus = 1;
// a node that has not stopped this long after its duration is stopped
constexpr double kGraceS = 10.0;

// the scenario's network as one configuration's: its send rules, everything on loopback
config::NetworkSettings live_network(const config::Exercise& exercise, const Configuration& c) {
  config::NetworkSettings n = exercise.network;
  n.transport.mode = config::TransportMode::multicast;
  n.transport.interface = "127.0.0.1";
  n.transport.ttl = 0;
  n.transport.loop = true;
  n.transport.peers.clear();
  const dyn::DrAlgorithm algorithm = c.algorithm.value_or(n.send_policy.algorithm);
  n.send_policy = c.policy;
  n.send_policy.algorithm = algorithm;
  return n;
}

// each local aircraft's PDUs from a node's summary.json, by entity number
std::vector<std::uint64_t> live_pdus(const std::filesystem::path& summary,
                                     const config::Exercise& exercise) {
  std::ifstream in(summary);
  if (!in) throw RunError("live run: no " + summary.string());
  std::vector<std::uint64_t> pdus(exercise.aircraft.size(), 0);
  try {
    const nlohmann::json json = nlohmann::json::parse(in);
    for (const auto& local : json.at("local")) {
      const int entity = local.at("entity").get<int>();
      for (std::size_t i = 0; i < exercise.aircraft.size(); ++i) {
        if (exercise.aircraft[i].initial.id != entity) continue;
        const auto sent = local.at("pdus_sent").get<std::uint64_t>();
        pdus[i] = sent >= kDeactivationPdus ? sent - kDeactivationPdus : 0;
      }
    }
  } catch (const nlohmann::json::exception& e) {
    // the node wrote it: a summary it cannot have written is a failure, not the user's input
    throw RunError("live run: " + summary.string() + ": " + e.what());
  }
  return pdus;
}

}  // namespace

void run_live(const std::filesystem::path& scenario, const config::Exercise& exercise,
              double live_s, const std::vector<LiveConfiguration>& configurations,
              const std::filesystem::path& dir, bool quiet) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  CsvWriter csv(dir / "live.csv", kLiveHeader);
  const double rate_hz = exercise.sweep->rate_hz;
  for (const LiveConfiguration& live : configurations) {
    const Configuration& c = live.configuration;
    const std::filesystem::path run_dir = dir / "live" / ("config_" + std::to_string(c.index));
    std::filesystem::create_directories(run_dir);
    {
      std::ofstream out(run_dir / "exercise.toml");
      out << config::rewritten_exercise(scenario, live_network(exercise, c), c.algorithm);
      if (!out.flush()) throw UsageError("--live: cannot write " + run_dir.string());
    }
    if (!quiet) {
      std::fprintf(stderr, "sweep: live run of configuration %zu for %g s\n", c.index, live_s);
    }
    char duration[32], rate[32];
    std::snprintf(duration, sizeof duration, "%.17g", live_s);
    std::snprintf(rate, sizeof rate, "%.17g", rate_hz);
    ChildOptions child;
    child.output = run_dir / "node.log";
    child.timeout_s = live_s + kGraceS;
    const int status = run_child(self,
                                 {"run", (run_dir / "exercise.toml").string(), "--duration",
                                  duration, "--rate", rate, "--log", run_dir.string()},
                                 child);
    if (status != 0) {
      throw RunError("live run of configuration " + std::to_string(c.index) +
                     " failed (exit status " + std::to_string(status) + "; see " +
                     (run_dir / "node.log").string() + ")");
    }

    // one row per aircraft
    const std::vector<std::uint64_t> pdus = live_pdus(run_dir / "summary.json", exercise);
    for (std::size_t i = 0; i < pdus.size(); ++i) {
      const auto simulated = static_cast<double>(live.simulated_pdus[i]);
      csv.field(static_cast<long long>(c.index));
      csv.field(exercise.aircraft[i].initial.id);
      csv.field_text(exercise.aircraft[i].marking);
      csv.field(static_cast<long long>(pdus[i]));
      csv.field(static_cast<double>(pdus[i]) / live_s);
      csv.field(static_cast<long long>(live.simulated_pdus[i]));
      csv.field(simulated / live_s);
      csv.field(simulated > 0 ? static_cast<double>(pdus[i]) / simulated : 0.0);
      csv.end_row();
    }
  }
  csv.flush();
}

}  // namespace disnode::node
