#pragma once
// `disnode run --web [ADDRESS:]PORT`: the seat at a workstation, in a web browser, served by the
// node itself on its own event loop (Boost.Beast, HTTP and WebSocket): the page, the world as
// JSON, rendered frames as JPEG and the pilot's stick back. docs/web.md describes the protocol.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "node/io/json_text.hpp"
#include "node/live/render_output.hpp"
#include "node/live/seat_link.hpp"
#include "node/web/seat_protocol.hpp"
#include "node/web/web_options.hpp"
#include "node/web/web_world.hpp"
#include "render/snapshot.hpp"

namespace disnode::node {

// Everything the server counted; GET /api/summary reports it under "web".
struct WebCounters {
  std::uint64_t http_requests = 0;
  std::uint64_t unauthorized = 0;         // answered 401: no token or a wrong one
  std::uint64_t wrong_host = 0;           // answered 421: a Host header naming another server
  std::uint64_t wrong_origin = 0;         // answered 403: a page of another origin
  std::uint64_t busy = 0;                 // answered 503: too many answers being prepared
  std::uint64_t bad_requests = 0;         // did not parse, too large, or an unknown path
  std::uint64_t connections_refused = 0;  // past kMaxWebConnections
  std::uint64_t connections_evicted = 0;  // waiting for a request, closed to make room
  std::uint64_t accept_errors = 0;        // accepting failed (no descriptor left): waited
  std::uint64_t websockets = 0;           // WebSocket sessions opened
  std::uint64_t websockets_dropped = 0;   // closed: not reading for kMaxStallS
  std::uint64_t inputs = 0;               // pilot messages taken
  std::uint64_t inputs_fired = 0;         // of them, shots (each handed to SeatLink::fire)
  std::uint64_t inputs_bad = 0;           // messages that do not parse or are out of range
  std::uint64_t inputs_throttled = 0;     // messages after which reading waited: too fast
  std::uint64_t inputs_refused = 0;       // sticks for an aircraft another page flies, shots
                                          // from a page that does not fly it
  std::uint64_t frames_sent = 0, frames_dropped = 0;  // to pages; dropped: the client was slow
  std::uint64_t updates_sent = 0, updates_dropped = 0;
  std::uint64_t updates_skipped = 0;  // ticks with the last update still being serialised
};

// Connections served at once (HTTP and WebSocket); more are closed as they come.
inline constexpr std::size_t kMaxWebConnections = 256;
// Connections still waiting for their first request, in all and from one client address; a
// newcomer past either closes the oldest such connection (of that address), so that room is kept
// for the ones that ask.
inline constexpr std::size_t kMaxWaitingConnections = 64;
inline constexpr std::size_t kMaxWaitingPerAddress = 16;
// Seconds a request's head may take to arrive, from the connection or the last answer.
inline constexpr double kHeaderDeadlineS = 5.0;
// Seconds a WebSocket client may leave its queue full before it is closed.
inline constexpr double kMaxStallS = 5.0;
// Answers being prepared off the frame loop at once; past this, 503.
inline constexpr std::size_t kMaxAnswersInPreparation = 8;
// Entities one WebSocket update carries (entities_shown); "entities_total" says how many exist.
inline constexpr std::size_t kMaxEntitiesPerUpdate = 200;
// Records of /api/summary's "remote" by default, and at most (?remote_limit=).
inline constexpr std::size_t kSummaryRemoteDefault = 100;
inline constexpr std::size_t kSummaryRemoteMax = 1000;
// Messages waiting to go to one WebSocket client; past this, new ones are dropped for it.
inline constexpr std::size_t kMaxQueuedMessages = 4;
// Pilot messages a second one client may send; past this its socket is read more slowly.
inline constexpr double kMaxInputsPerSecond = 100.0;
// Largest message a client may send, bytes; a larger one closes its WebSocket.
inline constexpr std::size_t kMaxInputMessageBytes = 4096;
// Distinct views drawn for one frame tick; when the pages ask for more, they take turns.
inline constexpr std::size_t kMaxViewsPerFrame = 4;

class WebSession;
class HttpSession;

// An HTTP answer: status, body and content type.
struct WebAnswer {
  unsigned status = 200;
  std::string body;
  std::string_view type = "text/plain";
};

class WebServer {
 public:
  // Binds and listens on the node's event loop (the node reached through `node` only); pushes
  // entities at 10 Hz to each WebSocket and frames at --fps, each page's in the view it asks for
  // (all drawn on one thread). Throws UsageError when the address cannot be bound, render::Error
  // when the renderer cannot be made.
  WebServer(boost::asio::io_context& io, SeatLink& node, const WebOptions& options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  const WebCounters& counters() const { return counters_; }
  std::uint16_t port() const;

  // --- for the sessions (web_server.cpp), on the event loop ---
  // whether the request's target, Authorization header or cookie carries the token
  bool authorized(std::string_view target, std::string_view authorization,
                  std::string_view cookie) const;
  const std::optional<std::string>& token() const { return options_.token; }
  const WebOptions& options() const { return options_; }
  // the answer to GET target, handed to `done` on the event loop (now for the page's files,
  // after the serialising thread for the API)
  void get(std::string_view target, std::function<void(WebAnswer)> done);
  // a text message from WebSocket client `session`: pilot input or a view; false when bad
  bool take_message(std::uintptr_t session, std::string_view text);
  // the client closed: its aircraft go back to their schedules
  void release(std::uintptr_t session);
  void add_session(const std::shared_ptr<WebSession>& session);
  // a connection waiting for its first request, from `address`; the oldest waiting ones are
  // closed when there are too many (kMaxWaitingConnections, kMaxWaitingPerAddress)
  void add_waiting(const std::shared_ptr<HttpSession>& session, std::uint32_t address);
  // a connection's ticket: the server counts those alive
  std::shared_ptr<const char> ticket() const { return ticket_; }
  WebCounters& count() { return counters_; }

 private:
  void accept();
  void push_update();
  void offer_frame();
  void broadcast(std::shared_ptr<const std::string> message);
  void send_frame(const std::shared_ptr<const std::string>& jpeg, const PageView& view);
  // each message to its page
  void send(const std::vector<PageMessage>& messages);
  // the world now, taken once a frame: in full the entities the updates show (and their
  // frames draw), or every one when `whole`
  std::shared_ptr<const SeatSnapshot> world(bool whole);
  // what the next update's snapshot holds in full: the entities near enough to be shown, and
  // the pages' selections
  SeatDetail update_detail() const;
  // runs make() on the serialising thread and hands its answer to done on the event loop; 503
  // when too many are being prepared
  void prepare(std::function<WebAnswer()> make, std::function<void(WebAnswer)> done);
  // what /api/summary answers: summary.json's keys with `limit` remote records from `offset`
  Json summary_json(std::size_t offset, std::size_t limit) const;
  // closes the connection waiting longest for its request (from `address`, if given); false
  // when none waits
  bool evict_oldest(std::optional<std::uint32_t> address);
  // drops from waiting_ the connections gone or no longer waiting
  void forget_done_waiting();

  boost::asio::io_context& io_;
  SeatLink& node_;
  WebOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer update_timer_, frame_timer_;
  std::shared_ptr<const SeatSnapshot> world_;
  // snapshots no longer read, kept for the next ones to reuse their storage (web_server.cpp)
  class SpareWorlds;
  std::shared_ptr<SpareWorlds> spare_worlds_;
  std::uint64_t world_frame_ = 0;  // the node's frame count when world_ was taken
  SeatDetail world_detail_;        // what world_ holds in full
  // the radius of update_detail(), from the last update made (detail_radius_m)
  double detail_radius_m_ = std::numeric_limits<double>::infinity();
  bool update_in_preparation_ = false;
  std::size_t answers_in_preparation_ = 0;
  double accept_backoff_s_ = 0;
  boost::asio::steady_timer accept_timer_;
  struct Waiting {
    std::weak_ptr<HttpSession> session;
    std::uint32_t address;
  };
  std::deque<Waiting> waiting_;  // oldest first
  std::unique_ptr<RenderWorker> render_;
  std::shared_ptr<const char> ticket_;
  std::vector<std::weak_ptr<WebSession>> sessions_;
  std::size_t view_turn_ = 0;  // the first of the distinct views drawn next, when they take turns
  SeatProtocol protocol_;      // the pages' views and pilots; a page is its session's key()
  WebCounters counters_;
  boost::asio::thread_pool serialiser_{1};  // last: joined before the rest goes
};

}  // namespace disnode::node
