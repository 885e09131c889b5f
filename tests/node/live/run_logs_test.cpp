// The logs of `disnode run --log`: rows reach the files from the writer thread, the size limit
// and a full queue drop rows and count each one, and a write that fails is a RunError. Counts
// are checked against the lines actually in the files.

#include "node/live/run_logs.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "dynamics/error.hpp"

namespace disnode::node {
namespace {

constexpr double kLogStartUnixS = 1.8e9;
constexpr auto kLocalLog = static_cast<std::size_t>(LogFile::local);
constexpr auto kRemote = static_cast<std::size_t>(LogFile::remote);
constexpr auto kEvents = static_cast<std::size_t>(LogFile::events);

const dyn::TangentPlane kPlane(dyn::Geodetic{
    .latitude_rad = 0.6387, .longitude_rad = -2.1271, .altitude_m = 0.0});

class RunLogsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("disnode_run_logs_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // frames of one local aircraft, 10 remote entities and one event each
  static void write_frames(RunLogs& logs, int frames) {
    for (int k = 0; k < frames; ++k) {
      const double t = kLogStartUnixS + k / 60.0;
      dyn::Snapshot aircraft;
      aircraft.id = 1;
      aircraft.position_ned_m = {1.0 * k, 2.0, -1000.0};
      logs.local(t, aircraft);
      for (std::uint16_t e = 1; e <= 10; ++e) {
        logs.remote(t, {2, 1, e}, kPlane.ecef_from_ned({10.0 * e, 0.0, -500.0}),
                    Eigen::Quaterniond::Identity());
      }
      logs.event(t, EventKind::sent, {1, 1, 1}, 144);
      logs.end_frame();
    }
  }

  // data lines of a CSV file (the header not counted)
  std::uint64_t rows_in(std::string_view file) const {
    std::ifstream in(dir_ / file);
    std::uint64_t lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    return lines == 0 ? 0 : lines - 1;
  }

  std::filesystem::path dir_;
};

// (no more frames than the queue holds, so that none can be dropped however slow the writer)
constexpr int kFrames = static_cast<int>(kLogQueueFrames) - 20;
constexpr auto kRows = static_cast<std::uint64_t>(kFrames);

TEST_F(RunLogsTest, EveryRowHandedOverIsInItsFile) {
  RunLogs logs(dir_, kPlane);
  write_frames(logs, kFrames);
  logs.close();
  const LogCounts c = logs.counts();
  EXPECT_EQ(c.written[kLocalLog], kRows);
  EXPECT_EQ(c.written[kRemote], 10 * kRows);
  EXPECT_EQ(c.written[kEvents], kRows);
  EXPECT_EQ(rows_in("local.csv"), kRows);
  EXPECT_EQ(rows_in("remote.csv"), 10 * kRows);
  EXPECT_EQ(rows_in("events.csv"), kRows);
  std::uintmax_t bytes = 0;
  for (std::string_view f : kLogFileNames) bytes += std::filesystem::file_size(dir_ / f);
  EXPECT_EQ(c.bytes_written, bytes);

  // remote rows come out in the plane's NED frame
  double t = 0, x_n = 0, y_e = 0, z_d = 0;
  int site = 0, application = 0, entity = 0;
  std::FILE* remote = std::fopen((dir_ / "remote.csv").c_str(), "r");
  ASSERT_NE(remote, nullptr);
  const int read = std::fscanf(remote, "%*[^\n]\n%lf,%d,%d,%d,%lf,%lf,%lf", &t, &site, &application,
                               &entity, &x_n, &y_e, &z_d);
  std::fclose(remote);
  ASSERT_EQ(read, 7);
  EXPECT_EQ(t, kLogStartUnixS);
  EXPECT_EQ(site * 10000 + application * 100 + entity, 20101);
  EXPECT_NEAR(x_n, 10.0, 1e-6);
  EXPECT_NEAR(y_e, 0.0, 1e-6);
  EXPECT_NEAR(z_d, -500.0, 1e-6);
}

TEST_F(RunLogsTest, RowsPastTheLimitAreCountedNotWritten) {
  constexpr std::uint64_t kLimit = 100'000;  // about 70 % of what kFrames frames write
  RunLogs logs(dir_, kPlane, kLimit);
  write_frames(logs, kFrames);
  logs.close();
  const LogCounts c = logs.counts();
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(c.written[f] + c.dropped_limit[f], f == kRemote ? 10 * kRows : kRows) << f;
    EXPECT_EQ(rows_in(kLogFileNames[f]), c.written[f]) << f;
  }
  EXPECT_GT(c.dropped_limit[kRemote], 0u);
  std::uintmax_t bytes = 0;
  for (std::string_view f : kLogFileNames) bytes += std::filesystem::file_size(dir_ / f);
  EXPECT_LE(bytes, kLimit + 400);  // the row that crossed the limit, at most
  EXPECT_GE(bytes, kLimit);
}

TEST_F(RunLogsTest, AWriterThatFallsBehindDropsWholeFramesAndCountsThem) {
  // local.csv is a pipe that nobody reads until the frames are handed over: the writer blocks,
  // the queue fills, and the frames after it are dropped
  std::filesystem::create_directories(dir_);
  const std::filesystem::path pipe = dir_ / "local.csv";
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  int reader = -1;
  std::thread opener([&] { reader = ::open(pipe.c_str(), O_RDONLY); });
  RunLogs logs(dir_, kPlane);
  opener.join();
  ASSERT_GE(reader, 0);
  constexpr int kManyFrames = 3 * static_cast<int>(kLogQueueFrames);
  for (int k = 0; k < kManyFrames; ++k) {
    dyn::Snapshot aircraft;
    for (int i = 0; i < 20; ++i) logs.local(kLogStartUnixS + k, aircraft);
    logs.end_frame();
  }

  // now read it all, and count the rows that came through
  std::uint64_t lines = 0;
  std::thread drain([&] {
    char buffer[65536];
    for (ssize_t n; (n = ::read(reader, buffer, sizeof buffer)) > 0;) {
      lines += static_cast<std::uint64_t>(std::count(buffer, buffer + n, '\n'));
    }
  });
  logs.close();  // closes the pipe: the drain sees its end
  drain.join();
  ::close(reader);
  const LogCounts c = logs.counts();
  EXPECT_GT(c.dropped_queue_full[kLocalLog], 0u);
  EXPECT_EQ(c.dropped_queue_full[kLocalLog] % 20, 0u);  // whole frames
  EXPECT_EQ(c.written[kLocalLog] + c.dropped_queue_full[kLocalLog], 20u * kManyFrames);
  EXPECT_EQ(lines, c.written[kLocalLog] + 1);  // and the header
}

TEST_F(RunLogsTest, AWriteThatFailsIsARunErrorNamingTheFile) {
  std::filesystem::create_directories(dir_);
  std::filesystem::create_symlink("/dev/full", dir_ / "remote.csv");
  RunLogs logs(dir_, kPlane);
  bool thrown = false;
  try {
    write_frames(logs, kFrames);  // over 64 kB: the writer's flush fails on the way
    logs.close();
  } catch (const RunError& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("remote.csv: write failed"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(thrown);
}

}  // namespace
}  // namespace disnode::node
