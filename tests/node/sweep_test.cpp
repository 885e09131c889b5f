// `disnode sweep`: the simulation against analytic PDU counts (straight flight, FPW and FVW on
// a circle, RVB in a steady turn), the simulated network's rates within binomial bounds, and the
// command: the results.csv contract, the same bytes whatever --jobs, shards merged equal to the
// whole, and exit status 2 with file, line and key for a bad [sweep] table.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "config/exercise.hpp"
#include "dynamics/atmosphere.hpp"
#include "node/simulated_network.hpp"
#include "node/sweep_engine.hpp"

namespace {

namespace fs = std::filesystem;
using disnode::dyn::DrAlgorithm;
using disnode::dyn::SendReason;
using namespace disnode::node;

constexpr double kSpeedMps = 200.0;
constexpr double kRateHz = 60.0;
constexpr double kFrameS = 1.0 / kRateHz;

using disnode::testing::read_file;

class Sweep : public disnode::testing::ScratchDirectoryTest {
 protected:
  Sweep() : ScratchDirectoryTest("sweep_test") {}

  // A scenario of one scripted A-4 at 200 m/s and 3000 m banked `bank_deg` (0: straight),
  // and the given [sweep] lines.
  fs::path scenario(double bank_deg, const std::string& sweep, const std::string& name = "s.toml") {
    std::ostringstream s;
    s.precision(17);
    s << "[exercise]\naircraft_files = [\"" DISNODE_SOURCE_DIR "/config/aircraft/a4.dat\"]\n"
      << "[[aircraft]]\nid = 1\nstatus = 1\nposition_ned_m = [0.0, 0.0, -3000.0]\n"
      << "airspeed_mps = " << kSpeedMps << "\nbank_deg = " << bank_deg << "\nmarking = \"A, 1\"\n"
      << "[sweep]\n"
      << sweep;
    return file(name, s.str());
  }
};

// The bank of a level turn of radius r at 200 m/s: tan(phi) = V^2 / (g r).
double bank_deg_for_radius(double radius_m) {
  return std::atan(kSpeedMps * kSpeedMps / (disnode::dyn::kGravityMps2 * radius_m)) * 180.0 /
         std::numbers::pi;
}

// The first configuration of the scenario's grid, run whole.
struct OneRun {
  AircraftLoad load;
  std::vector<SendEvent> timeline;
};
OneRun run_first(const fs::path& path) {
  const disnode::config::Exercise exercise = disnode::config::load_exercise(path);
  const disnode::config::SweepAxes& axes = *exercise.sweep;
  TruthFlight truth(exercise, axes.rate_hz);
  ConfigurationRun run(truth, exercise.network, configuration_at(axes, 0), axes.seed);
  TruthBlock block;
  truth.fly(static_cast<std::size_t>(std::lround(axes.duration_s * axes.rate_hz)) + 1, block);
  run.run(block);
  return {run.loads()[0], run.timeline()};
}

// Mean time between sends after the first.
double mean_interval_s(const std::vector<SendEvent>& timeline) {
  return (timeline.back().t_s - timeline.front().t_s) / static_cast<double>(timeline.size() - 1);
}

TEST_F(Sweep, StraightFlightSendsOnlyHeartbeats) {
  for (const char* algorithm : {"FPW", "FVW", "RVB"}) {
    const OneRun r =
        run_first(scenario(0.0,
                           "duration_s = 60\nheartbeat_s = 5.0\nposition_threshold_m = 0.1\n"
                           "rate_change_threshold_dps = 0.5\ndr_algorithm = \"" +
                               std::string(algorithm) + "\"\n"));
    EXPECT_EQ(r.load.pdus, 60u / 5u + 1u) << algorithm;  // duration / heartbeat + 1
    for (std::size_t k = 1; k < r.timeline.size(); ++k) {
      EXPECT_EQ(r.timeline[k].reason, SendReason::heartbeat) << algorithm << " send " << k;
    }
    EXPECT_LT(r.load.error.max_position_m, 0.01) << algorithm;
  }
}

TEST_F(Sweep, FirstOrderOnACircleSendsEverySqrtOf2drOverV) {
  for (const double radius_m : {1000.0, 5000.0}) {
    for (const double d_m : {0.5, 2.0}) {
      std::ostringstream sweep;
      sweep << "duration_s = 30\ndr_algorithm = \"FPW\"\nposition_threshold_m = " << d_m
            << "\norientation_threshold_deg = 0\nrate_change_threshold_dps = 0\nheartbeat_s = 0\n";
      const OneRun r = run_first(scenario(bank_deg_for_radius(radius_m), sweep.str()));
      const double expected_s = std::sqrt(2 * d_m * radius_m) / kSpeedMps;
      // a send waits for the first frame past the threshold: up to one frame later
      EXPECT_GT(mean_interval_s(r.timeline), expected_s - 1e-3) << radius_m << " m, " << d_m;
      EXPECT_LT(mean_interval_s(r.timeline), expected_s + kFrameS + 1e-3)
          << radius_m << ", " << d_m;
      EXPECT_LE(r.load.error.max_position_m, d_m);
    }
  }
}

TEST_F(Sweep, SecondOrderOnACircleSendsEveryCubeRootOf6dr2OverV3) {
  for (const double radius_m : {1000.0, 5000.0}) {
    for (const double d_m : {0.5, 2.0}) {
      std::ostringstream sweep;
      sweep << "duration_s = 60\ndr_algorithm = \"FVW\"\nposition_threshold_m = " << d_m
            << "\norientation_threshold_deg = 0\nrate_change_threshold_dps = 0\nheartbeat_s = 0\n";
      const OneRun r = run_first(scenario(bank_deg_for_radius(radius_m), sweep.str()));
      const double expected_s = std::cbrt(6 * d_m * radius_m * radius_m / std::pow(kSpeedMps, 3));
      // the cubic term is the leading one; the quartic one shortens the interval a little
      EXPECT_NEAR(mean_interval_s(r.timeline), expected_s, 0.03 * expected_s + kFrameS)
          << radius_m << " m, " << d_m << " m";
    }
  }
}

TEST_F(Sweep, RotatingBodyAxisInASteadyTurnSendsOnlyHeartbeatsWithNoError) {
  const OneRun r =
      run_first(scenario(bank_deg_for_radius(1000.0),
                         "duration_s = 60\ndr_algorithm = \"RVB\"\nposition_threshold_m = 0.1\n"
                         "orientation_threshold_deg = 0.5\nrate_change_threshold_dps = 0.5\n"));
  EXPECT_EQ(r.load.pdus, 60u / 5u + 1u);
  EXPECT_LT(r.load.error.max_position_m, 0.01);
  EXPECT_LT(r.load.error.max_orientation_rad, 1e-4);
  EXPECT_EQ(r.load.error.samples, 60u * 60u + 1u);  // every frame measured
}

// A datagram carrying only a sequence number.
std::vector<std::byte> numbered(std::uint64_t n) {
  std::vector<std::byte> bytes(sizeof n);
  std::memcpy(bytes.data(), &n, sizeof n);
  return bytes;
}

TEST(SimulatedLink, LossDuplicationAndReorderingHappenAtTheirRates) {
  const NetworkConditions conditions{.loss = 0.2, .duplicate = 0.1, .reorder = 0.15};
  SimulatedLink link(conditions, link_seed(7, 3, 1));
  constexpr std::uint64_t kSent = 20000;
  std::vector<std::uint64_t> delivered;
  for (std::uint64_t n = 0; n < kSent; ++n) {
    link.send(numbered(n), static_cast<double>(n));
    link.deliver_until(static_cast<double>(n), [&](std::span<const std::byte> d) {
      std::uint64_t seq = 0;
      std::memcpy(&seq, d.data(), sizeof seq);
      delivered.push_back(seq);
    });
  }

  // what the receiver saw: distinct numbers, extra copies, numbers first seen after a later one
  std::set<std::uint64_t> seen;
  std::uint64_t copies = 0, late = 0, highest = 0;
  for (const std::uint64_t seq : delivered) {
    if (!seen.insert(seq).second) {
      ++copies;
      continue;
    }
    if (seq < highest) ++late;
    highest = std::max(highest, seq);
  }
  // five standard deviations of a binomial count
  const auto within = [](double count, double trials, double p) {
    return std::abs(count - trials * p) < 5 * std::sqrt(trials * p * (1 - p));
  };
  const double arrived = static_cast<double>(seen.size());
  EXPECT_TRUE(within(static_cast<double>(kSent) - arrived, kSent, conditions.loss))
      << kSent - seen.size() << " lost of " << kSent;
  EXPECT_TRUE(within(static_cast<double>(copies), arrived, conditions.duplicate)) << copies;
  EXPECT_TRUE(within(static_cast<double>(late), arrived, conditions.reorder)) << late;
  EXPECT_EQ(link.counters().lost, kSent - seen.size() - (link.counters().reordered - late));
}

TEST(SimulatedLink, DelayIsLatencyPlusJitter) {
  SimulatedLink link({.latency_s = 0.1, .jitter_s = 0.05}, 11);
  int arrived_early = 0, arrived_in_window = 0;
  for (int n = 0; n < 200; ++n) {
    const double t = 10.0 * n;
    link.send(numbered(static_cast<std::uint64_t>(n)), t);
    link.deliver_until(t + 0.0999, [&](std::span<const std::byte>) { ++arrived_early; });
    link.deliver_until(t + 0.15, [&](std::span<const std::byte>) { ++arrived_in_window; });
  }
  EXPECT_EQ(arrived_early, 0);
  EXPECT_EQ(arrived_in_window, 200);
}

TEST(SimulatedLink, SeedsDifferByConfigurationAndEntity) {
  EXPECT_NE(link_seed(1, 0, 1), link_seed(1, 1, 1));
  EXPECT_NE(link_seed(1, 0, 1), link_seed(1, 0, 2));
  EXPECT_NE(link_seed(1, 0, 1), link_seed(2, 0, 1));
  EXPECT_EQ(link_seed(1, 5, 9), link_seed(1, 5, 9));
}

// a small grid of two aircraft over a lossy, delayed, reordering network
const std::string kGrid =
    "duration_s = 20\ndr_algorithm = [\"FPW\", \"RVB\"]\nposition_threshold_m = [0.5, 2.0]\n"
    "loss = [0.0, 0.3]\nlatency_ms = 50\njitter_ms = 30\nduplicate = 0.1\nreorder = 0.1\n";

fs::path with_second_aircraft(const fs::path& path) {
  std::string text = read_file(path);
  text.insert(text.find("[sweep]"),
              "[[aircraft]]\nid = 2\ntype = 4\nstatus = 2\nposition_ned_m = [0.0, 3000.0, "
              "-2000.0]\nairspeed_mps = 180.0\nbank_deg = 50.0\nload_factor = 1.3\n");
  std::ofstream(path) << text;
  return path;
}

TEST_F(Sweep, ResultsFollowTheContractAndDoNotDependOnJobs) {
  const fs::path s = with_second_aircraft(scenario(20.0, kGrid));
  for (const char* jobs : {"1", "2"}) {
    const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --jobs " + jobs +
                                                 " --out " + (dir_ / jobs).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const std::string results = read_file(dir_ / "1" / "results.csv");
  EXPECT_EQ(results, read_file(dir_ / "2" / "results.csv"));
  EXPECT_EQ(read_file(dir_ / "1" / "timeline.csv"), read_file(dir_ / "2" / "timeline.csv"));
  EXPECT_EQ(results.substr(0, results.find('\n')),
            "config,dr_algorithm,position_threshold_m,orientation_threshold_deg,"
            "rate_change_threshold_dps,heartbeat_s,fixed_rate_hz,loss,latency_ms,entity,marking,"
            "pdus,pdus_per_s,bytes_per_s,rms_position_error_m,max_position_error_m,"
            "rms_orientation_error_deg,max_orientation_error_deg");
  // 8 configurations, each two aircraft and `all`; the marking with a comma is quoted
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 1 + 8 * 3);
  EXPECT_NE(results.find("\"A, 1\""), std::string::npos);
  EXPECT_NE(results.find("7,RVB,2,3,1,5,0,0.3,50,all,,"), std::string::npos) << results;
  // each `all` row sums its aircraft's PDUs; bytes are 186 a PDU (144 + UDP, IPv4, Ethernet)
  std::istringstream lines(results);
  std::string line;
  std::getline(lines, line);
  long long aircraft_pdus = 0;
  int all_rows = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    ASSERT_EQ(cells.size(), 18u) << line;
    const long long pdus = std::stoll(cells[11]);
    EXPECT_DOUBLE_EQ(std::stod(cells[12]), static_cast<double>(pdus) / 20.0) << line;
    EXPECT_DOUBLE_EQ(std::stod(cells[13]), static_cast<double>(pdus) * 186.0 / 20.0) << line;
    if (cells[9] != "all") {
      aircraft_pdus += pdus;
      continue;
    }
    EXPECT_EQ(pdus, aircraft_pdus) << line;
    aircraft_pdus = 0;
    ++all_rows;
  }
  EXPECT_EQ(all_rows, 8);
  EXPECT_TRUE(fs::exists(dir_ / "1" / "report.md"));
  EXPECT_TRUE(fs::exists(dir_ / "1" / "plots" / "tradeoff.png"));
}

TEST_F(Sweep, ShardsMergedEqualTheWholeRun) {
  const fs::path s = with_second_aircraft(scenario(20.0, kGrid));
  auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " +
                                         (dir_ / "whole").string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::string parts;
  for (const char* k : {"1", "2", "3"}) {
    const fs::path part = dir_ / ("part" + std::string(k));
    r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --jobs 2 --shard " + k +
                                      "/3 --out " + part.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_FALSE(fs::exists(part / "report.md"));  // a part waits for the merge
    parts = part.string() + " " + parts;           // any order
  }
  r = disnode::testing::run_disnode("sweep --quiet --merge " + parts + "--out " +
                                    (dir_ / "merged").string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"results.csv", "timeline.csv", "sweep.json", "report.md"}) {
    EXPECT_EQ(read_file(dir_ / "whole" / name), read_file(dir_ / "merged" / name)) << name;
  }

  // a part missing is refused
  r = disnode::testing::run_disnode("sweep --quiet --merge " + (dir_ / "part1").string() + " " +
                                    (dir_ / "part3").string() + " --out " +
                                    (dir_ / "bad").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
}

TEST_F(Sweep, BadSweepTablesExitTwoNamingFileLineAndKey) {
  struct Case {
    std::string sweep, expected;
  };
  const std::vector<Case> cases = {
      {"duration_s = 10\nbogus = 1\n", "s.toml:12: sweep.bogus: unknown key"},
      {"loss = []\n", "s.toml:11: sweep.loss: expected a number in [0, 1] or a non-empty list"},
      {"loss = [0.1, 1.5]\n", "s.toml:11: sweep.loss[1]: expected a number in [0, 1], got 1.5"},
      {"position_threshold_m = -1\n", "sweep.position_threshold_m: expected a number >= 0"},
      {"dr_algorithm = [\"FPW\", \"XYZ\"]\n", "sweep.dr_algorithm[1]: expected STATIC, FPW"},
      {"rate_hz = 0\n", "sweep.rate_hz: expected a number in [1, 1000], got 0"},
  };
  for (const Case& c : cases) {
    const fs::path s = scenario(0.0, c.sweep);
    const auto r =
        disnode::testing::run_disnode("sweep " + s.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << c.sweep << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }

  // an exercise with no [sweep] table, and a grid too large without --force
  auto r = disnode::testing::run_disnode("sweep " DISNODE_SOURCE_DIR
                                         "/config/exercises/a4_solo.toml --out " +
                                         (dir_ / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("a4_solo.toml: expected a [sweep] table"), std::string::npos) << r.output;
  const std::string five = "[1.0, 2.0, 3.0, 4.0, 5.0]";
  const fs::path big =
      scenario(0.0, "position_threshold_m = " + five + "\norientation_threshold_deg = " + five +
                        "\nheartbeat_s = " + five + "\nfixed_rate_hz = " + five +
                        "\nrate_change_threshold_dps = " + five + "\nlatency_ms = " + five +
                        "\njitter_ms = " + five + "\nloss = [0.0, 0.1, 0.2]\n");
  r = disnode::testing::run_disnode("sweep " + big.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("234375 configurations, more than 100000"), std::string::npos)
      << r.output;
}

}  // namespace
