// `disnode sweep`: the simulation against analytic PDU counts (straight flight, FPW and FVW on
// a circle, RVB in a steady turn), the simulated network's rates within binomial bounds, and the
// command: the results.csv contract (every axis a column, the busiest second against its own
// count from timeline.csv, held_fraction and empty errors under total loss), the same bytes
// whatever --jobs, shards merged equal to the whole and every spoilt part refused, exact shard
// ranges for huge N, exit status 2 with file, line and key for a bad [sweep] table or a run
// beyond fly's limits, files renamed only when whole, and plots a person can read (sizes, SVGs,
// titles, labels naming every setting that varies, "off" apart).

#include <gtest/gtest.h>

#include <unistd.h>

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "config/exercise.hpp"
#include "dynamics/atmosphere.hpp"
#include "node/sweep/listener_loads.hpp"
#include "node/sweep/simulated_network.hpp"
#include "node/sweep/sweep_engine.hpp"
#include "node/sweep/sweep_grid.hpp"
#include "tests/node/command.hpp"
#include "tests/node/own_network.hpp"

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

// Straight and level A-4s flying north at 200 m/s, 3000 m up, one at each (north, east) start
// (ids 1, 2, ...), and the given [sweep] lines: every one a receiving node.
fs::path northbound(const fs::path& dir, const std::vector<std::pair<double, double>>& starts,
                    const std::string& sweep) {
  std::ostringstream s;
  s << "[exercise]\naircraft_files = [\"" DISNODE_SOURCE_DIR "/config/aircraft/a4.dat\"]\n";
  for (std::size_t i = 0; i < starts.size(); ++i) {
    s << "[[aircraft]]\nid = " << i + 1 << "\ntype = 4\nstatus = 1\nposition_ned_m = ["
      << starts[i].first << ", " << starts[i].second << ", -3000.0]\nairspeed_mps = " << kSpeedMps
      << "\nbank_deg = 0.0\n";
  }
  s << "[sweep]\n" << sweep;
  std::ofstream(dir / "north.toml") << s.str();
  return dir / "north.toml";
}

TEST_F(Sweep, EachNodeHearsTheCellsAroundItAndACrossingIsSentAtOnce) {
  // 1 and 3 are 4 km apart, 2 and 4 6 km apart, the pairs 94 km and more apart; 5 crosses from
  // cell 0 into cell 1 (north) 2.5 s after the start. Straight flight sends only heartbeats: the
  // first PDU and one every 5 s after the last, 5 in 20 s (for 5 with cells: at 0 and at the
  // crossing, then at 7.5, 12.5 and 17.5 s).
  const fs::path path =
      northbound(dir_,
                 {{1000.0, 1000.0},
                  {1000.0, 101000.0},
                  {1000.0, 5000.0},
                  {1000.0, 95000.0},
                  {9500.0, 300000.0}},
                 "duration_s = 20\nrate_hz = 10\nheartbeat_s = 5.0\naoi_cell_m = [0.0, 10000.0]\n"
                 "aoi_radius_m = 15000.0\n");
  const disnode::config::Exercise exercise = disnode::config::load_exercise(path);
  const disnode::config::SweepAxes& axes = *exercise.sweep;
  ASSERT_EQ(grid_size(axes), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    TruthFlight truth(exercise, axes.rate_hz);
    ConfigurationRun run(truth, exercise.network, configuration_at(axes, c), axes.seed, false, 5);
    TruthBlock block;
    truth.fly(201, block);
    run.run(block);
    run.finish();
    const std::span<const ListenerLoad> heard = run.listeners().loads();
    ASSERT_EQ(heard.size(), 5u);
    std::vector<std::uint64_t> sent;
    for (const AircraftLoad& load : run.loads()) sent.push_back(load.pdus);
    EXPECT_EQ(sent, (std::vector<std::uint64_t>{5, 5, 5, 5, 5})) << c;
    const std::uint64_t all = 25;
    for (std::size_t n = 0; n < 5; ++n) {
      // a node never hears its own PDUs; the denominator is every other aircraft's
      EXPECT_EQ(heard[n].others_pdus, all - sent[n]) << c << " node " << n;
    }
    if (c == 0) {
      // one group: every node hears every PDU but its own
      for (std::size_t n = 0; n < 5; ++n) EXPECT_EQ(heard[n].pdus, all - sent[n]) << n;
      EXPECT_TRUE(run.listeners().cells_traffic().empty());
      continue;
    }
    // cells of 10 km, 15 km of interest: 1 and 3 hear each other only, 2 and 4 each other only,
    // 5 nobody; its crossing PDU goes to its new cell and its old one
    EXPECT_EQ(heard[0].pdus, 5u);
    EXPECT_EQ(heard[2].pdus, 5u);
    EXPECT_EQ(heard[1].pdus, 5u);
    EXPECT_EQ(heard[3].pdus, 5u);
    EXPECT_EQ(heard[4].pdus, 0u);
    EXPECT_EQ(heard[0].frame_bytes, 5u * 186u);
    const auto crossing =
        std::find_if(run.timeline().begin(), run.timeline().end(),
                     [](const SendEvent& e) { return e.reason == SendReason::cell_change; });
    ASSERT_NE(crossing, run.timeline().end());
    EXPECT_EQ(crossing->aircraft, 4u);
    EXPECT_NEAR(crossing->t_s, 2.5, 0.1 + 1e-9);
    // cell traffic: 5's PDUs in its cells (0, 30) and (1, 30), the crossing in both
    const auto& cells = run.listeners().cells_traffic();
    ASSERT_TRUE(cells.contains({0, 30}) && cells.contains({1, 30}));
    EXPECT_EQ(cells.at({0, 30}).pdus, 2u);  // the first PDU, the crossing's copy
    EXPECT_EQ(cells.at({1, 30}).pdus, 4u);  // the crossing, three heartbeats
    std::uint64_t carried = 0;
    for (const auto& [cell, traffic] : cells) carried += traffic.pdus;
    EXPECT_EQ(carried, 26u);  // every PDU once, the crossing twice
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
std::vector<std::byte> numbered_bytes(std::uint64_t n) {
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
    link.send(numbered_bytes(n), static_cast<double>(n));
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
    link.send(numbered_bytes(static_cast<std::uint64_t>(n)), t);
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
    "loss = [0.0, 0.3]\nlatency_ms = 9\njitter_ms = 4.5\nduplicate = 0.1\nreorder = 0.1\n";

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
            "rate_change_threshold_dps,heartbeat_s,fixed_rate_hz,loss,latency_ms,jitter_ms,"
            "duplicate,reorder,aoi_cell_m,aoi_radius_m,entity,marking,pdus,pdus_per_s,bytes_per_s,"
            "peak_pdus_per_s,"
            "peak_bytes_per_s,held_fraction,rms_position_error_m,max_position_error_m,"
            "rms_orientation_error_deg,max_orientation_error_deg");
  // 8 configurations, each two aircraft and `all`; the marking with a comma is quoted
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 1 + 8 * 3);
  EXPECT_NE(results.find("\"A, 1\""), std::string::npos);
  EXPECT_NE(results.find("7,RVB,2,3,1,5,0,0.3,9,4.5,0.1,0.1,0,20000,all,,"), std::string::npos)
      << results;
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
    ASSERT_EQ(cells.size(), 26u) << line;
    const long long pdus = std::stoll(cells[16]);
    EXPECT_DOUBLE_EQ(std::stod(cells[17]), static_cast<double>(pdus) / 20.0) << line;
    EXPECT_DOUBLE_EQ(std::stod(cells[18]), static_cast<double>(pdus) * 186.0 / 20.0) << line;
    // 21 windows of 1 s cover the 20 s run's frames: the busiest holds at least a 21st of the
    // PDUs, 186 bytes each
    EXPECT_GE(std::stod(cells[19]) * 21.0, static_cast<double>(pdus)) << line;
    EXPECT_DOUBLE_EQ(std::stod(cells[20]), std::stod(cells[19]) * 186.0) << line;
    if (cells[14] != "all") {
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
  std::string many_thresholds = "[0.1";
  for (int k = 2; k <= 200; ++k) many_thresholds += ", " + std::to_string(k) + ".0";
  std::string many_losses = "[0.0";
  for (int k = 1; k < 100; ++k) many_losses += ", " + std::to_string(k * 0.01);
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
      {"aoi_cell_m = [0.0, -5.0]\n", "s.toml:11: sweep.aoi_cell_m[1]: expected a number >= 0"},
      {"[sweep.crowd]\ncount = 0\n", "s.toml:12: sweep.crowd.count: expected an integer in"},
      {"[sweep.crowd]\ncount = 10\nside_km = 5\n", "sweep.crowd.side_km: unknown key"},
      // longer than `disnode fly` flies, or a grid of too many aircraft-frames
      {"duration_s = 1e300\n", "s.toml:11: sweep.duration_s: expected a number in (0, 1e+07]"},
      {"duration_s = 1e12\n", "s.toml:11: sweep.duration_s: expected a number in (0, 1e+07]"},
      {"duration_s = 1e7\nrate_hz = 1000\n",
       "s.toml:11: sweep.duration_s: expected at most 1e+09 frames a configuration"},
      {"duration_s = 1e6\nposition_threshold_m = " + many_thresholds + "]\nloss = " + many_losses +
           "]\n",
       "s.toml:11: sweep.duration_s: expected at most 1e+12 aircraft-frames over the grid"},
  };
  for (const Case& c : cases) {
    const fs::path s = scenario(0.0, c.sweep);
    const auto r =
        disnode::testing::run_disnode("sweep " + s.string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.status, 2) << c.sweep << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out"));  // before anything ran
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

// A CSV file of the sweep as rows of named cells (quotes removed).
using Row = std::map<std::string, std::string>;
std::vector<Row> read_rows(const fs::path& path) {
  std::istringstream lines(read_file(path));
  std::vector<std::vector<std::string>> table;
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"') {
        if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
          cells.back() += '"';
          ++i;
        } else {
          quoted = !quoted;
        }
      } else if (c == ',' && !quoted) {
        cells.emplace_back();
      } else {
        cells.back() += c;
      }
    }
    table.push_back(cells);
  }
  std::vector<Row> rows;
  for (std::size_t k = 1; k < table.size(); ++k) {
    Row row;
    for (std::size_t j = 0; j < table[0].size() && j < table[k].size(); ++j) {
      row[table[0][j]] = table[k][j];
    }
    rows.push_back(row);
  }
  return rows;
}

// the `all` row of a configuration
Row all_row(const std::vector<Row>& rows, int config) {
  for (const Row& r : rows) {
    if (r.at("config") == std::to_string(config) && r.at("entity") == "all") return r;
  }
  return {};
}

TEST_F(Sweep, TotalLossLeavesTheErrorEmptyAndOutOfThePlots) {
  const fs::path s = scenario(20.0, "duration_s = 20\ndr_algorithm = \"FPW\"\nloss = [0.0, 1.0]\n");
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " +
                                               (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<Row> rows = read_rows(dir_ / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const Row& row : rows) {
    const bool lost = row.at("loss") == "1";
    // the receiver held the aircraft in every frame, or in none
    EXPECT_EQ(row.at("held_fraction"), lost ? "0" : "1") << row.at("config");
    for (const char* error : {"rms_position_error_m", "max_position_error_m",
                              "rms_orientation_error_deg", "max_orientation_error_deg"}) {
      EXPECT_EQ(row.at(error).empty(), lost) << row.at("config") << " " << error;
    }
  }
  // the plots and the non-dominated set leave the configuration out
  const auto drawn = nlohmann::json::parse(read_file(dir_ / "out" / "plots" / "plots.json"));
  bool tradeoff = false;
  for (const auto& plot : drawn) {
    if (plot["png"] != "plots/tradeoff.png") continue;
    tradeoff = true;
    EXPECT_EQ(plot["non_dominated"], nlohmann::json::array({0})) << plot.dump();
  }
  EXPECT_TRUE(tradeoff);
  EXPECT_NE(read_file(dir_ / "out" / "report.md").find("| 1 | 1 | "), std::string::npos);
}

TEST_F(Sweep, ForceOnAGridTooLargeToHoldIsRefusedClearly) {
  const std::string forty = [] {
    std::string list = "[1.0";
    for (int k = 2; k <= 40; ++k) list += ", " + std::to_string(k) + ".0";
    return list + "]";
  }();
  std::string sweep = "duration_s = 0.02\n";
  for (const char* axis : {"position_threshold_m", "orientation_threshold_deg", "heartbeat_s",
                           "rate_change_threshold_dps", "latency_ms", "jitter_ms"}) {
    sweep += std::string(axis) + " = " + forty + "\n";
  }
  const fs::path s = scenario(0.0, sweep);
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --force --quiet --out " +
                                               (dir_ / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("4096000000 configurations of 1 aircraft hold about"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--shard K/N"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(SweepGrid, ShardRangesOfHugeCountsStayExact) {
  // floor(10 k / N), by hand
  constexpr std::size_t n = std::size_t{1} << 62;
  EXPECT_EQ(shard_range({n, n}, 10).begin, 9u);
  EXPECT_EQ(shard_range({n, n}, 10).end, 10u);
  EXPECT_EQ(shard_range({n / 2, n}, 10).begin, 4u);
  EXPECT_EQ(shard_range({n / 2, n}, 10).end, 5u);
  EXPECT_EQ(shard_range({1, n}, 10).end, 0u);
  constexpr std::size_t most = std::numeric_limits<std::size_t>::max();
  EXPECT_EQ(shard_range({most, most}, most).begin, most - 1);
  EXPECT_EQ(shard_range({most, most}, most).end, most);
  EXPECT_EQ(shard_range({most - 1, most}, most).end, most - 1);
  EXPECT_EQ(shard_range({2, 3}, 8).begin, 2u);  // floor(8/3), floor(16/3)
  EXPECT_EQ(shard_range({2, 3}, 8).end, 5u);
}

TEST_F(Sweep, TheLastOfAHugeNumberOfShardsRunsTheLastConfiguration) {
  const fs::path s = with_second_aircraft(scenario(20.0, kGrid));
  const std::string n = std::to_string(std::size_t{1} << 62);
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --shard " + n +
                                               "/" + n + " --out " + (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<Row> rows = read_rows(dir_ / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (const Row& row : rows) EXPECT_EQ(row.at("config"), "7");
  const auto manifest = nlohmann::json::parse(read_file(dir_ / "out" / "sweep.json"));
  EXPECT_EQ(manifest["first"], 7);
  EXPECT_EQ(manifest["end"], 8);
}

// Three shards of kGrid in dir/part1..3, each a fresh copy from `clean`.
class SweepMerge : public Sweep {
 protected:
  void SetUp() override {
    Sweep::SetUp();
    const fs::path s = with_second_aircraft(scenario(20.0, kGrid));
    for (const char* k : {"1", "2", "3"}) {
      const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --shard " + k +
                                                   "/3 --out " + (dir_ / "clean" / k).string());
      ASSERT_EQ(r.status, 0) << r.output;
    }
  }
  // fresh parts; returns "part1 part2 part3"
  std::string fresh_parts() {
    fs::remove_all(dir_ / "parts");
    fs::create_directories(dir_ / "parts");
    std::string parts;
    for (const char* k : {"1", "2", "3"}) {
      fs::copy(dir_ / "clean" / k, dir_ / "parts" / k, fs::copy_options::recursive);
      parts += (dir_ / "parts" / k).string() + " ";
    }
    return parts;
  }
  fs::path part(const char* k, const char* name) const { return dir_ / "parts" / k / name; }
};

// The file cut to the bytes before `at(text)`.
void cut(const fs::path& path, const std::function<std::size_t(const std::string&)>& at) {
  const std::string text = read_file(path);
  std::ofstream(path) << text.substr(0, at(text));
}

// Another part's file in place of this one.
void swap_in(const fs::path& from, const fs::path& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

TEST_F(SweepMerge, EveryPartIsCheckedAgainstItsManifestAndNothingIsWrittenOnAFault) {
  struct Case {
    const char* what;
    std::function<void()> spoil;
    std::string expected;
  };
  const std::string results_2 = part("2", "results.csv").string();
  const std::vector<Case> cases = {
      {"emptied results.csv",
       [&] {
         cut(part("2", "results.csv"), [](const std::string& t) { return t.find('\n') + 1; });
       },
       part("2", "results.csv").string() + ":1: ends before configuration 2's row of aircraft 1"},
      {"swapped results.csv", [&] { swap_in(part("1", "results.csv"), part("2", "results.csv")); },
       part("2", "results.csv").string() + ":2: expected configuration 2's row of aircraft 1"},
      {"truncated results.csv",
       [&] { cut(part("2", "results.csv"), [](const std::string& t) { return t.size() - 7; }); },
       part("2", "results.csv").string() + ":"},
      {"swapped timeline.csv",
       [&] { swap_in(part("1", "timeline.csv"), part("3", "timeline.csv")); },
       part("3", "timeline.csv").string() + ":2: expected a configuration of this part"},
      {"another scenario",
       [&] {
         std::string text = read_file(part("3", "sweep.json"));
         const std::size_t at = text.find("\"scenario_hash\": \"") + 18;
         text[at] = text[at] == '0' ? '1' : '0';
         std::ofstream(part("3", "sweep.json")) << text;
       },
       part("3", "sweep.json").string() + ": of another sweep (its scenario_hash differs"},
      {"a type-confused sweep.json",
       [&] {
         auto m = nlohmann::ordered_json::parse(read_file(part("3", "sweep.json")));
         m["first"] = "5";
         std::ofstream(part("3", "sweep.json")) << m.dump(2);
       },
       part("3", "sweep.json").string() + ": \"first\": expected an integer >= 0, got string"},
      {"a part's range beyond the grid",
       [&] {
         auto m = nlohmann::ordered_json::parse(read_file(part("3", "sweep.json")));
         m["end"] = 9;
         std::ofstream(part("3", "sweep.json")) << m.dump(2);
       },
       part("3", "sweep.json").string() + ": expected first <= end <= configurations"},
      {"a FIFO as sweep.json",
       [&] {
         fs::remove(part("2", "sweep.json"));
         ASSERT_EQ(::mkfifo(part("2", "sweep.json").c_str(), 0600), 0);
       },
       part("2", "sweep.json").string() + ": expected a regular file"},
      {"/dev/zero as results.csv",
       [&] {
         fs::remove(part("2", "results.csv"));
         fs::create_symlink("/dev/zero", part("2", "results.csv"));
       },
       part("2", "results.csv").string() + ": expected a regular file"},
      {"a line without end",
       [&] { std::ofstream(part("2", "timeline.csv")) << std::string(10000, 'x'); },
       part("2", "timeline.csv").string() + ":1: expected lines of at most 4096 bytes"},
  };
  for (const Case& c : cases) {
    const std::string parts = fresh_parts();
    c.spoil();
    // an earlier merge's files stay as they were
    fs::remove_all(dir_ / "merged");
    fs::create_directories(dir_ / "merged");
    std::ofstream(dir_ / "merged" / "results.csv") << "earlier\n";
    auto r = disnode::testing::run_disnode("sweep --quiet --merge " + parts + "--out " +
                                           (dir_ / "merged").string());
    EXPECT_EQ(r.status, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find("--merge: " + c.expected), std::string::npos)
        << c.what << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(read_file(dir_ / "merged" / "results.csv"), "earlier\n") << c.what;
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& f : fs::directory_iterator(dir_ / "merged")) ++files;
    EXPECT_EQ(files, 1u) << c.what;

    // into a directory that did not exist: none is left
    r = disnode::testing::run_disnode("sweep --quiet --merge " + parts + "--out " +
                                      (dir_ / "new").string());
    EXPECT_EQ(r.status, 2) << c.what;
    EXPECT_FALSE(fs::exists(dir_ / "new")) << c.what;
  }

  // the parts unspoilt merge
  const auto r = disnode::testing::run_disnode("sweep --quiet --merge " + fresh_parts() + "--out " +
                                               (dir_ / "merged").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_rows(dir_ / "merged" / "results.csv").size(), 8u * 3u);
}

// One sweep with two heartbeat-only aircraft flying straight side by side (RVB).
fs::path two_straight(const fs::path& path, bool stagger) {
  std::string text = read_file(path);
  text.insert(
      text.find("[sweep]"),
      "[[aircraft]]\nid = 2\ntype = 4\nstatus = 1\nposition_ned_m = [0.0, 3000.0, -3000.0]\n"
      "airspeed_mps = 200.0\nbank_deg = 0.0\n");
  if (stagger) text += "heartbeat_stagger = true\n";
  std::ofstream(path) << text;
  return path;
}

// The most sends of one configuration (and aircraft, or all of them: "") within 1 s, from
// timeline.csv: an independent count of the busiest second.
long busiest_second(const std::vector<Row>& timeline, const std::string& config,
                    const std::string& entity) {
  std::vector<double> t;
  for (const Row& e : timeline) {
    if (e.at("config") == config && (entity.empty() || e.at("entity") == entity)) {
      t.push_back(std::stod(e.at("t")));
    }
  }
  long most = 0;
  for (std::size_t i = 0, j = 0; j < t.size(); ++j) {
    while (t[j] - t[i] > 1.0 - 1e-6) ++i;
    most = std::max(most, static_cast<long>(j - i + 1));
  }
  return most;
}

TEST_F(Sweep, PeakLoadIsTheBusiestSecondAndStaggeringSpreadsTheHeartbeats) {
  const std::string rules =
      "duration_s = 20\ndr_algorithm = \"RVB\"\nheartbeat_s = 5.0\nposition_threshold_m = 1.0\n";
  for (const bool stagger : {false, true}) {
    const fs::path s = two_straight(scenario(0.0, rules), stagger);
    const fs::path out = dir_ / (stagger ? "staggered" : "together");
    const auto r =
        disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::vector<Row> rows = read_rows(out / "results.csv");
    const std::vector<Row> timeline = read_rows(out / "timeline.csv");
    ASSERT_EQ(rows.size(), 3u);
    // both start in frame 0: the busiest second holds both initial PDUs, 186 bytes each
    EXPECT_EQ(rows[2].at("peak_pdus_per_s"), "2");
    EXPECT_EQ(rows[2].at("peak_bytes_per_s"), "372");
    EXPECT_EQ(rows[0].at("peak_pdus_per_s"), "1");
    EXPECT_EQ(rows[2].at("pdus"), "10");  // 0, 5, 10, 15, 20 s or the staggered ones
    std::vector<double> second;           // aircraft 2's sends
    std::set<double> first;
    for (const Row& e : timeline) {
      const double t_s = std::stod(e.at("t"));
      if (e.at("entity") == "2") {
        second.push_back(t_s);
      } else {
        first.insert(t_s);
      }
    }
    ASSERT_EQ(second.size(), 5u);
    // together: every heartbeat in one frame; staggered: aircraft 2's half a period early
    const double expected_s = stagger ? 2.5 : 5.0;
    EXPECT_NEAR(second[1], expected_s, 1.5 / 60) << stagger;
    for (std::size_t k = 1; k < second.size(); ++k) {
      EXPECT_EQ(first.count(second[k]) == 1, !stagger) << second[k];
      if (k > 1) {
        EXPECT_NEAR(second[k] - second[k - 1], 5.0, 1.5 / 60);
      }
    }
    EXPECT_EQ(busiest_second(timeline, "0", ""), 2);
  }

  // a grid with threshold sends: the busiest second against its own count from timeline.csv
  const fs::path s = with_second_aircraft(scenario(20.0, kGrid, "grid.toml"));
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " +
                                               (dir_ / "grid").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<Row> timeline = read_rows(dir_ / "grid" / "timeline.csv");
  for (const Row& row : read_rows(dir_ / "grid" / "results.csv")) {
    const std::string entity = row.at("entity") == "all" ? "" : row.at("entity");
    EXPECT_EQ(std::stol(row.at("peak_pdus_per_s")),
              busiest_second(timeline, row.at("config"), entity))
        << row.at("config") << " " << row.at("entity");
  }
}

// The width and height of a PNG, from its IHDR chunk.
std::pair<std::uint32_t, std::uint32_t> png_size(const fs::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() < 24 || bytes.compare(1, 3, "PNG") != 0) return {0, 0};
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST_F(Sweep, PlotsAreReadableAndEveryLabelNamesTheSettingsThatVary) {
  // two axes vary: loss and jitter_ms; the position rule is off or on, and the orientation
  // rule off
  const fs::path s = with_second_aircraft(scenario(
      20.0,
      "duration_s = 20\ndr_algorithm = \"FPW\"\nloss = [0.0, 0.2]\njitter_ms = [0.0, 30.0]\n"
      "latency_ms = 50\norientation_threshold_deg = 0\n"));
  auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " +
                                         (dir_ / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<Row> rows = read_rows(dir_ / "out" / "results.csv");
  const auto drawn = nlohmann::json::parse(read_file(dir_ / "out" / "plots" / "plots.json"));
  std::set<std::string> names;
  for (const auto& plot : drawn) {
    const std::string png = plot["png"], svg_path = plot["svg"];
    names.insert(png);
    // at least 1000 x 640 px, an SVG beside it with the text of the title and legend
    const auto [width, height] = png_size(dir_ / "out" / png);
    EXPECT_GE(width, 1000u) << png;
    EXPECT_GE(height, 640u) << png;
    const std::string svg = read_file(dir_ / "out" / svg_path);
    ASSERT_FALSE(svg.empty()) << svg_path;
    const std::string title = plot["title"];
    EXPECT_EQ(title.rfind("s: ", 0), 0u) << title;  // the scenario's name
    EXPECT_NE(svg.find(title.substr(0, title.find('\n'))), std::string::npos) << title;
    EXPECT_NE(title.find("Held fixed:"), std::string::npos) << title;
    EXPECT_NE(title.find("latency_ms 50"), std::string::npos) << title;
    EXPECT_NE(title.find("orientation_threshold_deg off"), std::string::npos) << title;
    for (const std::string label : plot["legend"]) {
      EXPECT_NE(svg.find(label), std::string::npos) << png << ": " << label;
    }
  }
  EXPECT_TRUE(names.count("plots/error_vs_loss.png"));
  EXPECT_TRUE(names.count("plots/error_vs_jitter_ms.png"));
  for (const auto& plot : drawn) {
    // each chosen configuration's label names its loss and jitter
    if (plot["png"] == "plots/rate_over_time.png" || plot["png"] == "plots/intervals.png") {
      ASSERT_FALSE(plot["legend"].empty());
      for (const std::string label : plot["legend"]) {
        for (std::size_t at = 0; (at = label.find("config ", at)) != std::string::npos; ++at) {
          const int config = std::stoi(label.substr(at + 7));
          const Row all = all_row(rows, config);
          EXPECT_NE(label.find("loss " + all.at("loss") + ", jitter_ms " + all.at("jitter_ms")),
                    std::string::npos)
              << label;
        }
      }
    }
    // the lines against loss are one per jitter, named so
    if (plot["png"] == "plots/error_vs_loss.png") {
      EXPECT_EQ(plot["legend"], nlohmann::json::array({"jitter_ms 0", "jitter_ms 30"}))
          << plot.dump();
    }
    // the histogram's axes hold every bar: counts of 1 above the bottom
    if (plot["png"] == "plots/intervals.png") {
      EXPECT_EQ(plot["yscale"], "log");
      EXPECT_LT(plot["ylim"][0].get<double>(), 1.0);
    }
  }

  // a rule switched off is drawn apart and labelled "off"; the log axis labelled every decade
  const fs::path thresholds = scenario(
      20.0, "duration_s = 20\ndr_algorithm = \"FPW\"\nposition_threshold_m = [0.0, 0.5, 2.0]\n",
      "t.toml");
  r = disnode::testing::run_disnode("sweep " + thresholds.string() + " --quiet --out " +
                                    (dir_ / "t").string());
  ASSERT_EQ(r.status, 0) << r.output;
  bool found = false;
  for (const auto& plot : nlohmann::json::parse(read_file(dir_ / "t" / "plots" / "plots.json"))) {
    if (plot["png"] != "plots/pdus_vs_position_threshold_m.png") continue;
    found = true;
    EXPECT_EQ(plot["xscale"], "log");
    EXPECT_EQ(plot["xticklabels"], nlohmann::json::array({"off", "0.1", "1", "10"})) << plot.dump();
  }
  EXPECT_TRUE(found);
}

TEST_F(Sweep, AFailedWriteLeavesTheEarlierFilesWhole) {
  const fs::path s = scenario(0.0, "duration_s = 5\n");
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "results.csv") << "earlier\n";
  // timeline.csv cannot be written: a directory stands in the way of its temporary name
  fs::create_directories(dir_ / "out" / "timeline.csv.partial");
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --out " +
                                               (dir_ / "out").string());
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("timeline.csv.partial"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(dir_ / "out" / "results.csv"), "earlier\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "results.csv.partial"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "sweep.json"));
}

TEST_F(Sweep, ALiveRunThatFailsExitsOneNamingItsLog) {
  // a heartbeat of 0 is a rule switched off for the simulation, but no setting for a node: the
  // live run's `disnode run` refuses it (exit 2), and for the sweep that is a failure (exit 1)
  const fs::path s = file("s.toml", "[exercise]\naircraft_files = [\"" DISNODE_SOURCE_DIR
                                    "/config/aircraft/a4.dat\"]\n[network]\ngroup = \"" +
                                        disnode::testing::own_group(1) + "\"\nport = " +
                                        std::to_string(disnode::testing::own_port(1)) +
                                        "\n[sweep]\nduration_s = 5\nheartbeat_s = 0\n");
  const fs::path log = dir_ / "out" / "live" / "config_0" / "node.log";
  const auto r = disnode::testing::run_disnode("sweep " + s.string() + " --quiet --live 1 --out " +
                                               (dir_ / "out").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(r.output, "error: live run of configuration 0 failed (exit status 2; see " +
                          log.string() + ")\n");
  EXPECT_NE(read_file(log).find("network.heartbeat_s: a node needs a heartbeat"),
            std::string::npos);
}

}  // namespace
