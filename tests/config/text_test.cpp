// Tests of config/text.hpp's input files, printable() and split_host_port(): only regular files
// of a bounded size are read, at once (a FIFO, a device or a symlink loop never blocks or runs
// on), outside text comes out escaped and cut, and "HOST:PORT" is split or refused.

#include "config/text.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "tests/config/test_files.hpp"

namespace disnode::config {
namespace {

using testing::expect_error;
using testing::parse_error_of;

class InputFileTest : public testing::TempDirTest {};

TEST_F(InputFileTest, ARegularFileIsReadWhole) {
  EXPECT_EQ(read_text_file(write("a.txt", "one\ntwo\n")), "one\ntwo\n");
}

TEST_F(InputFileTest, ADirectoryIsRefused) {
  expect_error(parse_error_of([&] { read_text_file(dir_); }), dir_, 0,
               {"expected a regular file, got a directory"});
}

TEST_F(InputFileTest, AFifoIsRefusedWithoutWaitingForAWriter) {
  const std::filesystem::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expect_error(parse_error_of([&] { read_text_file(fifo); }), fifo, 0,
               {"expected a regular file, got a FIFO"});
}

TEST_F(InputFileTest, ADeviceIsRefusedAlsoThroughASymlink) {
  const std::filesystem::path link = dir_ / "zero.dat";
  std::filesystem::create_symlink("/dev/zero", link);
  expect_error(parse_error_of([&] { read_text_file(link); }), link, 0,
               {"expected a regular file, got a device"});
}

TEST_F(InputFileTest, ASymlinkLoopIsRefused) {
  const std::filesystem::path a = dir_ / "a", b = dir_ / "b";
  std::filesystem::create_symlink(b, a);
  std::filesystem::create_symlink(a, b);
  expect_error(parse_error_of([&] { read_text_file(a); }), a, 0,
               {"cannot open the file: Too many levels of symbolic links"});
}

TEST_F(InputFileTest, AFileOverTheLimitIsRefusedBeforeItIsRead) {
  // sparse: it takes no disk
  const std::filesystem::path big = write("big.toml", "");
  std::filesystem::resize_file(big, kMaxTextFileBytes + 1);
  expect_error(parse_error_of([&] { read_text_file(big); }), big, 0,
               {"expected a file of at most 67108864 bytes, got 67108865"});
  std::filesystem::resize_file(big, kMaxTextFileBytes);
  EXPECT_EQ(read_text_file(big).size(), kMaxTextFileBytes);
}

TEST(Printable, KeepsPrintableAsciiAndEscapesEveryOtherByte) {
  EXPECT_EQ(printable("A-4 Skyhawk"), "A-4 Skyhawk");
  EXPECT_EQ(printable("\x1b[2J\x1b[31mX"), "\\x1b[2J\\x1b[31mX");
  EXPECT_EQ(printable(std::string_view("a\0b\n\r\t\x7f\xff", 8)),
            "a\\x00b\\x0a\\x0d\\x09\\x7f\\xff");
  EXPECT_EQ(printable("back\\slash"), "back\\\\slash");
}

TEST(Printable, CutsLongTextAndSaysHowLongItWas) {
  const std::string text(1000, 'x');
  EXPECT_EQ(printable(text, 5), "xxxxx... (1000 bytes)");
  EXPECT_EQ(printable(text.substr(0, 5), 5), "xxxxx");
  // escapes count once per byte of the original, so the result stays bounded
  EXPECT_EQ(printable(std::string(1000, '\x1b'), 2), "\\x1b\\x1b... (1000 bytes)");
}

TEST(Printable, InQuotesUsesIt) {
  EXPECT_EQ(in_quotes("\x1b]0;pwned\x07"), "'\\x1b]0;pwned\\x07'");
}

TEST(SplitHostPort, SplitsAtTheLastColon) {
  const auto plain = split_host_port("127.0.0.1:3000");
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->host, "127.0.0.1");
  EXPECT_EQ(plain->port, 3000);
  const auto named = split_host_port("localhost:65535");
  ASSERT_TRUE(named);
  EXPECT_EQ(named->host, "localhost");
  EXPECT_EQ(named->port, 65535);
  const auto colons = split_host_port("a:b:1");
  ASSERT_TRUE(colons);
  EXPECT_EQ(colons->host, "a:b");
  EXPECT_EQ(colons->port, 1);
}

TEST(SplitHostPort, RefusesNoPortAnEmptyHostAndPortsOutOfRange) {
  for (const std::string_view bad :
       {"", ":", "localhost", "localhost:", ":3000", "h:0", "h:65536", "h:4294967296", "h:-1",
        "h:+80", "h:80x", "h: 80", "h:0x50", "h:8.0"}) {
    EXPECT_EQ(split_host_port(bad), std::nullopt) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace disnode::config
