#pragma once
// `disnode run --render DIR`: frames of the shared world drawn on a thread of their own, so that
// rendering never slows the simulation. The frame loop offers a snapshot when one is due; if the
// last one is still being drawn, the new one is skipped and counted.

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "node/io/video.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

struct RenderOptions {
  std::filesystem::path dir;                   // DIR/frame_000001.png, ...
  std::optional<std::filesystem::path> video;  // also an MP4 through ffmpeg
  render::View view = render::View::cockpit;
  int width = 640, height = 480;
  double fps = 10.0;     // frames per second of simulated time
  double trail_s = 0.0;  // trail length behind each aircraft, s; 0 = none
};

// The widest and tallest frame --size takes, pixels.
inline constexpr int kMaxFrameSidePixels = 8192;

// "640x480" to a width and height, each 1..kMaxFrameSidePixels; throws UsageError for anything
// else.
std::pair<int, int> parse_size(const std::string& text);

// What the drawing thread does with each frame it drew, and the camera it was drawn from, on
// that thread; a throw stops the drawing.
using FrameSink = std::function<void(const render::Image&, const render::CameraSpec&)>;

class RenderWorker {
 public:
  // Creates the directory, the renderer (so that a bad size fails here) and, if asked, the video
  // stream, then starts the drawing thread. Throws UsageError or render::Error.
  explicit RenderWorker(const RenderOptions& options);
  // Frames of width x height pixels handed to `sink` (the web seat's JPEG stream).
  RenderWorker(int width, int height, FrameSink sink);
  // Calls finish().
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Hands over a snapshot without waiting, to be drawn once from each camera (from its own when
  // none are given); false (and counted) when the thread is still busy.
  bool offer(const render::WorldSnapshot& world, std::vector<render::CameraSpec> cameras = {});

  // Whether an offer now would be taken (the thread is neither drawing nor holding one), so that
  // the caller builds the snapshot only when it will be drawn; skip() counts the tick it lets go.
  bool ready() const;
  void skip() { ++skipped_; }

  // Draws the frame in hand, joins the thread and closes the video; later offers are skipped.
  void finish();

  std::uint64_t frames_written() const;
  std::uint64_t frames_skipped() const { return skipped_; }

 private:
  void draw_loop();

  std::unique_ptr<render::Renderer> renderer_;
  FrameSink sink_;
  std::uint64_t number_ = 0;  // of the last frame written to the directory, drawing thread only
  std::unique_ptr<VideoWriter> video_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  render::WorldSnapshot pending_;                    // guarded by mutex_
  std::vector<render::CameraSpec> pending_cameras_;  // guarded by mutex_
  bool has_pending_ = false, busy_ = false, stopping_ = false;
  std::uint64_t written_ = 0;  // guarded by mutex_
  std::uint64_t skipped_ = 0;  // frame loop only
  std::thread thread_;
};

}  // namespace disnode::node
