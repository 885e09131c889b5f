#include "node/io/video.hpp"

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "node/io/usage_error.hpp"

namespace disnode::node {

VideoWriter::VideoWriter(const std::filesystem::path& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  if (width < 1 || height < 1 || !(fps > 0)) {
    throw UsageError("video " + path.string() + ": size " + std::to_string(width) + "x" +
                     std::to_string(height) + " at " + std::to_string(fps) + " fps is invalid");
  }
  const std::optional<std::filesystem::path> ffmpeg = find_on_path("ffmpeg");
  if (!ffmpeg) {
    throw UsageError("cannot write video " + path.string() +
                     ": ffmpeg is not installed (not found on PATH); install it, e.g. "
                     "apt-get install ffmpeg, or write PNG frames instead");
  }

  // raw RGB in on stdin; H.264, even-sized (yuv420p needs it), in the MP4 out
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(fps);
  const std::vector<std::string> args = {
      "-hide_banner", "-loglevel",  "error",      "-y",
      "-f",           "rawvideo",   "-pix_fmt",   "rgb24",
      "-s",           size,         "-r",         rate,
      "-i",           "-",          "-vf",        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
      "-c:v",         "libx264",    "-pix_fmt",   "yuv420p",
      "-movflags",    "+faststart", path.string()};
  ffmpeg_ = std::make_unique<ChildProcess>(*ffmpeg, args);
  rgb_.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (const RunError&) {
    // a destructor cannot report; close() explicitly to see the error
  }
}

void VideoWriter::write(std::span<const std::uint8_t> rgba, int width, int height) {
  if (!ffmpeg_) throw RunError("video " + path_.string() + " is already closed");
  if (width != width_ || height != height_ || rgba.size() != 4 * rgb_.size() / 3) {
    throw UsageError("video " + path_.string() + " is " + std::to_string(width_) + "x" +
                     std::to_string(height_) + ", the frame is " + std::to_string(width) + "x" +
                     std::to_string(height));
  }

  // RGBA to RGB, top row first as ffmpeg expects
  const std::size_t pixels = rgb_.size() / 3;
  for (std::size_t i = 0; i < pixels; ++i) {
    rgb_[3 * i + 0] = rgba[4 * i + 0];
    rgb_[3 * i + 1] = rgba[4 * i + 1];
    rgb_[3 * i + 2] = rgba[4 * i + 2];
  }
  if (!ffmpeg_->write({reinterpret_cast<const char*>(rgb_.data()), rgb_.size()})) {
    const std::string reason = std::strerror(errno);
    throw RunError("video " + path_.string() + ": ffmpeg stopped reading frames (" + reason + ")");
  }
  ++frames_;
}

void VideoWriter::close() {
  if (!ffmpeg_) return;
  // ffmpeg finishes the file when its input ends
  const int status = ffmpeg_->finish();
  ffmpeg_.reset();
  if (status != 0) {
    throw RunError("ffmpeg failed writing video " + path_.string() + " (exit status " +
                   std::to_string(status) + ")");
  }
}

}  // namespace disnode::node
