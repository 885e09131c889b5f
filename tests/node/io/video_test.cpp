// Tests node/io/video.hpp without ffmpeg: the "not installed" message, and a stand-in ffmpeg
// (a shell script) that records its arguments and the raw frames it is sent; and the child
// process it runs on (node/io/child_process.hpp): find_on_path, a child fed while it runs.

#include "node/io/video.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "node/io/usage_error.hpp"
#include "render/image.hpp"
#include "tests/node/command.hpp"

namespace disnode::node {
namespace {

using render::Image;

// sets PATH for one test, restoring it afterwards
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    if (const char* old = std::getenv("PATH")) old_ = old;
    ::setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

// the video of an image
void write(VideoWriter& video, const Image& frame) {
  video.write(frame.rgba, frame.width, frame.height);
}

class Video : public testing::ScratchDirectoryTest {
 protected:
  Video() : ScratchDirectoryTest("video") {}
  // a fresh directory in the test's
  std::filesystem::path fresh_dir(const std::string& name) const {
    std::filesystem::create_directories(dir_ / name);
    return dir_ / name;
  }
};
using ChildProgram = Video;  // the child process under the video

// an executable script called ffmpeg in dir
void write_fake_ffmpeg(const std::filesystem::path& dir, const std::string& body) {
  const std::filesystem::path script = dir / "ffmpeg";
  std::ofstream(script) << "#!/bin/sh\n" << body << "\n";
  ::chmod(script.c_str(), 0755);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST_F(ChildProgram, FindOnPathFindsExecutablesOnly) {
  const std::filesystem::path dir = fresh_dir("path-search");
  write_fake_ffmpeg(dir, "exit 0");
  std::ofstream(dir / "plain") << "not executable";
  const ScopedPath path("/nonexistent-dir::" + dir.string());
  EXPECT_EQ(find_on_path("ffmpeg"), dir / "ffmpeg");
  EXPECT_FALSE(find_on_path("plain"));
  EXPECT_FALSE(find_on_path("no-such-program-here"));
}

TEST_F(Video, WithoutFfmpegSaysItIsNotInstalled) {
  const std::filesystem::path empty = fresh_dir("no-ffmpeg");
  const ScopedPath path(empty.string());
  try {
    VideoWriter video(dir_ / "out.mp4", 64, 48, 10);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("ffmpeg is not installed"), std::string::npos) << message;
    EXPECT_NE(message.find("out.mp4"), std::string::npos) << message;
  }
}

TEST_F(Video, RejectsNonPositiveSizesAndRates) {
  EXPECT_THROW(VideoWriter(dir_ / "a.mp4", 0, 48, 10), UsageError);
  EXPECT_THROW(VideoWriter(dir_ / "a.mp4", 64, 48, 0), UsageError);
}

TEST_F(Video, PipesRawRgbFramesToFfmpeg) {
  // the stand-in records its arguments one a line and copies stdin to a file
  const std::filesystem::path dir = fresh_dir("fake-ffmpeg");
  write_fake_ffmpeg(dir, "for a in \"$@\"; do printf '%s\\n' \"$a\"; done > '" +
                             (dir / "args").string() + "'\n/bin/cat > '" +
                             (dir / "frames.raw").string() + "'");
  const ScopedPath path(dir.string());
  const std::filesystem::path out = dir / "flight.mp4";
  {
    VideoWriter video(out, 4, 2, 10);
    for (std::uint8_t k = 1; k <= 3; ++k) {
      Image frame = Image::filled(4, 2, {k, static_cast<std::uint8_t>(10 * k), 200, 255});
      frame.set(3, 1, {250, 251, 252, 7});  // the last pixel, alpha dropped
      write(video, frame);
    }
    EXPECT_EQ(video.frames_written(), 3);
    video.close();
  }

  // three frames of 4x2 RGB, top row first, in order
  const std::string raw = read_text(dir / "frames.raw");
  ASSERT_EQ(raw.size(), 3u * 4 * 2 * 3);
  EXPECT_EQ(static_cast<unsigned char>(raw[0]), 1);
  EXPECT_EQ(static_cast<unsigned char>(raw[1]), 10);
  EXPECT_EQ(static_cast<unsigned char>(raw[2]), 200);
  EXPECT_EQ(static_cast<unsigned char>(raw[24 * 2]), 3);  // frame 3 starts with k = 3
  EXPECT_EQ(static_cast<unsigned char>(raw[23]), 252);    // frame 1's last byte: pixel (3, 1)

  // the command line: raw RGB of that size and rate from stdin, the MP4 last
  std::istringstream args(read_text(dir / "args"));
  std::vector<std::string> argv;
  for (std::string line; std::getline(args, line);) argv.push_back(line);
  const auto after = [&](const std::string& flag) {
    const auto it = std::find(argv.begin(), argv.end(), flag);
    return it == argv.end() || it + 1 == argv.end() ? std::string() : *(it + 1);
  };
  EXPECT_EQ(after("-f"), "rawvideo");
  EXPECT_EQ(after("-pix_fmt"), "rgb24");
  EXPECT_EQ(after("-s"), "4x2");
  EXPECT_EQ(std::stod(after("-r")), 10.0);
  EXPECT_EQ(after("-i"), "-");
  ASSERT_FALSE(argv.empty());
  EXPECT_EQ(argv.back(), out.string());
}

TEST_F(Video, AnFfmpegThatDiesIsAnErrorNotASignal) {
  const std::filesystem::path dir = fresh_dir("dying-ffmpeg");
  write_fake_ffmpeg(dir, "exit 3");
  const ScopedPath path(dir.string());
  // frames far larger than a pipe's buffer, so writing meets the closed pipe
  const Image frame = Image::filled(512, 512, {1, 2, 3, 255});
  const std::string message = [&] {
    try {
      VideoWriter video(dir / "x.mp4", 512, 512, 25);
      for (int k = 0; k < 20; ++k) write(video, frame);
      video.close();
    } catch (const RunError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(message.find("ffmpeg"), std::string::npos) << message;
}

TEST_F(Video, FramesOfAnotherSizeAreRefused) {
  const std::filesystem::path dir = fresh_dir("size-ffmpeg");
  write_fake_ffmpeg(dir, "/bin/cat > /dev/null");
  const ScopedPath path(dir.string());
  VideoWriter video(dir / "x.mp4", 8, 8, 25);
  EXPECT_THROW(write(video, Image::filled(4, 4, {})), UsageError);
  video.close();
  EXPECT_THROW(write(video, Image::filled(8, 8, {})), RunError);  // closed
}

TEST_F(ChildProgram, FedWhileItRunsGetsEveryByteAndGivesItsStatus) {
  // a child that copies its input to a file, then exits 7; written in pieces, with a timeout
  const std::filesystem::path copy = dir_ / "copy";
  ChildProcess child("/bin/sh", {"-c", "cat > '" + copy.string() + "'; exit 7"});
  std::string sent;
  for (int k = 0; k < 1000; ++k) {
    const std::string piece = std::to_string(k) + ",";
    ASSERT_TRUE(child.write(piece));
    sent += piece;
  }
  EXPECT_EQ(child.finish(30), 7);
  EXPECT_EQ(child.finish(), 7);  // once ended, the same
  EXPECT_FALSE(child.write("more"));
  EXPECT_EQ(read_text(copy), sent);
}

TEST_F(ChildProgram, ThatCannotStartIsARunErrorAndRunChildSaysMinusOne) {
  EXPECT_THROW(ChildProcess(dir_ / "no-such-program", {}), RunError);
  EXPECT_EQ(run_child(dir_ / "no-such-program", {}), -1);
  EXPECT_EQ(run_child("/bin/sh", {"-c", "exit 4"}), 4);
}

TEST_F(ChildProgram, PastItsTimeoutIsStopped) {
  // run_child's timeout: SIGTERM ends a sleeping shell, which is a signal's end (-1)
  EXPECT_EQ(
      run_child("/bin/sh", {"-c", "exec sleep 30"}, {.input = {}, .output = {}, .timeout_s = 0.2}),
      -1);
}

}  // namespace
}  // namespace disnode::node
