#pragma once
// Video through an ffmpeg child process: raw RGB frames down a pipe, H.264 in an MP4 out (`run
// --video`). ffmpeg is not a build dependency; without it, VideoWriter says so and nothing else
// breaks.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "node/io/child_process.hpp"

namespace disnode::node {

// Writes frames to an MP4 file with ffmpeg.
class VideoWriter {
 public:
  // Starts `ffmpeg -f rawvideo -pix_fmt rgb24 -s WxH -r FPS -i - ... path`. Throws UsageError
  // when ffmpeg is not on PATH (the message says how to install it) or a size or fps is not
  // positive, RunError when it cannot start.
  VideoWriter(const std::filesystem::path& path, int width, int height, double fps);

  // Closes the stream if close() was not called (its errors are dropped here).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Sends one frame of width x height RGBA pixels, top row first (render::Image's); throws
  // UsageError for another size, RunError when ffmpeg has stopped or the video is closed.
  void write(std::span<const std::uint8_t> rgba, int width, int height);

  // Ends the stream and waits for ffmpeg; throws RunError when it did not succeed.
  void close();

  // Frames sent so far.
  int frames_written() const { return frames_; }

 private:
  std::filesystem::path path_;
  int width_ = 0, height_ = 0, frames_ = 0;
  std::unique_ptr<ChildProcess> ffmpeg_;  // none once closed
  std::vector<std::uint8_t> rgb_;         // one frame without alpha
};

}  // namespace disnode::node
