#include "node/web/web_server.hpp"

#include <spdlog/spdlog.h>
#include <turbojpeg.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cassert>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <mutex>
#include <variant>

#include "config/text.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/orientation.hpp"
#include "dynamics/units.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/snapshot.hpp"
#include "node/net/address.hpp"
#include "node/net/unix_clock.hpp"
#include "node/web/seat_protocol.hpp"
#include "node/web/web_page/index.html.hpp"
#include "node/web/web_page/map.js.hpp"
#include "node/web/web_page/pilot.js.hpp"
#include "node/web/web_page/seat.js.hpp"
#include "node/web/web_page/style.css.hpp"
#include "render/error.hpp"

namespace disnode::node {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr auto kUpdatePeriod = std::chrono::milliseconds(100);  // entities to the pages, 10 Hz
constexpr double kFreshWorldS = 0.05;  // a snapshot this young serves again (frame and update)
constexpr std::uint32_t kMaxRequestBytes = 8192;  // head and body together
constexpr int kJpegQuality = 80;
constexpr int kSendBufferBytes = 256 * 1024;  // per WebSocket: about half a second of frames
constexpr double kMaxAcceptBackoffS = 1.0;    // waiting to accept again, when descriptors ran out

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

// RGBA frame to JPEG bytes
std::string jpeg_of(const render::Image& image) {
  tjhandle handle = tjInitCompress();
  if (handle == nullptr) throw RunError("libjpeg-turbo: cannot make a compressor");
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  const int status = tjCompress2(handle, image.rgba.data(), image.width, 0, image.height, TJPF_RGBA,
                                 &jpeg, &size, TJSAMP_420, kJpegQuality, TJFLAG_FASTDCT);
  std::string bytes;
  if (status == 0) bytes.assign(reinterpret_cast<const char*>(jpeg), size);
  const std::string failure = status == 0 ? "" : tjGetErrorStr2(handle);
  tjFree(jpeg);
  tjDestroy(handle);
  if (status != 0) throw RunError("libjpeg-turbo: " + failure);
  return bytes;
}

// a count from a query, at most `high`: the default when absent, nothing when not a number
std::optional<std::size_t> count_in(std::string_view query, std::string_view name,
                                    std::size_t fallback, std::size_t high) {
  const std::optional<std::string_view> text = field_value(query, name, '&');
  if (!text) return fallback;
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc{} || end != text->data() + text->size() || value > high) return std::nullopt;
  return value;
}

// Bytes a search may hold: markings are 11, entity IDs at most 17 ("65535:65535:65535").
constexpr std::size_t kMaxSearchBytes = 64;

// a point "north,east,down" of three finite numbers (m), or nothing
std::optional<Eigen::Vector3d> point_in(std::string_view text) {
  Eigen::Vector3d point;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',') : text.size();
    if (end == std::string_view::npos) return std::nullopt;
    double value = 0;
    const auto [stop, ec] = std::from_chars(text.data(), text.data() + end, value);
    if (ec != std::errc{} || stop != text.data() + end || !std::isfinite(value))
      return std::nullopt;
    point[k] = value;
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return point;
}

// what /api/entities?... asks for, or what is wrong with it
std::variant<EntityQuery, std::string> entity_query(std::string_view query) {
  constexpr std::size_t kAll = std::numeric_limits<std::size_t>::max();
  const std::optional<std::size_t> offset = count_in(query, "offset", 0, kAll);
  const std::optional<std::size_t> limit = count_in(query, "limit", kAll, kAll);
  if (!offset || !limit) return "offset, limit: counts";
  EntityQuery q;
  q.offset = *offset;
  q.limit = *limit;
  if (field_value(query, "near", '&')) {
    q.near = count_in(query, "near", 0, kAll);
    if (!q.near) return "near: a count of entities";
  }
  if (const std::optional<std::string_view> at = field_value(query, "at", '&')) {
    if (!q.near) return "at: only with near=N";
    const std::optional<std::string> text = percent_decoded(*at);
    q.at = text ? point_in(*text) : std::nullopt;
    if (!q.at) return "at: north,east,down in metres, three finite numbers";
  }
  if (const std::optional<std::string_view> search = field_value(query, "search", '&')) {
    q.search = percent_decoded(*search);
    if (!q.search || q.search->empty() || q.search->size() > kMaxSearchBytes) {
      return "search: 1 to " + std::to_string(kMaxSearchBytes) + " characters, percent-encoded";
    }
  }
  return q;
}

}  // namespace

// One WebSocket client: reads its messages (throttled), writes updates and frames from a
// bounded queue (dropping, for a client that does not read, and closing it when it stops reading).
class WebSession : public std::enable_shared_from_this<WebSession> {
 public:
  WebSession(WebServer& server, tcp::socket socket, std::shared_ptr<const char> ticket)
      : server_(server),
        ws_(std::move(socket)),
        ticket_(std::move(ticket)),
        wait_(ws_.get_executor()) {}

  void start(http::request<http::string_body> request) {
    websocket::stream_base::timeout timeout{};
    timeout.handshake_timeout = std::chrono::seconds(5);
    timeout.idle_timeout = std::chrono::seconds(10);  // half of it, a ping; no pong: closed
    timeout.keep_alive_pings = true;
    ws_.set_option(timeout);
    ws_.read_message_max(kMaxInputMessageBytes);
    ws_.auto_fragment(false);
    // a small send buffer: a client that does not read fills it soon, and its queue then drops
    boost::system::error_code ignored;
    beast::get_lowest_layer(ws_).socket().set_option(
        asio::socket_base::send_buffer_size(kSendBufferBytes), ignored);
    ws_.async_accept(request, [self = shared_from_this()](const beast::error_code& ec) {
      if (ec) return;
      self->open_ = true;
      ++self->server_.count().websockets;
      self->server_.add_session(self);
      self->read();
    });
  }

  // the server's name for this session
  std::uintptr_t key() const { return reinterpret_cast<std::uintptr_t>(this); }

  // queues a message; false (the caller counts it) when the client is that far behind. A client
  // whose queue stays full for kMaxStallS is closed.
  bool send(std::shared_ptr<const std::string> message, bool binary) {
    if (!open_) return false;
    if (queue_.size() >= kMaxQueuedMessages) {
      const auto now = std::chrono::steady_clock::now();
      if (!stalled_since_) stalled_since_ = now;
      if (now - *stalled_since_ > seconds(kMaxStallS)) {
        ++server_.count().websockets_dropped;
        asio::post(ws_.get_executor(), [self = shared_from_this()] { self->close(); });
      }
      return false;
    }
    queue_.push_back({std::move(message), binary});
    if (queue_.size() == 1) write();
    return true;
  }

 private:
  struct Outgoing {
    std::shared_ptr<const std::string> bytes;
    bool binary;
  };

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](const beast::error_code& ec, std::size_t) {
      self->on_read(ec);
    });
  }

  void on_read(const beast::error_code& ec) {
    if (ec) {
      if (ec == websocket::error::message_too_big) ++server_.count().inputs_bad;
      close();
      return;
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!ws_.got_text() || !server_.take_message(key(), text)) ++server_.count().inputs_bad;

    // a token bucket: past the rate, the next read waits (the kernel's buffer then holds the
    // client back), so a flood costs the loop no more than kMaxInputsPerSecond messages
    const auto now = std::chrono::steady_clock::now();
    const double refill = std::chrono::duration<double>(now - last_read_).count();
    last_read_ = now;
    tokens_ = std::min(kMaxInputsPerSecond / 10, tokens_ + refill * kMaxInputsPerSecond) - 1;
    if (tokens_ >= 0) {
      read();
      return;
    }
    ++server_.count().inputs_throttled;
    wait_.expires_after(seconds(-tokens_ / kMaxInputsPerSecond));
    wait_.async_wait([self = shared_from_this()](const beast::error_code& wait_ec) {
      if (!wait_ec) self->read();
    });
  }

  void write() {
    const Outgoing& out = queue_.front();
    ws_.binary(out.binary);
    ws_.async_write(asio::buffer(*out.bytes),
                    [self = shared_from_this()](const beast::error_code& ec, std::size_t) {
                      if (ec) {
                        self->close();
                        return;
                      }
                      self->stalled_since_.reset();
                      self->queue_.pop_front();
                      if (!self->queue_.empty()) self->write();
                    });
  }

  void close() {
    if (!open_) return;
    open_ = false;
    queue_.clear();
    wait_.cancel();
    server_.release(key());
    beast::get_lowest_layer(ws_).close();
  }

  WebServer& server_;
  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<const char> ticket_;
  beast::flat_buffer buffer_;
  std::deque<Outgoing> queue_;
  asio::steady_timer wait_;
  double tokens_ = kMaxInputsPerSecond / 10;
  std::chrono::steady_clock::time_point last_read_ = std::chrono::steady_clock::now();
  std::optional<std::chrono::steady_clock::time_point> stalled_since_;  // queue full since
  bool open_ = false;
};

// One HTTP connection: requests one after the other (keep-alive), or an upgrade to /ws. Until its
// first request passes, it is one of the server's waiting connections.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(WebServer& server, tcp::socket socket)
      : server_(server), stream_(std::move(socket)), ticket_(server.ticket()) {
    boost::system::error_code ec;
    const tcp::endpoint local = stream_.socket().local_endpoint(ec);
    if (!ec) local_address_ = local.address().to_string();
  }

  void start() {
    boost::system::error_code ec;
    const tcp::endpoint remote = stream_.socket().remote_endpoint(ec);
    server_.add_waiting(shared_from_this(),
                        !ec && remote.address().is_v4() ? remote.address().to_v4().to_uint() : 0);
    read();
  }

  // still waiting for its first request to pass
  bool waiting() const { return waiting_; }

  // closed to make room for newcomers (it was waiting the longest)
  void evict() {
    evicted_ = true;
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(kMaxRequestBytes);
    parser_->body_limit(kMaxRequestBytes);
    stream_.expires_after(seconds(kHeaderDeadlineS));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](const beast::error_code& ec, std::size_t) {
                       self->on_read(ec);
                     });
  }

  void on_read(const beast::error_code& ec) {
    if (evicted_) return;
    if (ec == http::error::end_of_stream) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    if (ec) {
      if (ec != beast::error::timeout) {
        ++server_.count().bad_requests;
        respond(http::status::bad_request, "text/plain", "bad request\n", false);
      }
      return;
    }
    ++server_.count().http_requests;
    http::request<http::string_body> request = parser_->release();
    const std::string_view target = request.target();
    const WebOptions& options = server_.options();
    const std::uint16_t port = server_.port();

    // a name of this server only (DNS rebinding), a page of its own origin only (cross-site
    // requests and WebSockets), then the token
    if (!host_accepted(request[http::field::host], local_address_, port, options.hosts)) {
      ++server_.count().wrong_host;
      respond(http::status::misdirected_request, "text/plain",
              "this server does not answer to that Host\n", false);
      return;
    }
    const auto origin = request.find(http::field::origin);
    if (!origin_accepted(origin == request.end() ? std::string_view{} : origin->value(),
                         origin != request.end(), local_address_, port, options.hosts,
                         options.origins)) {
      ++server_.count().wrong_origin;
      respond(http::status::forbidden, "text/plain", "a page of another origin\n", false);
      return;
    }
    if (!server_.authorized(target, request[http::field::authorization],
                            request[http::field::cookie])) {
      ++server_.count().unauthorized;
      respond(http::status::unauthorized, "text/plain", "a token is needed: ?token=TOKEN\n",
              request.keep_alive());
      return;
    }
    waiting_ = false;
    if (path_of(target) == "/ws" && websocket::is_upgrade(request)) {
      stream_.expires_never();
      std::make_shared<WebSession>(server_, stream_.release_socket(), ticket_)
          ->start(std::move(request));
      return;
    }
    if (request.method() != http::verb::get) {
      ++server_.count().bad_requests;
      respond(http::status::method_not_allowed, "text/plain", "GET only\n", request.keep_alive());
      return;
    }
    // a page opened with ?token=... keeps it in a cookie, for its modules and its WebSocket
    std::string cookie;
    if (server_.token() && field_value(query_of(target), "token", '&')) {
      cookie = std::string(kTokenCookie) + "=" + *server_.token() + "; HttpOnly; SameSite=Strict";
    }
    server_.get(target, [self = shared_from_this(), keep_alive = request.keep_alive(),
                         cookie = std::move(cookie)](WebAnswer answer) {
      self->respond(static_cast<http::status>(answer.status), answer.type, std::move(answer.body),
                    keep_alive, answer.status == 200 ? cookie : std::string{});
    });
  }

  void respond(http::status status, std::string_view type, std::string body, bool keep_alive,
               const std::string& cookie = {}) {
    auto response = std::make_shared<http::response<http::string_body>>(status, 11);
    response->set(http::field::server, "disnode");
    response->set(http::field::content_type, type);
    response->set(http::field::cache_control, "no-store");
    if (!cookie.empty()) response->set(http::field::set_cookie, cookie);
    response->body() = std::move(body);
    response->keep_alive(keep_alive);
    response->prepare_payload();
    stream_.expires_after(seconds(kHeaderDeadlineS));
    http::async_write(
        stream_, *response,
        [self = shared_from_this(), response](const beast::error_code& ec, std::size_t) {
          if (!ec && response->keep_alive()) {
            self->read();
          } else {
            beast::error_code ignored;
            self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
          }
        });
  }

  WebServer& server_;
  beast::tcp_stream stream_;
  std::shared_ptr<const char> ticket_;
  std::string local_address_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  bool waiting_ = true, evicted_ = false;
};

// Snapshots handed back, on the event loop or the serialising thread, for the next to reuse.
class WebServer::SpareWorlds {
 public:
  std::unique_ptr<SeatSnapshot> take() {
    std::lock_guard lock(mutex_);
    if (spare_.empty()) return std::make_unique<SeatSnapshot>();
    std::unique_ptr<SeatSnapshot> w = std::move(spare_.back());
    spare_.pop_back();
    return w;
  }
  void give(std::unique_ptr<SeatSnapshot> w) {
    std::lock_guard lock(mutex_);
    if (spare_.size() < kKept) spare_.push_back(std::move(w));
  }

 private:
  static constexpr std::size_t kKept = 4;  // in use at once: the one served, a few serialised
  std::mutex mutex_;
  std::vector<std::unique_ptr<SeatSnapshot>> spare_;
};

WebServer::WebServer(asio::io_context& io, SeatLink& node, const WebOptions& options)
    : io_(io),
      node_(node),
      options_(options),
      acceptor_(io),
      update_timer_(io),
      frame_timer_(io),
      spare_worlds_(std::make_shared<SpareWorlds>()),
      accept_timer_(io),
      ticket_(std::make_shared<const char>('\0')),
      protocol_(node, options.view) {
  check_web_access(options);
  check_view(options.view, protocol_.any_piloted());
  const tcp::endpoint endpoint(asio::ip::make_address_v4(options.address), options.port);
  boost::system::error_code ec;
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw UsageError("--web " + options.address + ":" + std::to_string(options.port) +
                     ": cannot listen: " + ec.message());
  }
  render_ = std::make_unique<RenderWorker>(
      options.width, options.height,
      [this](const render::Image& frame, const render::CameraSpec& camera) {
        auto jpeg = std::make_shared<const std::string>(jpeg_of(frame));
        const PageView view{camera.view, camera.tower_target_id};
        asio::post(io_, [this, jpeg, view] { send_frame(jpeg, view); });
      });
  spdlog::info("web seat on http://{}:{}/{}", options.address, port(),
               options.token ? " (with a token)" : "");
  accept();
  push_update();
  offer_frame();
}

WebServer::~WebServer() {
  serialiser_.stop();
  serialiser_.join();
  render_->finish();
}

std::uint16_t WebServer::port() const {
  return acceptor_.local_endpoint().port();
}

void WebServer::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (ec) {
      // out of descriptors, say: the connection waits in the backlog while the loop waits too,
      // longer each time, instead of trying again at once
      ++counters_.accept_errors;
      if (accept_backoff_s_ == 0) spdlog::warn("web seat: cannot accept: {}", ec.message());
      accept_backoff_s_ = std::clamp(2 * accept_backoff_s_, 0.01, kMaxAcceptBackoffS);
      accept_timer_.expires_after(seconds(accept_backoff_s_));
      accept_timer_.async_wait([this](const boost::system::error_code& wait_ec) {
        if (!wait_ec) accept();
      });
      return;
    }
    accept_backoff_s_ = 0;
    // the server's own ticket is one of the copies; when all are taken, the connection that
    // waited longest for its request makes room
    if (static_cast<std::size_t>(ticket_.use_count()) > kMaxWebConnections && !evict_oldest({})) {
      ++counters_.connections_refused;
    } else {
      std::make_shared<HttpSession>(*this, std::move(socket))->start();
    }
    accept();
  });
}

void WebServer::forget_done_waiting() {
  std::erase_if(waiting_, [](const Waiting& w) {
    const std::shared_ptr<HttpSession> s = w.session.lock();
    return !s || !s->waiting();
  });
}

bool WebServer::evict_oldest(std::optional<std::uint32_t> address) {
  forget_done_waiting();
  const auto oldest = std::find_if(waiting_.begin(), waiting_.end(), [&](const Waiting& w) {
    return !address || w.address == *address;
  });
  if (oldest == waiting_.end()) return false;
  if (const std::shared_ptr<HttpSession> s = oldest->session.lock()) s->evict();
  waiting_.erase(oldest);
  ++counters_.connections_evicted;
  return true;
}

void WebServer::add_waiting(const std::shared_ptr<HttpSession>& session, std::uint32_t address) {
  forget_done_waiting();
  const auto from_address = static_cast<std::size_t>(std::count_if(
      waiting_.begin(), waiting_.end(), [&](const Waiting& w) { return w.address == address; }));
  if (from_address >= kMaxWaitingPerAddress) {
    evict_oldest(address);
  } else if (waiting_.size() >= kMaxWaitingConnections) {
    evict_oldest({});
  }
  waiting_.push_back({session, address});
}

bool WebServer::authorized(std::string_view target, std::string_view authorization,
                           std::string_view cookie) const {
  return token_carried(options_.token, target, authorization, cookie);
}

void WebServer::get(std::string_view target, std::function<void(WebAnswer)> done) {
  struct File {
    std::string_view path, type, text;
  };
  static constexpr File kFiles[] = {
      {"/", "text/html; charset=utf-8", kWebIndexHtml},
      {"/seat.js", "text/javascript", kWebSeatJs},
      {"/map.js", "text/javascript", kWebMapJs},
      {"/pilot.js", "text/javascript", kWebPilotJs},
      {"/style.css", "text/css", kWebStyleCss},
  };
  const std::string_view path = path_of(target);
  for (const File& f : kFiles) {
    if (f.path == path) {
      done({.status = 200, .body = std::string(f.text), .type = f.type});
      return;
    }
  }
  if (path == "/api/entities") {
    // what is asked for, or why it cannot be
    std::variant<EntityQuery, std::string> query = entity_query(query_of(target));
    if (const std::string* bad = std::get_if<std::string>(&query)) {
      ++counters_.bad_requests;
      done({.status = 400, .body = *bad + "\n"});
      return;
    }
    // the whole world's snapshot here; the choice and its JSON on the serialising thread
    prepare(
        [w = world(true), &plane = node_.plane(), q = std::get<EntityQuery>(std::move(query))] {
          return WebAnswer{.status = 200,
                           .body = json_text(entities_json(*w, plane, entities_listed(*w, q))),
                           .type = "application/json"};
        },
        std::move(done));
    return;
  }
  if (path == "/api/map") {
    // every entity's place, which every snapshot holds
    prepare(
        [w = world(false)] {
          return WebAnswer{
              .status = 200, .body = map_bytes(*w), .type = "application/octet-stream"};
        },
        std::move(done));
    return;
  }
  if (path == "/api/summary") {
    const std::optional<std::size_t> offset =
        count_in(query_of(target), "remote_offset", 0, std::numeric_limits<std::size_t>::max());
    const std::optional<std::size_t> limit =
        count_in(query_of(target), "remote_limit", kSummaryRemoteDefault, kSummaryRemoteMax);
    if (!offset || !limit) {
      ++counters_.bad_requests;
      done({.status = 400,
            .body = "remote_offset: a count; remote_limit: a count up to " +
                    std::to_string(kSummaryRemoteMax) + "\n"});
      return;
    }
    auto summary = std::make_shared<Json>(summary_json(*offset, *limit));
    prepare(
        [summary] {
          return WebAnswer{.status = 200, .body = json_text(*summary), .type = "application/json"};
        },
        std::move(done));
    return;
  }
  ++counters_.bad_requests;
  done({.status = 404, .body = "not found\n"});
}

Json WebServer::summary_json(std::size_t offset, std::size_t limit) const {
  // summary.json's keys, with one page of the remote history
  Json summary = node_.summary(unix_now_s(), HistoryRange{.offset = offset, .limit = limit});
  summary["remote_page"] = {{"offset", offset}, {"limit", limit}, {"total", node_.history_size()}};
  const WebCounters& c = counters_;
  summary["web"] = {{"http_requests", c.http_requests},
                    {"unauthorized", c.unauthorized},
                    {"wrong_host", c.wrong_host},
                    {"wrong_origin", c.wrong_origin},
                    {"busy", c.busy},
                    {"bad_requests", c.bad_requests},
                    {"connections_refused", c.connections_refused},
                    {"connections_evicted", c.connections_evicted},
                    {"accept_errors", c.accept_errors},
                    {"websockets", c.websockets},
                    {"websockets_dropped", c.websockets_dropped},
                    {"inputs", c.inputs},
                    {"inputs_fired", c.inputs_fired},
                    {"inputs_bad", c.inputs_bad},
                    {"inputs_throttled", c.inputs_throttled},
                    {"inputs_refused", c.inputs_refused},
                    {"frames_sent", c.frames_sent},
                    {"frames_dropped", c.frames_dropped},
                    {"updates_sent", c.updates_sent},
                    {"updates_dropped", c.updates_dropped},
                    {"updates_skipped", c.updates_skipped},
                    {"frames_render_skipped", render_->frames_skipped()}};
  return summary;
}

void WebServer::prepare(std::function<WebAnswer()> make, std::function<void(WebAnswer)> done) {
  if (answers_in_preparation_ >= kMaxAnswersInPreparation) {
    ++counters_.busy;
    done({.status = 503, .body = "busy: try again\n"});
    return;
  }
  ++answers_in_preparation_;
  asio::post(serialiser_, [this, make = std::move(make), done = std::move(done)]() mutable {
    asio::post(io_, [this, answer = make(), done = std::move(done)]() mutable {
      --answers_in_preparation_;
      done(std::move(answer));
    });
  });
}

SeatDetail WebServer::update_detail() const {
  SeatDetail detail{.radius_m = detail_radius_m_, .ids = {}};
  for (const auto& [session, view] : protocol_.views()) {
    if (view.tower_target_id) detail.ids.push_back(*view.tower_target_id);
  }
  return detail;
}

std::shared_ptr<const SeatSnapshot> WebServer::world(bool whole) {
  // once a frame at most, however many ask, and the last one while it is young and holds what
  // is asked for in full
  const std::uint64_t frame = node_.frames();
  const SeatDetail detail = whole ? SeatDetail{} : update_detail();
  if (world_ && (frame == world_frame_ || unix_now_s() - world_->unix_s < kFreshWorldS) &&
      (world_->whole || world_detail_ == detail)) {
    return world_;
  }
  // into a snapshot handed back (by whichever thread let it go last), so that the frame loop
  // neither allocates nor frees 10,000 entities' worth: on a busy machine that made it wait on
  // the memory locks other threads held
  std::unique_ptr<SeatSnapshot> w = spare_worlds_->take();
  node_.snapshot(unix_now_s(), detail, *w);
  world_detail_ = detail;
  for (EntityFacts& f : w->facts) {
    if (f.aircraft) f.live = protocol_.flown(*f.aircraft);
  }
  world_ =
      std::shared_ptr<const SeatSnapshot>(w.release(), [spare = spare_worlds_](SeatSnapshot* done) {
        spare->give(std::unique_ptr<SeatSnapshot>(done));
      });
  world_frame_ = frame;
  return world_;
}

bool WebServer::take_message(std::uintptr_t session, std::string_view text) {
  SeatProtocol::Answer answer = protocol_.take(session, text);
  if (answer.outcome == SeatProtocol::Outcome::flown) ++counters_.inputs;
  if (answer.outcome == SeatProtocol::Outcome::fired) {
    ++counters_.inputs;
    ++counters_.inputs_fired;
  }
  if (answer.outcome == SeatProtocol::Outcome::refused) ++counters_.inputs_refused;
  send(answer.messages);
  return answer.outcome != SeatProtocol::Outcome::bad;
}

void WebServer::release(std::uintptr_t session) {
  send(protocol_.close(session));
}

void WebServer::add_session(const std::shared_ptr<WebSession>& session) {
  std::erase_if(sessions_, [](const std::weak_ptr<WebSession>& s) { return s.expired(); });
  sessions_.push_back(session);
  send(protocol_.open(session->key()));
}

void WebServer::broadcast(std::shared_ptr<const std::string> message) {
  for (const std::weak_ptr<WebSession>& weak : sessions_) {
    const std::shared_ptr<WebSession> s = weak.lock();
    if (!s) continue;
    ++(s->send(message, false) ? counters_.updates_sent : counters_.updates_dropped);
  }
}

void WebServer::send_frame(const std::shared_ptr<const std::string>& jpeg, const PageView& view) {
  for (const std::weak_ptr<WebSession>& weak : sessions_) {
    const std::shared_ptr<WebSession> s = weak.lock();
    if (!s) continue;
    const auto asked = protocol_.views().find(s->key());
    if (asked == protocol_.views().end() || asked->second != view) continue;
    ++(s->send(jpeg, true) ? counters_.frames_sent : counters_.frames_dropped);
  }
}

void WebServer::send(const std::vector<PageMessage>& messages) {
  for (const PageMessage& m : messages) {
    const auto text = std::make_shared<const std::string>(json_text(m.message));
    for (const std::weak_ptr<WebSession>& weak : sessions_) {
      const std::shared_ptr<WebSession> s = weak.lock();
      if (s && s->key() == m.page) s->send(text, false);
    }
  }
}

void WebServer::push_update() {
  std::erase_if(sessions_, [](const std::weak_ptr<WebSession>& s) { return s.expired(); });
  if (!sessions_.empty() && update_in_preparation_) {
    ++counters_.updates_skipped;
  } else if (!sessions_.empty()) {
    // the snapshot here; the choice of entities and their JSON on the serialising thread, and
    // from that choice how much the next snapshot holds in full
    update_in_preparation_ = true;
    asio::post(serialiser_, [this, w = world(false), selected = update_detail().ids,
                             &plane = node_.plane()] {
      const std::vector<std::size_t> shown = entities_shown(*w, selected, kMaxEntitiesPerUpdate);
      const Json update = {{"type", "entities"},
                           {"unix_s", w->unix_s},
                           {"entities_total", w->places.size()},
                           {"entities", entities_json(*w, plane, shown)},
                           {"explosions", explosions_json(*w)}};
      auto text = std::make_shared<const std::string>(json_text(update));
      asio::post(io_, [this, text = std::move(text),
                       radius_m = detail_radius_m(*w, shown, kMaxEntitiesPerUpdate)] {
        update_in_preparation_ = false;
        detail_radius_m_ = radius_m;
        broadcast(text);
      });
    });
  }
  // 10 a second on average: the next one a period after the last one was due
  update_timer_.expires_at(
      std::max(update_timer_.expiry() + kUpdatePeriod, asio::steady_timer::clock_type::now()));
  update_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) push_update();
  });
}

void WebServer::offer_frame() {
  // a frame in each view some page asks for, up to kMaxViewsPerFrame (the views take turns
  // beyond that); the drawing thread skips the tick when still busy
  std::vector<PageView> distinct;
  for (const auto& [session, view] : protocol_.views()) {
    if (std::find(distinct.begin(), distinct.end(), view) == distinct.end())
      distinct.push_back(view);
  }
  if (!distinct.empty() && !render_->ready()) {
    render_->skip();  // still drawing: no snapshot taken for nothing
  } else if (!distinct.empty()) {
    // a fixed order (the map's is not), so that the turns go round every view
    const auto order = [](const PageView& a, const PageView& b) {
      return std::pair(static_cast<int>(a.view), a.tower_target_id) <
             std::pair(static_cast<int>(b.view), b.tower_target_id);
    };
    std::sort(distinct.begin(), distinct.end(), order);
    // the entities the updates show (about 300 at 100,000): the others would cost the frame loop
    // a whole snapshot for each frame, and the drawing thread, which shares its cores, 300 times
    // the aircraft
    const std::shared_ptr<const SeatSnapshot> seat_world = world(false);
    const render::WorldSnapshot& world = seat_world->scene;
    std::vector<render::CameraSpec> cameras;
    const std::size_t count = std::min(distinct.size(), kMaxViewsPerFrame);
    for (std::size_t k = 0; k < count; ++k) {
      const PageView& view = distinct[(view_turn_ + k) % distinct.size()];
      render::CameraSpec camera = world.camera;
      camera.view = view.view;
      camera.tower_target_id = view.tower_target_id;
      cameras.push_back(camera);
    }
    if (render_->offer(world, std::move(cameras)))
      view_turn_ = (view_turn_ + count) % distinct.size();
  }
  frame_timer_.expires_after(seconds(1.0 / options_.fps));
  frame_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) offer_frame();
  });
}

}  // namespace disnode::node
