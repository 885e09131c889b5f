// `disnode fly` as a user runs it: the CSV contract, determinism, the orientation methods
// agreeing away from the vertical, and exit status 2 with a message for every kind of bad input.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "node/net/pcap.hpp"
#include "pdu/entity_state.hpp"
#include "tests/node/command.hpp"

namespace {

namespace fs = std::filesystem;

using disnode::testing::kConfig;
const std::string kHeader =
    "t,id,x_n,y_e,z_d,u,v,w,p,q,r,q0,q1,q2,q3,psi,theta,phi,alpha,beta,vt,rpm,thrust,"
    "elevator,aileron,rudder,throttle";

using Result = disnode::testing::CommandResult;

Result run(const std::string& args) {
  return disnode::testing::run_disnode(args);
}

using disnode::testing::read_file;

class FlyCommand : public disnode::testing::ScratchDirectoryTest {
 protected:
  FlyCommand() : ScratchDirectoryTest("fly_test") {}
};

TEST_F(FlyCommand, WritesOneRowPerAircraftPerFrameWithTheContractHeader) {
  const fs::path out = dir_ / "mixed.csv";
  const Result r =
      run("fly " + kConfig + "/exercises/mixed.toml --duration 2 --rate 50 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream csv(read_file(out));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, kHeader);
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 26) << line;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 5u * (2 * 50 + 1));  // five aircraft, frames 0..100
}

TEST_F(FlyCommand, SameRunTwiceGivesByteIdenticalCsv) {
  const std::string args = "fly " + kConfig + "/exercises/a4_solo.toml --duration 20 --out ";
  ASSERT_EQ(run(args + (dir_ / "a.csv").string()).status, 0);
  ASSERT_EQ(run(args + (dir_ / "b.csv").string()).status, 0);
  const std::string a = read_file(dir_ / "a.csv");
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, read_file(dir_ / "b.csv"));
}

TEST_F(FlyCommand, EulerAndQuaternionMethodsAgreeInLevelFlight) {
  const std::string args = "fly " + kConfig + "/exercises/a4_solo.toml --duration 4 --out ";
  ASSERT_EQ(run(args + (dir_ / "q.csv").string()).status, 0);
  ASSERT_EQ(run(args + (dir_ / "e.csv").string() + " --orientation euler").status, 0);
  std::istringstream q(read_file(dir_ / "q.csv")), e(read_file(dir_ / "e.csv"));
  std::string lq, le;
  std::getline(q, lq);
  std::getline(e, le);
  double max_diff_m = 0;
  while (std::getline(q, lq) && std::getline(e, le)) {
    std::vector<double> a, b;
    std::istringstream sa(lq), sb(le);
    for (std::string f; std::getline(sa, f, ',');) a.push_back(std::stod(f));
    for (std::string f; std::getline(sb, f, ',');) b.push_back(std::stod(f));
    for (int k = 2; k <= 4; ++k) max_diff_m = std::max(max_diff_m, std::abs(a[k] - b[k]));
  }
  EXPECT_LT(max_diff_m, 0.05);  // the same flight to centimetres over 4 s
}

TEST_F(FlyCommand, BadInputExitsTwoWithAMessage) {
  const fs::path bad_dat = file("bad.dat", "Specification Record\n4 /type aircraft/\nx /jet/\n");
  const fs::path bad_toml = file("bad.toml", "[exercise]\naircraft_files = 3\n");
  const struct {
    std::string args, expected;
  } cases[] = {
      {"fly " + (dir_ / "missing.toml").string(), "no such file"},
      {"fly " + bad_dat.string(), "bad.dat:3"},
      {"fly " + bad_toml.string(), "aircraft_files"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --orientation sideways", "sideways"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --duration -1", "duration"},
      // a folder that cannot be made: its parent is a file
      {"fly " + kConfig + "/exercises/a4_solo.toml --out " + kConfig +
           "/exercises/a4_solo.toml/x.csv",
       "cannot create the folder"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --dis-version 5", "dis-version"},
      {"fly", "input"},
      {"teleport", "teleport"},
  };
  for (const auto& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST_F(FlyCommand, PdusAreTheSendPolicysInBothVersionsAndTsharkReadsThemCleanly) {
  // the paper's A-4 record is a steady level turn, announced with RVB: only heartbeats go out
  for (const int version : {6, 7}) {
    const fs::path pcap = dir_ / ("a4_v" + std::to_string(version) + ".pcap");
    const Result r = run("fly " + kConfig + "/aircraft/a4.dat --duration 20 --out " +
                         (dir_ / "a4.csv").string() + " --pdus " + pcap.string() +
                         " --dis-version " + std::to_string(version));
    ASSERT_EQ(r.status, 0) << r.output;
    disnode::node::PcapReader reader(pcap);
    disnode::node::PcapRecord record;
    std::vector<double> times;
    while (reader.next(record)) {
      disnode::pdu::EntityState pdu;
      ASSERT_EQ(disnode::pdu::decode_entity_state(record.payload, pdu).status,
                disnode::pdu::DecodeStatus::ok);
      EXPECT_EQ(static_cast<int>(pdu.header.protocol_version), version);
      EXPECT_EQ(pdu.dead_reckoning.algorithm, 8);  // RVB
      EXPECT_EQ(record.destination.port, 3000);
      times.push_back(record.time_s);
    }
    EXPECT_EQ(times, (std::vector<double>{0, 5, 10, 15, 20}));

    // Wireshark's dissector as a second decoder: all DIS, nothing malformed
    const std::string tshark = "tshark -r " + pcap.string() + " -Y '!dis || _ws.malformed' 2>&1";
    std::FILE* p = popen(tshark.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string complaints;
    char line[512];
    while (std::fgets(line, sizeof line, p) != nullptr) {
      if (std::string(line).find("Running as user") == std::string::npos) complaints += line;
    }
    EXPECT_EQ(pclose(p), 0);
    EXPECT_EQ(complaints, "");
  }
}

TEST_F(FlyCommand, ADiveCrashesIntoTheGroundIsFrozenReportedAndAnnouncedDestroyed) {
  // the hostile round's dive: it crossed the ground at 15.8 s and flew on 14 km underground
  const fs::path controls = file("dive.csv", "t,elevator,aileron,rudder,throttle\n2,0.15,,,0\n");
  const fs::path out = dir_ / "dive.csv.out", pcap = dir_ / "dive.pcap";
  const Result r = run("fly " + kConfig + "/exercises/a4_solo.toml --duration 60 --controls " +
                       controls.string() + " --out " + out.string() + " --pdus " + pcap.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("aircraft 1 crashed into the ground at t = 15."), std::string::npos)
      << r.output;

  // never below the ground; after the crash every row the same place, at rest
  std::istringstream csv(read_file(out));
  std::string line, last_row;
  std::getline(csv, line);
  double deepest_m = -1e9;
  std::vector<std::string> resting;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 27u) << line;
    deepest_m = std::max(deepest_m, std::stod(f[4]));
    if (std::stod(f[0]) > 20) resting.push_back(line.substr(line.find(',')));  // without t
  }
  EXPECT_EQ(deepest_m, 0.0);
  ASSERT_FALSE(resting.empty());
  EXPECT_EQ(std::count(resting.begin(), resting.end(), resting.front()), resting.size());

  // the PDUs: before the crash no damage, from it on "destroyed" (appearance bits 3-4 = 3)
  disnode::node::PcapReader reader(pcap);
  disnode::node::PcapRecord record;
  bool destroyed = false;
  double first_destroyed_s = -1;
  while (reader.next(record)) {
    disnode::pdu::EntityState pdu;
    ASSERT_EQ(disnode::pdu::decode_entity_state(record.payload, pdu).status,
              disnode::pdu::DecodeStatus::ok);
    const std::uint32_t damage = pdu.appearance >> 3 & 3;
    if (destroyed) {
      EXPECT_EQ(damage, 3u) << "at " << record.time_s;
    }
    if (!destroyed && damage == 3) first_destroyed_s = record.time_s;
    destroyed = destroyed || damage == 3;
    if (!destroyed) {
      EXPECT_EQ(damage, 0u) << "at " << record.time_s;
    }
  }
  EXPECT_TRUE(destroyed);
  EXPECT_GT(first_destroyed_s, 15.0);
  EXPECT_LT(first_destroyed_s, 16.5);
}

TEST_F(FlyCommand, HelpDocumentsEveryOption) {
  const Result r = run("fly --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--duration", "--rate", "--controls", "--orientation", "--out",
                             "--pdus", "--dis-version"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

}  // namespace
