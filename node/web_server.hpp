#pragma once
// `disnode run --web [ADDRESS:]PORT`: the seat at a workstation, in a web browser, served by the
// node itself on its own event loop (Boost.Beast, HTTP and WebSocket): the page, the world as
// JSON, rendered frames as JPEG and the pilot's stick back. docs/web.md describes the protocol.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "node/json_text.hpp"
#include "node/render_output.hpp"
#include "node/world_view.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

class Node;

struct WebOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;
  std::optional<std::string> token;  // --web-token: every request and WebSocket must carry it
  render::View view = render::View::cockpit;  // of the frames until a page asks for another
  int width = 640, height = 480;
  double fps = 15.0;  // frames a second to the pages
};

// "[ADDRESS:]PORT" into options.address and options.port; then the address must be 127.0.0.1
// unless a token is given. Throws UsageError naming --web and what was expected.
void parse_web_address(const std::string& text, WebOptions& options);

// Refuses (UsageError, exit 2) what would open the seat to others: an address other than
// 127.0.0.1 without a token, or an empty token.
void check_web_access(const WebOptions& options);

// Everything the server counted; GET /api/summary reports it under "web".
struct WebCounters {
  std::uint64_t http_requests = 0;
  std::uint64_t unauthorized = 0;         // answered 401: no token or a wrong one
  std::uint64_t bad_requests = 0;         // did not parse, too large, or an unknown path
  std::uint64_t connections_refused = 0;  // past kMaxWebConnections
  std::uint64_t websockets = 0;           // WebSocket sessions opened
  std::uint64_t inputs = 0;               // pilot messages taken
  std::uint64_t inputs_bad = 0;           // messages that do not parse or are out of range
  std::uint64_t inputs_throttled = 0;     // messages after which reading waited: too fast
  std::uint64_t frames_sent = 0, frames_dropped = 0;  // to pages; dropped: the client was slow
  std::uint64_t updates_sent = 0, updates_dropped = 0;
};

// Connections served at once (HTTP and WebSocket); more are closed as they come.
inline constexpr std::size_t kMaxWebConnections = 256;
// Messages waiting to go to one WebSocket client; past this, new ones are dropped for it.
inline constexpr std::size_t kMaxQueuedMessages = 4;
// Pilot messages a second one client may send; past this its socket is read more slowly.
inline constexpr double kMaxInputsPerSecond = 100.0;
// Largest message a client may send, bytes; a larger one closes its WebSocket.
inline constexpr std::size_t kMaxInputMessageBytes = 4096;
// Distinct views drawn for one frame tick; when the pages ask for more, they take turns.
inline constexpr std::size_t kMaxViewsPerFrame = 4;

// The frames one page asks for: its view and, for the tower, the entity it follows (a snapshot
// id, see WorldView::update), or none: down the runway.
struct PageView {
  render::View view = render::View::cockpit;
  std::optional<std::uint64_t> tower_target_id;
  bool operator==(const PageView&) const = default;
};

class WebSession;

class WebServer {
 public:
  // Binds and listens on the node's event loop; pushes entities at 10 Hz to each WebSocket and
  // frames at --fps, each page's in the view it asks for (all drawn on one thread). Throws
  // UsageError when the address cannot be bound, render::Error when the renderer cannot be made.
  WebServer(boost::asio::io_context& io, Node& node, const WebOptions& options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  const WebCounters& counters() const { return counters_; }
  std::uint16_t port() const;

  // --- for the sessions (node/web_server.cpp), on the event loop ---
  // whether the request's target, Authorization header or cookie carries the token
  bool authorized(std::string_view target, std::string_view authorization,
                  std::string_view cookie) const;
  const std::optional<std::string>& token() const { return options_.token; }
  // the response body and content type of GET target, or nothing for an unknown path
  std::optional<std::pair<std::string, std::string_view>> get(std::string_view path);
  // a text message from WebSocket client `session`: pilot input or a view; false when bad
  bool take_message(std::uintptr_t session, std::string_view text);
  // the client closed: its aircraft go back to their schedules
  void release(std::uintptr_t session);
  void add_session(const std::shared_ptr<WebSession>& session);
  // a connection's ticket: the server counts those alive
  std::shared_ptr<const char> ticket() const { return ticket_; }
  WebCounters& count() { return counters_; }

 private:
  void accept();
  void push_update();
  void offer_frame();
  void broadcast(std::shared_ptr<const std::string> message);
  void send_frame(const std::shared_ptr<const std::string>& jpeg, const PageView& view);
  void send_view(std::uintptr_t session);
  Json entities(double unix_s) const;

  boost::asio::io_context& io_;
  Node& node_;
  WebOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer update_timer_, frame_timer_;
  WorldView world_view_;
  std::unique_ptr<RenderWorker> render_;
  std::shared_ptr<const char> ticket_;
  std::vector<std::weak_ptr<WebSession>> sessions_;
  std::unordered_map<std::uintptr_t, PageView> views_;  // per open WebSocket session
  std::size_t view_turn_ = 0;  // the first of the distinct views drawn next, when they take turns
  std::vector<std::optional<std::uintptr_t>> pilots_;  // per local aircraft: the session flying it
  WebCounters counters_;
};

}  // namespace disnode::node
