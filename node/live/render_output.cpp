#include "node/live/render_output.hpp"

#include <spdlog/spdlog.h>

#include <charconv>
#include <cstdio>
#include <system_error>

#include "config/text.hpp"
#include "node/io/usage_error.hpp"
#include "render/camera.hpp"

namespace disnode::node {

std::pair<int, int> parse_size(const std::string& text) {
  int width = 0, height = 0;
  const char* end = text.data() + text.size();
  auto [x, ec1] = std::from_chars(text.data(), end, width);
  if (ec1 == std::errc{} && x != end && *x == 'x') {
    auto [last, ec2] = std::from_chars(x + 1, end, height);
    const auto fits = [](int pixels) { return pixels >= 1 && pixels <= kMaxFrameSidePixels; };
    if (ec2 == std::errc{} && last == end && fits(width) && fits(height)) return {width, height};
  }
  throw UsageError("--size: expected WIDTHxHEIGHT in pixels, each 1.." +
                   std::to_string(kMaxFrameSidePixels) + ", e.g. 640x480, got " +
                   config::in_quotes(text));
}

RenderWorker::RenderWorker(int width, int height, FrameSink sink)
    : renderer_(std::make_unique<render::Renderer>(
          render::RenderSettings{.width = width, .height = height})),
      sink_(std::move(sink)) {
  thread_ = std::thread([this] { draw_loop(); });
}

RenderWorker::RenderWorker(const RenderOptions& options)
    : RenderWorker(options.width, options.height, {}) {
  // (the thread takes sink_ under the mutex, after the first offer)
  std::error_code ec;
  std::filesystem::create_directories(options.dir, ec);
  if (ec)
    throw UsageError(options.dir.string() + ": cannot create the frame directory: " + ec.message());
  if (options.video) {
    video_ =
        std::make_unique<VideoWriter>(*options.video, options.width, options.height, options.fps);
  }
  sink_ = [this, dir = options.dir](const render::Image& frame, const render::CameraSpec&) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06llu.png",
                  static_cast<unsigned long long>(++number_));
    render::write_png(dir / name, frame);
    if (video_) video_->write(frame.rgba, frame.width, frame.height);
  };
}

RenderWorker::~RenderWorker() {
  finish();
}

void RenderWorker::finish() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  thread_.join();
  if (video_) {
    try {
      video_->close();
      video_.reset();
    } catch (const std::exception& e) {
      spdlog::warn("video: {}", e.what());
    }
  }
}

bool RenderWorker::offer(const render::WorldSnapshot& world,
                         std::vector<render::CameraSpec> cameras) {
  {
    std::lock_guard lock(mutex_);
    if (busy_ || has_pending_ || stopping_) {
      ++skipped_;
      return false;
    }
    pending_ = world;
    pending_cameras_ = std::move(cameras);
    if (pending_cameras_.empty()) pending_cameras_.push_back(world.camera);
    has_pending_ = true;
  }
  wake_.notify_one();
  return true;
}

bool RenderWorker::ready() const {
  std::lock_guard lock(mutex_);
  return !busy_ && !has_pending_ && !stopping_;
}

std::uint64_t RenderWorker::frames_written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

void RenderWorker::draw_loop() {
  render::WorldSnapshot world;
  std::vector<render::CameraSpec> cameras;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return has_pending_ || stopping_; });
      if (!has_pending_) return;
      std::swap(world, pending_);
      std::swap(cameras, pending_cameras_);
      has_pending_ = false;
      busy_ = true;
    }
    // one frame from each camera: draw it and hand it on (a view the world cannot give, the
    // cockpit of an aircraft removed from the exercise, say, is the tower's meanwhile); a
    // failure stops the drawing, not the run
    try {
      for (const render::CameraSpec& camera : cameras) {
        world.camera = camera;
        world.camera.view = render::drawable_view(camera.view, world);
        sink_(renderer_->render(world), camera);
      }
    } catch (const std::exception& e) {
      spdlog::error("rendering stopped: {}", e.what());
      std::lock_guard lock(mutex_);
      busy_ = false;
      stopping_ = true;
      return;
    }
    std::lock_guard lock(mutex_);
    busy_ = false;
    written_ += cameras.size();
  }
}

}  // namespace disnode::node
