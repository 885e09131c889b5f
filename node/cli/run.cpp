#include "node/cli/run.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>

#include "config/text.hpp"
#include "dynamics/error.hpp"
#include "node/live/node.hpp"
#include "node/live/snapshot.hpp"
#include "node/net/event_loop.hpp"
#include "node/net/unix_clock.hpp"
#include "node/web/web_server.hpp"

namespace disnode::node {

namespace {

namespace asio = boost::asio;
using Clock = asio::steady_timer::clock_type;  // CLOCK_MONOTONIC

// The longest hold-up the loop catches up by running the missed frames back to back (a busy
// machine's hiccup); after a longer one it skips to the present.
constexpr double kCatchUpS = 0.1;

// The node's event loop: one io_context on this thread with the frame timer, the DIS socket's
// readiness and SIGINT/SIGTERM (StopSignals, as the tools have); more sockets and servers can
// join it. Frame k is due at start + k dt on the monotonic clock and stamped start_unix + k dt.
class FrameLoop {
 public:
  FrameLoop(asio::io_context& io, Node& node, std::optional<double> duration_s)
      : io_(io),
        node_(node),
        timer_(io),
        signals_(io),
        dt_s_(node.frame_step_s()),
        last_frame_(
            duration_s ? static_cast<std::uint64_t>(std::llround(*duration_s / node.frame_step_s()))
                       : std::numeric_limits<std::uint64_t>::max()) {}

  // Runs frames until the duration ends or a signal comes; returns the signal (0 if none).
  // The last frame's UNIX time is in last_unix_s(). Exceptions from a frame propagate.
  int run() {
    start_ = Clock::now();
    start_unix_s_ = unix_now_s();
    unix_s_ = start_unix_s_;
    // the first frame starts the clocks of the node's tables; datagrams are taken after it
    on_frame_due(0);
    wait_for_datagrams();
    io_.run();
    return signals_.signal();
  }

  double last_unix_s() const { return unix_s_; }

 private:
  // when frame k is due
  Clock::time_point due(std::uint64_t k) const {
    return start_ + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double>(static_cast<double>(k) * dt_s_));
  }

  // the timer for frame k, at its absolute deadline (a wait already pending is cancelled)
  void schedule(std::uint64_t k) {
    next_frame_ = k;
    timer_.expires_at(due(k));
    timer_.async_wait([this, k](const boost::system::error_code& ec) {
      // a wait that had already expired when the socket's handler ran frame k is stale
      if (!ec && k == next_frame_) on_frame_due(k);
    });
  }

  // frame k is due: a frame more than a period late is counted; a hiccup of up to kCatchUpS is
  // caught up (the frames run back to back, each at its own time), but after a longer hold-up
  // (a stopped process) the frames whose time has passed are skipped, and the present one is run
  void on_frame_due(std::uint64_t k) {
    const Clock::time_point now = Clock::now();
    std::uint64_t present = k;
    const double late_s = std::chrono::duration<double>(now - due(k)).count();
    if (late_s > dt_s_) node_.count_late_frame();
    if (late_s > kCatchUpS) {
      const double behind_s = std::chrono::duration<double>(now - start_).count();
      present = std::min(last_frame_, static_cast<std::uint64_t>(std::floor(behind_s / dt_s_)));
      node_.count_skipped_frames(present - k);
    }
    unix_s_ = start_unix_s_ + static_cast<double>(present) * dt_s_;
    node_.frame(unix_s_, ran_ ? present - last_run_ : 1);
    ran_ = true;
    last_run_ = present;
    if (present >= last_frame_ || node_.stop_requested()) {
      stop();
      return;
    }
    schedule(present + 1);
  }

  // datagrams are taken as they come, between frames, in recvmmsg batches; when the next frame
  // is already due, it runs first (and takes them), so that every report is placed at a frame
  // no older than the one before its timestamp
  void wait_for_datagrams() {
    node_.transport().async_wait_readable([this](const boost::system::error_code& ec) {
      if (ec) return;
      if (Clock::now() >= due(next_frame_)) {
        on_frame_due(next_frame_);
      } else {
        node_.take_waiting();
      }
      if (!stopped_) wait_for_datagrams();
    });
  }

  void stop() {
    stopped_ = true;
    timer_.cancel();
    node_.transport().cancel();
    io_.stop();  // and whatever else is on the loop (the web seat)
  }

  asio::io_context& io_;
  Node& node_;
  asio::steady_timer timer_;
  StopSignals signals_;  // a signal stops io_ at once
  double dt_s_;
  std::uint64_t last_frame_;
  Clock::time_point start_;
  double start_unix_s_ = 0, unix_s_ = 0;
  std::uint64_t last_run_ = 0, next_frame_ = 0;
  bool ran_ = false, stopped_ = false;
};

}  // namespace

std::string run_summary(const Json& summary) {
  const auto count = [&summary](const char* key) { return summary[key].get<std::uint64_t>(); };
  using config::counted;
  char duration[32];
  std::snprintf(duration, sizeof duration, "%.1f s", summary["duration_s"].get<double>());
  std::string text = "run: " + counted(count("frames"), "frame", "frames") + " in " + duration +
                     " (" + std::to_string(count("late_frames")) + " late, " +
                     std::to_string(count("frames_skipped")) + " skipped); " +
                     counted(count("pdus_sent"), "PDU", "PDUs") + " sent (" +
                     std::to_string(count("send_errors")) + " refused by the kernel), " +
                     std::to_string(count("pdus_received")) + " received from " +
                     counted(count("entities_seen"), "remote entity", "remote entities") + " (" +
                     std::to_string(count("entities_present")) + " at the end); " +
                     counted(count("malformed"), "malformed datagram", "malformed datagrams") +
                     ", " + std::to_string(count("dropped")) + " dropped by the kernel";
  if (summary.contains("identity_conflicts")) {
    text += "; " + counted(count("identity_conflicts"), "identity conflict", "identity conflicts");
  }
  return text + ". --log DIR keeps this and more in DIR/summary.json.";
}

int run(const RunOptions& options) {
  config::Exercise exercise = config::load_exercise(options.exercise);
  if (options.crowd) make_crowd(exercise, *options.crowd);
  const render::View view = options.view.value_or(default_view(exercise));
  std::optional<WebOptions> web_options = options.web;
  if (web_options) {
    web_options->token =
        web_token_from(options.web_token, options.web_token_file, std::getenv("DISNODE_WEB_TOKEN"));
    web_options->hosts = options.web_hosts;
    web_options->origins = options.web_origins;
    web_options->view = view;
    web_options->width = options.render_options.width;
    web_options->height = options.render_options.height;
    if (options.fps) web_options->fps = *options.fps;
    check_web_access(*web_options);  // before anything opens
  }
  for (const std::string& warning : exercise.warnings) spdlog::warn("{}", warning);
  NodeOptions node_options = options.node;
  node_options.listen_to_cells = !options.crowd;  // a crowd is heard, it does not listen
  if (options.render) {
    node_options.render = options.render_options;
    node_options.render->view = view;
    if (options.fps) node_options.render->fps = *options.fps;
  }
  asio::io_context io;
  Node node(io, exercise, node_options);
  std::optional<WebServer> web;
  if (web_options) web.emplace(io, node, *web_options);
  FrameLoop loop(io, node, options.duration_s);

  // every way out leaves the exercise cleanly: peers drop our aircraft at once, and the
  // summary is written; a failure mid-run is reported after that
  int signal = 0;
  try {
    signal = loop.run();
  } catch (const std::exception&) {
    const std::exception_ptr failure = std::current_exception();
    try {
      node.deactivate(loop.last_unix_s());
    } catch (const std::exception& e) {
      spdlog::error("while leaving after a failure: {}", e.what());
    }
    try {
      node.finish(loop.last_unix_s());
    } catch (const std::exception& e) {
      spdlog::error("while leaving after a failure: {}", e.what());
    }
    std::rethrow_exception(failure);
  }
  if (signal != 0) spdlog::info("signal {}: leaving", signal);
  node.deactivate(loop.last_unix_s());
  node.finish(loop.last_unix_s());
  if (!options.node.log_dir) {
    std::fprintf(stderr, "%s\n", run_summary(node.summary(loop.last_unix_s())).c_str());
  }
  return 0;
}

}  // namespace disnode::node
