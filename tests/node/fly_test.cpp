// `disnode fly` as a user runs it: the CSV contract, determinism, the orientation methods
// agreeing away from the vertical, and exit status 2 with a message for every kind of bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "node/pcap.hpp"
#include "pdu/entity_state.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kConfig = DISNODE_SOURCE_DIR "/config";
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
      {"fly " + (dir_ / "missing.toml").string(), "does not exist"},
      {"fly " + bad_dat.string(), "bad.dat:3"},
      {"fly " + bad_toml.string(), "aircraft_files"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --orientation sideways", "sideways"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --duration -1", "duration"},
      {"fly " + kConfig + "/exercises/a4_solo.toml --out /nonexistent/dir/x.csv", "cannot write"},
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

TEST_F(FlyCommand, HelpDocumentsEveryOption) {
  const Result r = run("fly --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--duration", "--rate", "--controls", "--orientation", "--out",
                             "--pdus", "--dis-version"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

}  // namespace
