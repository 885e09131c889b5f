// Tests of `disnode inspect`, `record` and `replay` (node/inspect.hpp, record.hpp, replay.hpp),
// run as the real program in a subprocess, on loopback only: interface 127.0.0.1, TTL 0,
// this process's own groups and ports (tests/node/own_network.hpp, one pair per test), so ctest
// can run them in parallel.
// Independent oracles: PcapReader and tshark for what record writes, a listening Transport's
// kernel receive times for replay, jq for the JSON lines of inspect, geodetic_to_ecef (the
// inverse of what inspect uses) for the positions.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dynamics/geodesy.hpp"
#include "dynamics/units.hpp"
#include "node/net/pcap.hpp"
#include "node/net/transport.hpp"
#include "node/net/unix_clock.hpp"
#include "pdu/entity_state.hpp"
#include "pdu/pdu.hpp"
#include "pdu/timestamp.hpp"
#include "tests/node/command.hpp"
#include "tests/node/own_network.hpp"
#include "tests/pdu/samples.hpp"

namespace disnode::node {
namespace {

using namespace std::chrono_literals;
using disnode::testing::own_group;
using disnode::testing::own_port;
using disnode::testing::run_disnode;

constexpr double kGapTolFraction = 0.3;         // replay: arrival gap vs recorded gap / speed
constexpr double kStopLateS = 1.0;              // a tool's end after its duration or a signal
constexpr double kClockTolS = 0.050;            // record: kernel stamp vs the sender's clock
constexpr double kLatLonTolDeg = 1e-8;          // inspect prints 9 decimals
constexpr double kAltitudeTolM = 1e-3;          // inspect prints 4 decimals
constexpr double kSpeedTolMps = 1e-3;           // inspect prints 4 decimals
constexpr double kPrintedTimestampTolS = 2e-6;  // one DIS timestamp unit, 1.676 us, plus printing
constexpr auto kReceiveWait = 500ms;            // longest wait for a datagram that should come
constexpr auto kToolQuiet = 50ms;               // silence after which nothing more is expected
constexpr std::size_t kToolDrainCap = 10'000;

// the dead-reckoning algorithms' names in IEEE 1278.1, by their numbers on the wire
const std::map<int, std::string> kDrNames = {{1, "STATIC"}, {2, "FPW"}, {3, "RPW"},
                                             {4, "RVW"},    {5, "FVW"}, {6, "FPB"},
                                             {7, "RPB"},    {8, "RVB"}, {9, "FVB"}};

const std::string kDisnode = std::string(DISNODE_BIN_DIR) + "/disnode";

TransportSettings multicast_on(const std::string& group, int port) {
  TransportSettings settings;
  settings.group = group;
  settings.port = port;
  return settings;
}

std::string group_args(const std::string& group, int port) {
  return " --group " + group + " --port " + std::to_string(port) + " --interface 127.0.0.1";
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A scratch directory of the test, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("disnode_tools_" + std::string(test->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// disnode in a subprocess, standard error merged into the standard output we read line by line.
class Child {
 public:
  explicit Child(const std::string& args) {
    // the shell prints its pid, then becomes disnode: the pid is disnode's
    const std::string command = "echo $$; exec " + kDisnode + " " + args + " 2>&1";
    pipe_ = ::popen(command.c_str(), "r");
    std::string first;
    if (pipe_ != nullptr && read_line(first)) pid_ = std::atoi(first.c_str());
  }
  // a child still running here means the test failed early: stop it rather than wait
  ~Child() {
    if (pipe_ == nullptr) return;
    if (pid_ > 0) ::kill(pid_, SIGTERM);
    finish();
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }

  // reads lines until one contains text (true) or the output ends (false)
  bool wait_for(const std::string& text) {
    std::string line;
    while (read_line(line)) {
      lines_.push_back(line);
      if (line.find(text) != std::string::npos) return true;
    }
    return false;
  }

  // reads the rest of the output and returns the exit status (-1 if it did not exit)
  int finish() {
    std::string line;
    while (read_line(line)) lines_.push_back(line);
    const int status = ::pclose(pipe_);
    pipe_ = nullptr;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // every line read so far
  const std::vector<std::string>& lines() const { return lines_; }
  std::string text() const {
    std::string all;
    for (const std::string& line : lines_) all += line + "\n";
    return all;
  }

 private:
  bool read_line(std::string& line) {
    line.clear();
    char chunk[4096];
    while (std::fgets(chunk, sizeof chunk, pipe_) != nullptr) {
      line += chunk;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        return true;
      }
    }
    return !line.empty();
  }

  FILE* pipe_ = nullptr;
  pid_t pid_ = -1;
  std::vector<std::string> lines_;
};

// The standard output of a shell command.
std::string shell_output(const std::string& command) {
  std::string text;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return text;
  char chunk[4096];
  for (std::size_t n; (n = std::fread(chunk, 1, sizeof chunk, pipe)) > 0;) text.append(chunk, n);
  ::pclose(pipe);
  return text;
}

bool have_command(const std::string& name) {
  return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

std::vector<std::string> split_at(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

std::string to_hex(std::span<const std::byte> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text;
  for (const std::byte b : bytes) {
    text += kDigits[std::to_integer<unsigned>(b) >> 4];
    text += kDigits[std::to_integer<unsigned>(b) & 0xF];
  }
  return text;
}

// Datagram k: its size and contents differ from every other's.
std::vector<std::byte> numbered_payload(std::size_t k) {
  std::vector<std::byte> bytes(1 + 37 * k % 1400);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = static_cast<std::byte>((k * 31 + i * 7) & 0xFF);
  }
  return bytes;
}

// The payloads a transport receives, with their kernel receive times, until `expected` came (and
// nothing more within kToolQuiet) or nothing came for kReceiveWait.
std::vector<std::pair<std::vector<std::byte>, double>> receive_all(Transport& transport,
                                                                   std::size_t expected) {
  std::vector<std::pair<std::vector<std::byte>, double>> received;
  while (transport.wait_readable(received.size() < expected ? kReceiveWait : kToolQuiet)) {
    transport.receive_all(
        [&](const Datagram& d) {
          received.emplace_back(std::vector<std::byte>(d.bytes.begin(), d.bytes.end()),
                                unix_s(d.received_at));
        },
        kToolDrainCap);
  }
  return received;
}

// ---------------------------------------------------------------------------------------------
// record

TEST(Record, CapturesEveryDatagramByteForByte) {
  const std::string group = own_group(1);
  const int port = own_port(1);
  constexpr std::size_t kCount = 50;
  const ScratchDir dir;
  const std::filesystem::path out = dir / "capture.pcap";

  Child record("record --out " + out.string() + " --duration 1" + group_args(group, port));
  ASSERT_TRUE(record.wait_for("record: capturing")) << record.text();

  // the source the kernel shows is the sender's sending socket
  Transport sender(multicast_on(group, port));
  std::vector<std::vector<std::byte>> sent;
  const double before_s = unix_now_s();
  for (std::size_t k = 0; k < kCount; ++k) {
    sent.push_back(numbered_payload(k));
    ASSERT_FALSE(sender.send(sent.back()));
  }
  const double after_s = unix_now_s();

  ASSERT_EQ(record.finish(), 0) << record.text();
  EXPECT_NE(record.text().find("wrote " + std::to_string(kCount) + " datagrams"), std::string::npos)
      << record.text();
  EXPECT_NE(record.text().find("the kernel dropped 0"), std::string::npos) << record.text();

  // what PcapReader reads back: same payloads in the same order, stamped while they were sent
  const Ipv4Endpoint expected_source{{127, 0, 0, 1}, sender.sender().port()};
  const std::string expected_destination = group + ":" + std::to_string(port);
  PcapReader reader(out);
  PcapRecord r;
  std::size_t n = 0;
  while (reader.next(r)) {
    ASSERT_LT(n, kCount);
    EXPECT_TRUE(std::equal(r.payload.begin(), r.payload.end(), sent[n].begin(), sent[n].end()))
        << "record " << n;
    EXPECT_EQ(r.source, expected_source) << to_string(r.source);
    EXPECT_EQ(to_string(r.destination), expected_destination);
    EXPECT_GE(r.time_s, before_s - kClockTolS);
    EXPECT_LE(r.time_s, after_s + kClockTolS);
    ++n;
  }
  EXPECT_EQ(n, kCount);
  EXPECT_EQ(reader.skipped(), 0u);

  // what Wireshark reads: the same count, addresses and payload bytes
  if (!have_command("tshark")) GTEST_SKIP() << "tshark is not installed";
  const std::string fields =
      shell_output("tshark -r " + out.string() +
                   " -T fields -E separator=, -e ip.src -e udp.srcport -e ip.dst -e udp.dstport "
                   "-e udp.payload 2>/dev/null");
  const std::vector<std::string> rows = split_at(fields, '\n');
  ASSERT_EQ(rows.size(), kCount) << fields;
  for (std::size_t k = 0; k < kCount; ++k) {
    const std::vector<std::string> row = split_at(rows[k], ',');
    ASSERT_EQ(row.size(), 5u) << rows[k];
    EXPECT_EQ(row[0], "127.0.0.1");
    EXPECT_EQ(row[1], std::to_string(sender.sender().port()));
    EXPECT_EQ(row[2], group);
    EXPECT_EQ(row[3], std::to_string(port));
    EXPECT_EQ(row[4], to_hex(sent[k])) << "datagram " << k;
  }
}

TEST(Record, SigintWritesEverythingReceived) {
  const std::string group = own_group(2);
  const int port = own_port(2);
  constexpr std::size_t kCount = 300;
  const ScratchDir dir;
  const std::filesystem::path out = dir / "capture.pcap";

  // no duration: only the signal ends it. The burst arrives while record is stopped (SIGSTOP)
  // and SIGINT is pending when it resumes, so the datagrams are still in the socket at the stop
  Child record("record --out " + out.string() + group_args(group, port));
  ASSERT_TRUE(record.wait_for("record: capturing")) << record.text();
  ASSERT_GT(record.pid(), 0);
  Transport sender(multicast_on(group, port));
  ASSERT_EQ(::kill(record.pid(), SIGSTOP), 0);
  int stop_status = 0;
  ASSERT_EQ(::waitpid(record.pid(), &stop_status, WUNTRACED), record.pid());
  ASSERT_TRUE(WIFSTOPPED(stop_status));
  std::vector<std::vector<std::byte>> storage;
  for (std::size_t k = 0; k < kCount; ++k) storage.push_back(numbered_payload(k));
  const std::vector<std::span<const std::byte>> views(storage.begin(), storage.end());
  ASSERT_FALSE(sender.send_batch(views));
  ASSERT_EQ(::kill(record.pid(), SIGINT), 0);
  ASSERT_EQ(::kill(record.pid(), SIGCONT), 0);

  ASSERT_EQ(record.finish(), 0) << record.text();
  EXPECT_NE(record.text().find("wrote " + std::to_string(kCount) + " datagrams"), std::string::npos)
      << record.text();
  PcapReader reader(out);
  PcapRecord r;
  std::size_t n = 0;
  while (reader.next(r)) {
    ASSERT_LT(n, kCount);
    EXPECT_TRUE(
        std::equal(r.payload.begin(), r.payload.end(), storage[n].begin(), storage[n].end()))
        << "record " << n;
    ++n;
  }
  EXPECT_EQ(n, kCount);
}

TEST(Record, StopsAtItsDuration) {
  const ScratchDir dir;
  const std::filesystem::path out = dir / "quiet.pcap";
  Child record("record --out " + out.string() + " --duration 1.5" +
               group_args(own_group(12), own_port(12)));
  ASSERT_TRUE(record.wait_for("record: capturing")) << record.text();
  const auto listening = std::chrono::steady_clock::now();

  // the notice comes after the start, so the rest of the 1.5 s is a little less than all of it
  ASSERT_EQ(record.finish(), 0) << record.text();
  const double waited_s = seconds_since(listening);
  EXPECT_GT(waited_s, 1.5 - 0.1);
  EXPECT_LT(waited_s, 1.5 + kStopLateS);
  EXPECT_NE(
      record.text().find("record: wrote 0 datagrams (0 bytes) to " + out.string() + " in 1.50 s"),
      std::string::npos)
      << record.text();
  PcapRecord r;
  EXPECT_FALSE(PcapReader(out).next(r));
}

// ---------------------------------------------------------------------------------------------
// replay

// Writes one record at each offset, s after the first's time; returns their payloads.
std::vector<std::vector<std::byte>> write_at(const std::filesystem::path& path,
                                             const std::vector<double>& offsets_s) {
  const Ipv4Endpoint source{{127, 0, 0, 1}, 3000};
  const Ipv4Endpoint destination{{239, 1, 2, 3}, 3000};
  constexpr double kFirstRecordS = 1.7e9;
  PcapWriter writer(path);
  std::vector<std::vector<std::byte>> payloads;
  for (std::size_t k = 0; k < offsets_s.size(); ++k) {
    payloads.push_back(numbered_payload(k + 1));
    writer.write(kFirstRecordS + offsets_s[k], source, destination, payloads.back());
  }
  return payloads;
}

// Writes count records spacing_s apart; returns their payloads.
std::vector<std::vector<std::byte>> write_spaced(const std::filesystem::path& path,
                                                 std::size_t count, double spacing_s) {
  std::vector<double> offsets_s;
  for (std::size_t k = 0; k < count; ++k) offsets_s.push_back(spacing_s * static_cast<double>(k));
  return write_at(path, offsets_s);
}

// Replays a file of records at these offsets at a speed; they must arrive in order, each gap
// between two arrivals the gap between their recorded times (as PcapReader reads them back) /
// speed, within kGapTolFraction of it.
void check_replay(const std::string& group, int port, const std::vector<double>& offsets_s,
                  double speed) {
  const ScratchDir dir;
  const std::filesystem::path file = dir / "spaced.pcap";
  const std::vector<std::vector<std::byte>> payloads = write_at(file, offsets_s);
  std::vector<double> recorded_s;
  PcapReader reader(file);
  for (PcapRecord r; reader.next(r);) recorded_s.push_back(r.time_s);
  ASSERT_EQ(recorded_s.size(), payloads.size());

  // the listener is joined before replay starts; its kernel stamps are the arrival times
  Transport listener(multicast_on(group, port));
  const auto replay = run_disnode("replay " + file.string() + group_args(group, port) +
                                  " --ttl 0 --speed " + std::to_string(speed));
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_NE(replay.output.find("sent " + std::to_string(payloads.size()) + " datagrams"),
            std::string::npos)
      << replay.output;

  const auto received = receive_all(listener, payloads.size());
  ASSERT_EQ(received.size(), payloads.size());
  for (std::size_t k = 0; k < payloads.size(); ++k) {
    EXPECT_EQ(received[k].first, payloads[k]) << "datagram " << k;
    if (k > 0) {
      const double expected_gap_s = (recorded_s[k] - recorded_s[k - 1]) / speed;
      EXPECT_NEAR(received[k].second - received[k - 1].second, expected_gap_s,
                  kGapTolFraction * expected_gap_s)
          << "between datagrams " << k - 1 << " and " << k;
    }
  }
}

TEST(Replay, KeepsPayloadsOrderAndSpacing) {
  check_replay(own_group(3), own_port(3), {0, 0.1, 0.2, 0.3, 0.4}, 1.0);
}

TEST(Replay, SpeedDividesTheSpacing) {
  check_replay(own_group(4), own_port(4), {0, 0.2, 0.4, 0.6, 0.8}, 2.0);
}

TEST(Replay, KeepsIrregularRecordedGaps) {
  // gaps of 100, 350, 150 and 450 ms, the first record not at a whole second
  check_replay(own_group(10), own_port(10), {0.25, 0.35, 0.70, 0.85, 1.30}, 1.0);
}

TEST(Replay, SigintEndsItWithItsCounts) {
  const std::string group = own_group(11);
  const int port = own_port(11);
  const ScratchDir dir;
  const std::filesystem::path file = dir / "slow.pcap";
  write_spaced(file, 3, 10.0);

  // the first record goes at once, the second would 10 s later: the signal comes between
  Transport listener(multicast_on(group, port));
  Child replay("replay " + file.string() + group_args(group, port) + " --ttl 0");
  ASSERT_GT(replay.pid(), 0);
  ASSERT_EQ(receive_all(listener, 1).size(), 1u);
  const auto signalled = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(replay.pid(), SIGINT), 0);

  ASSERT_EQ(replay.finish(), 0) << replay.text();
  EXPECT_LT(seconds_since(signalled), kStopLateS);
  EXPECT_NE(replay.text().find("replay: sent 1 datagram ("), std::string::npos) << replay.text();
  EXPECT_NE(replay.text().find("0 send errors"), std::string::npos) << replay.text();
}

// ---------------------------------------------------------------------------------------------
// inspect

// An Entity State PDU at a geodetic position, every reported field distinct.
struct SentEntity {
  pdu::EntityState pdu;
  double latitude_deg, longitude_deg, altitude_m, speed_mps, timestamp_s;
};

SentEntity entity(std::uint16_t number, pdu::ProtocolVersion version, std::size_t records) {
  SentEntity e;
  e.latitude_deg = 36.5 + 0.25 * number;
  e.longitude_deg = -121.75 - 0.5 * number;
  e.altitude_m = 1000.0 + 250.0 * number;
  e.timestamp_s = 100.0 * number + 0.5;
  const Eigen::Vector3d location = dyn::geodetic_to_ecef(
      {e.latitude_deg * kRadPerDeg, e.longitude_deg * kRadPerDeg, e.altitude_m});
  pdu::EntityState& p = e.pdu;
  p.header.protocol_version = version;
  p.header.exercise_id = 1;
  p.header.timestamp = pdu::encode_timestamp(
      e.timestamp_s, number % 2 != 0 ? pdu::TimeReference::absolute : pdu::TimeReference::relative);
  p.entity_id = {7, static_cast<std::uint16_t>(3000 + number), number};
  p.force_id = 1;
  p.entity_type = {1, 2, 225, 1, static_cast<std::uint8_t>(number), 3, 0};
  // a 3-4-12 triangle scaled: |v| = 13 * number exactly in float
  const auto f = static_cast<float>(number);
  p.linear_velocity_ecef_mps = {3.0F * f, 4.0F * f, 12.0F * f};
  e.speed_mps = 13.0 * number;
  p.location_ecef_m = {location.x(), location.y(), location.z()};
  p.dead_reckoning.algorithm = static_cast<std::uint8_t>(number + 1);
  p.appearance = number == 3 ? std::uint32_t{1} << 23 : 0;  // bit 23: deactivated
  p.marking.assign(std::string("A\"4\\") + std::to_string(number));
  p.parameters.resize(records);
  return e;
}

std::vector<std::byte> encode(const pdu::EntityState& p) {
  std::vector<std::byte> bytes(pdu::kMaxEntityStateSize);
  bytes.resize(pdu::encode_entity_state(p, bytes));
  return bytes;
}

TEST(Inspect, JsonLinesReportEveryPdu) {
  if (!have_command("jq")) GTEST_SKIP() << "jq is not installed";
  const std::string group = own_group(5);
  const int port = own_port(5);
  const ScratchDir dir;

  Child inspect("inspect --json --duration 2" + group_args(group, port));
  ASSERT_TRUE(inspect.wait_for("inspect: listening")) << inspect.text();

  // three Entity State PDUs, another PDU type, two malformed datagrams
  const std::vector<SentEntity> entities = {entity(1, pdu::ProtocolVersion::v7, 0),
                                            entity(2, pdu::ProtocolVersion::v6, 1),
                                            entity(3, pdu::ProtocolVersion::v7, 2)};
  std::vector<std::vector<std::byte>> datagrams;
  for (const SentEntity& e : entities) datagrams.push_back(encode(e.pdu));
  std::vector<std::byte> other = encode(entities[0].pdu);
  other[2] = std::byte{20};  // a Data PDU's type (not decoded here), same header otherwise
  datagrams.push_back(other);
  const std::vector<std::byte> too_short(5, std::byte{7});
  datagrams.push_back(too_short);
  std::vector<std::byte> wrong_length = encode(entities[0].pdu);
  wrong_length[9] = std::byte{0x91};  // length field 0x0091 = 145, datagram 144
  datagrams.push_back(wrong_length);
  Transport sender(multicast_on(group, port));
  const double before_s = unix_now_s();
  for (const auto& d : datagrams) ASSERT_FALSE(sender.send(d));
  const double after_s = unix_now_s();

  ASSERT_EQ(inspect.finish(), 0) << inspect.text();
  const std::filesystem::path lines = dir / "lines.json";
  {
    std::ofstream file(lines);
    for (const std::string& line : inspect.lines()) {
      if (!line.empty() && line.front() == '{') file << line << "\n";
    }
  }

  // every line is JSON (jq fails otherwise); the PDUs, one per line, in order
  const std::string pdu_rows = shell_output(
      "jq -r 'select(.kind == \"entity_state\") | [.site, .application, .entity, .marking, "
      ".entity_type, .version, .exercise, .latitude_deg, .longitude_deg, .altitude_m, "
      ".speed_mps, .dr_algorithm, .timestamp_s, .timestamp_absolute, .deactivated, .size, "
      ".source, .t] | map(tostring) | join(\"\\t\")' " +
      lines.string());
  const std::vector<std::string> rows = split_at(pdu_rows, '\n');
  ASSERT_EQ(rows.size(), entities.size()) << inspect.text();
  for (std::size_t i = 0; i < entities.size(); ++i) {
    const SentEntity& e = entities[i];
    const pdu::EntityState& p = e.pdu;
    const std::vector<std::string> f = split_at(rows[i], '\t');
    ASSERT_EQ(f.size(), 18u) << rows[i];
    EXPECT_EQ(f[0], std::to_string(p.entity_id.site));
    EXPECT_EQ(f[1], std::to_string(p.entity_id.application));
    EXPECT_EQ(f[2], std::to_string(p.entity_id.entity));
    EXPECT_EQ(f[3], std::string(p.marking.text()));
    EXPECT_EQ(f[4], "1.2.225.1." + std::to_string(i + 1) + ".3.0");
    EXPECT_EQ(f[5], std::to_string(static_cast<int>(p.header.protocol_version)));
    EXPECT_EQ(f[6], "1");
    EXPECT_NEAR(std::stod(f[7]), e.latitude_deg, kLatLonTolDeg);
    EXPECT_NEAR(std::stod(f[8]), e.longitude_deg, kLatLonTolDeg);
    EXPECT_NEAR(std::stod(f[9]), e.altitude_m, kAltitudeTolM);
    EXPECT_NEAR(std::stod(f[10]), e.speed_mps, kSpeedTolMps);
    EXPECT_EQ(f[11], kDrNames.at(p.dead_reckoning.algorithm));
    EXPECT_NEAR(std::stod(f[12]), e.timestamp_s, kPrintedTimestampTolS);
    EXPECT_EQ(f[13], i % 2 == 0 ? "true" : "false");  // entities 1 and 3 absolute
    EXPECT_EQ(f[14], i == 2 ? "true" : "false");      // entity 3 deactivated
    EXPECT_EQ(f[15], std::to_string(pdu::kEntityStateSize + i * pdu::kParameterRecordSize));
    EXPECT_EQ(f[16], "127.0.0.1:" + std::to_string(sender.sender().port()));
    EXPECT_GE(std::stod(f[17]), before_s - kClockTolS);
    EXPECT_LE(std::stod(f[17]), after_s + kClockTolS);
  }

  // the other PDU type by its header, the malformed ones with their reasons
  EXPECT_EQ(shell_output("jq -r 'select(.kind == \"other_pdu\") | [.pdu_type, .version, .size] "
                         "| map(tostring) | join(\" \")' " +
                         lines.string()),
            "20 7 144\n");
  const std::string malformed = shell_output(
      "jq -r 'select(.kind == \"malformed\") | [.reason, .offset, .size] | map(tostring) | "
      "join(\",\")' " +
      lines.string());
  EXPECT_EQ(malformed,
            std::string(pdu::to_string(pdu::DecodeStatus::too_short_for_header)) + ",5,5\n" +
                std::string(pdu::to_string(pdu::DecodeStatus::length_mismatch)) + ",8,144\n");

  // a summary at 1 s and 2 s, then the totals
  EXPECT_EQ(shell_output("jq -r 'select(.kind == \"summary\") | .interval_s' " + lines.string() +
                         " | wc -l"),
            "2\n");
  EXPECT_EQ(shell_output("jq -r 'select(.kind == \"total\") | [.pdus, .bytes, .entities, "
                         ".malformed, .foreign, .dropped] | map(tostring) | join(\" \")' " +
                         lines.string()),
            "6 " + std::to_string(144 + 160 + 176 + 144 + 5 + 144) + " 3 2 0 0\n");
}

TEST(Inspect, InteractionAndManagementPdusSayWhoDidWhatToWhom) {
  const std::string group = own_group(19);
  const int port = own_port(19);
  Child inspect("inspect --json --duration 1.5" + group_args(group, port));
  ASSERT_TRUE(inspect.wait_for("inspect: listening")) << inspect.text();

  namespace samples = pdu::testing;
  const std::vector<pdu::Pdu> sent = {
      samples::known_fire(),          samples::known_detonation(),    samples::known_collision(),
      samples::known_create_entity(), samples::known_remove_entity(), samples::known_start_resume(),
      samples::known_stop_freeze(),   samples::known_acknowledge()};
  Transport sender(multicast_on(group, port));
  for (const pdu::Pdu& p : sent) {
    std::vector<std::byte> bytes(pdu::encoded_size(p));
    ASSERT_EQ(pdu::encode_pdu(p, bytes), bytes.size());
    ASSERT_FALSE(sender.send(bytes));
  }
  std::vector<std::byte> cut(pdu::encoded_size(sent[0]));
  pdu::encode_pdu(sent[0], cut);
  cut.resize(cut.size() - 4);  // a Fire PDU 4 bytes short of its length
  ASSERT_FALSE(sender.send(cut));
  ASSERT_EQ(inspect.finish(), 0) << inspect.text();

  std::vector<nlohmann::json> shown, malformed;
  for (const std::string& line : inspect.lines()) {
    if (line.empty() || line.front() != '{') continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j["kind"] == "interaction") shown.push_back(j);
    if (j["kind"] == "malformed") malformed.push_back(j);
  }
  ASSERT_EQ(shown.size(), sent.size()) << inspect.text();
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const pdu::PduHeader& h = pdu::header_of(sent[i]);
    EXPECT_EQ(shown[i]["pdu"], pdu::to_string(static_cast<pdu::PduType>(h.pdu_type))) << i;
    EXPECT_EQ(shown[i]["exercise"], h.exercise_id) << i;
    EXPECT_EQ(shown[i]["size"], pdu::encoded_size(sent[i])) << i;
  }
  const auto id = [](const pdu::EntityId& e) {
    return nlohmann::json::array({e.site, e.application, e.entity});
  };
  const auto& fire = std::get<pdu::Fire>(sent[0]);
  EXPECT_EQ(shown[0]["firing"], id(fire.firing_entity_id));
  EXPECT_EQ(shown[0]["target"], id(fire.target_entity_id));
  EXPECT_EQ(shown[0]["munition_type"], pdu::to_string(fire.burst.munition));
  EXPECT_FLOAT_EQ(shown[0]["range_m"].get<float>(), fire.range_m);
  const auto& detonation = std::get<pdu::Detonation>(sent[1]);
  EXPECT_EQ(shown[1]["result"], pdu::to_string(detonation.result));
  EXPECT_EQ(shown[1]["event"], std::to_string(detonation.event_id.site) + ":" +
                                   std::to_string(detonation.event_id.application) + ":" +
                                   std::to_string(detonation.event_id.event_number));
  EXPECT_EQ(shown[2]["colliding"], id(std::get<pdu::Collision>(sent[2]).colliding_entity_id));
  const auto& stop = std::get<pdu::StopFreeze>(sent[6]);
  EXPECT_EQ(shown[6]["reason"], pdu::to_string(stop.reason));
  EXPECT_EQ(shown[6]["request_id"], stop.request_id);
  const auto& ack = std::get<pdu::Acknowledge>(sent[7]);
  EXPECT_EQ(shown[7]["acknowledges"], pdu::to_string(ack.acknowledge_flag));
  EXPECT_EQ(shown[7]["response"], pdu::to_string(ack.response_flag));
  EXPECT_EQ(shown[7]["from"], std::to_string(ack.originating_id.site) + ":" +
                                  std::to_string(ack.originating_id.application));
  ASSERT_EQ(malformed.size(), 1u) << inspect.text();
  EXPECT_EQ(malformed[0]["reason"], pdu::to_string(pdu::DecodeStatus::too_short_for_body));
}

TEST(Inspect, JsonLinesStayStrictJsonAtExtremes) {
  const std::string group = own_group(5);
  const int port = own_port(6);
  const ScratchDir dir;
  Child inspect("inspect --json --duration 1" + group_args(group, port));
  ASSERT_TRUE(inspect.wait_for("inspect: listening")) << inspect.text();

  // locations at the ends of a double, velocities at the ends of a float, hostile markings
  Transport sender(multicast_on(group, port));
  for (const double x : {1e308, -1e308, std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::denorm_min()}) {
    SentEntity e = entity(1, pdu::ProtocolVersion::v7, 0);
    e.pdu.location_ecef_m = {x, -x, x};
    const float big = std::numeric_limits<float>::max();
    e.pdu.linear_velocity_ecef_mps = {big, big, -big};
    e.pdu.marking.assign("\x1b[2J\x1b[31\x7f\xff\"");  // 11 bytes
    ASSERT_FALSE(sender.send(encode(e.pdu)));
  }
  ASSERT_EQ(inspect.finish(), 0) << inspect.text();

  // every line parses as strict JSON (Python's parser with NaN and Infinity refused), the four
  // PDUs among them, their markings byte for byte
  const std::filesystem::path lines = dir / "lines.json";
  {
    std::ofstream file(lines);
    for (const std::string& line : inspect.lines()) {
      if (!line.empty() && line.front() == '{') file << line << "\n";
    }
  }
  const std::string strict =
      "import json, sys\n"
      "def refuse(name): sys.exit('not strict JSON: ' + name)\n"
      "rows = [json.loads(l, parse_constant=refuse) for l in open(sys.argv[1])]\n"
      "for r in rows:\n"
      "    if r['kind'] == 'entity_state':\n"
      "        print(r['marking'].encode('latin-1').hex(), r['altitude_m'] is None or "
      "isinstance(r['altitude_m'], float))\n";
  std::ofstream(dir / "strict.py") << strict;
  const std::string out =
      shell_output("python3 " + (dir / "strict.py").string() + " " + lines.string() + " 2>&1");
  const std::string marking_hex = "1b5b324a1b5b33317fff22";
  EXPECT_EQ(out, marking_hex + " True\n" + marking_hex + " True\n" + marking_hex + " True\n" +
                     marking_hex + " True\n")
      << inspect.text();
}

TEST(Inspect, TextLinesAndExerciseFilter) {
  const std::string group = own_group(6);
  const int port = own_port(6);
  Child inspect("inspect --exercise-id 5 --duration 1" + group_args(group, port));
  ASSERT_TRUE(inspect.wait_for("inspect: listening")) << inspect.text();

  // exercise 5 is shown, exercise 1 counted as foreign, a malformed datagram shown regardless
  SentEntity mine = entity(4, pdu::ProtocolVersion::v7, 0);
  mine.pdu.header.exercise_id = 5;
  const SentEntity foreign = entity(5, pdu::ProtocolVersion::v7, 0);
  Transport sender(multicast_on(group, port));
  ASSERT_FALSE(sender.send(encode(mine.pdu)));
  ASSERT_FALSE(sender.send(encode(foreign.pdu)));
  ASSERT_FALSE(sender.send(std::vector<std::byte>(3, std::byte{0})));

  ASSERT_EQ(inspect.finish(), 0) << inspect.text();
  const std::string text = inspect.text();
  EXPECT_NE(text.find(" 7:3004:4 \"A\\\"4\\\\4\" 1.2.225.1.4.3.0 v7 ex 5 "), std::string::npos)
      << text;
  EXPECT_EQ(text.find(" 7:3005:5 "), std::string::npos) << text;
  EXPECT_NE(text.find("malformed: shorter than the 12-byte header at byte 3, 3 B"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("-- "), std::string::npos) << text;  // the summary at 1 s
  EXPECT_NE(text.find("== "), std::string::npos) << text;
  EXPECT_NE(text.find(" dr FVW ts "), std::string::npos) << text;  // by name, as in IEEE 1278.1
  EXPECT_NE(text.find(" 2 PDUs, 147 B, 1 entity, 1 malformed, 1 foreign, 0 dropped"),
            std::string::npos)
      << text;
}

TEST(Inspect, SigintEndsItWithItsTotal) {
  const std::string group = own_group(13);
  const int port = own_port(13);
  Child inspect("inspect" + group_args(group, port));
  ASSERT_TRUE(inspect.wait_for("inspect: listening")) << inspect.text();

  // no duration: two datagrams shown, then only the signal ends it
  Transport sender(multicast_on(group, port));
  for (int k = 0; k < 2; ++k) {
    ASSERT_FALSE(sender.send(std::vector<std::byte>(3, std::byte{0})));
    ASSERT_TRUE(inspect.wait_for("malformed: shorter than the 12-byte header")) << inspect.text();
  }
  const auto signalled = std::chrono::steady_clock::now();
  ASSERT_EQ(::kill(inspect.pid(), SIGINT), 0);

  ASSERT_EQ(inspect.finish(), 0) << inspect.text();
  EXPECT_LT(seconds_since(signalled), kStopLateS);
  ASSERT_FALSE(inspect.lines().empty());
  const std::string& total = inspect.lines().back();
  EXPECT_EQ(total.rfind("== ", 0), 0u) << inspect.text();
  EXPECT_NE(total.find(" s: 2 PDUs, 6 B, 0 entities, 2 malformed, 0 foreign, 0 dropped"),
            std::string::npos)
      << inspect.text();
}

// ---------------------------------------------------------------------------------------------
// bad input: exit status 2 and a message naming the problem

TEST(ToolsBadInput, ReplayOfAMissingFile) {
  const ScratchDir dir;
  const std::filesystem::path missing = dir / "missing.pcap";
  const auto f = run_disnode("replay " + missing.string() + group_args(own_group(7), own_port(7)));
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_NE(f.output.find("no such file: '" + missing.string() + "'"), std::string::npos)
      << f.output;
}

TEST(ToolsBadInput, ReplayOfAFileThatIsNoPcap) {
  const ScratchDir dir;
  const std::filesystem::path text = dir / "notes.pcap";
  std::ofstream(text) << "this is not a capture file, only some text long enough\n";
  const auto f = run_disnode("replay " + text.string() + group_args(own_group(7), own_port(7)));
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_NE(f.output.find("error: " + text.string() + ": "), std::string::npos) << f.output;
}

TEST(ToolsBadInput, GroupThatIsNotMulticast) {
  const ScratchDir dir;
  const std::filesystem::path out = dir / "never.pcap";
  for (const std::string& command : std::vector<std::string>{
           "inspect --duration 1", "record --duration 1 --out " + out.string()}) {
    const auto f = run_disnode(command + " --group 10.1.2.3 --port " + std::to_string(own_port(8)));
    EXPECT_EQ(f.status, 2) << command << "\n" << f.output;
    EXPECT_NE(f.output.find("'10.1.2.3' is not a multicast address"), std::string::npos)
        << f.output;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ToolsBadInput, RecordUnderAFileThatIsNoFolder) {
  const ScratchDir dir;
  std::ofstream(dir / "plain") << "x";
  const std::filesystem::path out = dir / "plain" / "capture.pcap";
  const auto f = run_disnode("record --duration 1 --out " + out.string() +
                             group_args(own_group(9), own_port(9)));
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_NE(f.output.find("error: --out " + out.string() + ": cannot create the folder"),
            std::string::npos)
      << f.output;
}

TEST(ToolsBadInput, ReplaySpeedMustBePositive) {
  const ScratchDir dir;
  const std::filesystem::path file = dir / "one.pcap";
  write_spaced(file, 1, 0.1);
  const auto f =
      run_disnode("replay " + file.string() + " --speed 0" + group_args(own_group(7), own_port(7)));
  EXPECT_EQ(f.status, 2) << f.output;
  EXPECT_NE(f.output.find("--speed"), std::string::npos) << f.output;
}

}  // namespace
}  // namespace disnode::node
