#include "node/web_server.hpp"

#include <spdlog/spdlog.h>
#include <turbojpeg.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <deque>

#include "config/text.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/orientation.hpp"
#include "dynamics/units.hpp"
#include "node/node.hpp"
#include "node/snapshot.hpp"
#include "node/usage_error.hpp"
#include "node/web_page/index.html.hpp"
#include "node/web_page/map.js.hpp"
#include "node/web_page/pilot.js.hpp"
#include "node/web_page/seat.js.hpp"
#include "node/web_page/style.css.hpp"
#include "render/error.hpp"

namespace disnode::node {

namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

constexpr auto kUpdatePeriod = std::chrono::milliseconds(100);  // entities to the pages, 10 Hz
constexpr auto kHttpTimeout = std::chrono::seconds(10);         // a request must come within
constexpr std::uint32_t kMaxRequestBytes = 8192;                // head and body together
constexpr int kJpegQuality = 80;
constexpr std::string_view kTokenCookie = "disnode_token";
constexpr int kSendBufferBytes = 256 * 1024;  // per WebSocket: about half a second of frames

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// the value of `name` in "a=1&b=2" (no percent-decoding: tokens are plain), or nothing
std::optional<std::string_view> field_value(std::string_view text, std::string_view name,
                                            char separator) {
  while (!text.empty()) {
    const std::size_t end = std::min(text.find(separator), text.size());
    std::string_view field = text.substr(0, end);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    if (field.size() > name.size() && field.substr(0, name.size()) == name &&
        field[name.size()] == '=') {
      return field.substr(name.size() + 1);
    }
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return std::nullopt;
}

std::string_view path_of(std::string_view target) {
  return target.substr(0, target.find('?'));
}

std::string_view query_of(std::string_view target) {
  const std::size_t q = target.find('?');
  return q == std::string_view::npos ? std::string_view{} : target.substr(q + 1);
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

Json id_json(const pdu::EntityId& id) {
  return {{"site", id.site}, {"application", id.application}, {"entity", id.entity}};
}

Json controls_json(const dyn::Controls& c) {
  return {{"elevator", c.elevator},
          {"aileron", c.aileron},
          {"rudder", c.rudder},
          {"throttle", c.throttle}};
}

// one entity's place and attitude as the JSON of /api/entities
void add_pose(Json& e, const dyn::TangentPlane& plane, const Eigen::Vector3d& ned_m,
              const Eigen::Quaterniond& body_to_ned) {
  const dyn::Geodetic g = dyn::ecef_to_geodetic(plane.ecef_from_ned(ned_m));
  const dyn::EulerAngles a = dyn::euler_from_dcm(body_to_ned.toRotationMatrix());
  e["position_ned_m"] = {ned_m.x(), ned_m.y(), ned_m.z()};
  e["latitude_deg"] = g.latitude_rad * kDegPerRad;
  e["longitude_deg"] = g.longitude_rad * kDegPerRad;
  e["height_m"] = g.altitude_m;
  e["heading_deg"] = a.psi_rad * kDegPerRad;
  e["pitch_deg"] = a.theta_rad * kDegPerRad;
  e["roll_deg"] = a.phi_rad * kDegPerRad;
}

// a number in [low, high] at key, or nothing (missing, not a number, out of range)
std::optional<double> number_in(const Json& object, const char* key, double low, double high) {
  const auto found = object.find(key);
  if (found == object.end() || !found->is_number()) return std::nullopt;
  const double v = found->get<double>();
  if (!(v >= low && v <= high)) return std::nullopt;
  return v;
}

}  // namespace

// One WebSocket client: reads its messages (throttled), writes updates and frames from a
// bounded queue (dropping, for a client that does not read).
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

  // queues a message; false (the caller counts it) when the client is that far behind
  bool send(std::shared_ptr<const std::string> message, bool binary) {
    if (!open_ || queue_.size() >= kMaxQueuedMessages) return false;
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
    wait_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(-tokens_ / kMaxInputsPerSecond)));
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
  bool open_ = false;
};

namespace {

// One HTTP connection: requests one after the other (keep-alive), or an upgrade to /ws.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(WebServer& server, tcp::socket socket)
      : server_(server), stream_(std::move(socket)), ticket_(server.ticket()) {}

  void read() {
    parser_.emplace();
    parser_->header_limit(kMaxRequestBytes);
    parser_->body_limit(kMaxRequestBytes);
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](const beast::error_code& ec, std::size_t) {
                       self->on_read(ec);
                     });
  }

 private:
  void on_read(const beast::error_code& ec) {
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
    if (!server_.authorized(target, request[http::field::authorization],
                            request[http::field::cookie])) {
      ++server_.count().unauthorized;
      respond(http::status::unauthorized, "text/plain", "a token is needed: ?token=TOKEN\n",
              request.keep_alive());
      return;
    }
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
    auto found = server_.get(path_of(target));
    if (!found) {
      ++server_.count().bad_requests;
      respond(http::status::not_found, "text/plain", "not found\n", request.keep_alive());
      return;
    }
    // a page opened with ?token=... keeps it in a cookie, for its modules and its WebSocket
    std::string cookie;
    if (server_.token() && field_value(query_of(target), "token", '&')) {
      cookie = std::string(kTokenCookie) + "=" + *server_.token() + "; HttpOnly; SameSite=Strict";
    }
    respond(http::status::ok, found->second, std::move(found->first), request.keep_alive(), cookie);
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
    stream_.expires_after(kHttpTimeout);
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
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void parse_web_address(const std::string& text, WebOptions& options) {
  const std::size_t colon = text.rfind(':');
  const std::string address = colon == std::string::npos ? "127.0.0.1" : text.substr(0, colon);
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  boost::system::error_code address_ec;
  asio::ip::make_address_v4(address, address_ec);
  if (ec != std::errc{} || end != port.data() + port.size() || value < 1 || value > 65535 ||
      address_ec) {
    throw UsageError("--web: expected [ADDRESS:]PORT, an IPv4 address and a port 1..65535, got " +
                     config::in_quotes(text));
  }
  options.address = address;
  options.port = static_cast<std::uint16_t>(value);
}

void check_web_access(const WebOptions& options) {
  // anyone on the network could fly the aircraft: beyond this machine, only with a token
  if (options.address != "127.0.0.1" && !options.token) {
    throw UsageError("--web " + options.address + ":" + std::to_string(options.port) +
                     ": serving beyond 127.0.0.1 needs --web-token TOKEN");
  }
  if (options.token && options.token->empty()) throw UsageError("--web-token: an empty token");
}

WebServer::WebServer(asio::io_context& io, Node& node, const WebOptions& options)
    : io_(io),
      node_(node),
      options_(options),
      acceptor_(io),
      update_timer_(io),
      frame_timer_(io),
      world_view_(options.view),
      ticket_(std::make_shared<const char>('\0')),
      pilots_(node.flight().fleet().size()) {
  check_web_access(options);
  check_view(options.view, node.flight());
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
  render_->finish();
}

std::uint16_t WebServer::port() const {
  return acceptor_.local_endpoint().port();
}

void WebServer::accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) {
      // the server's own ticket is one of the copies
      if (static_cast<std::size_t>(ticket_.use_count()) > kMaxWebConnections) {
        ++counters_.connections_refused;
      } else {
        std::make_shared<HttpSession>(*this, std::move(socket))->read();
      }
    }
    accept();
  });
}

bool WebServer::authorized(std::string_view target, std::string_view authorization,
                           std::string_view cookie) const {
  if (!options_.token) return true;
  const std::string_view token = *options_.token;
  if (field_value(query_of(target), "token", '&') == token) return true;
  if (authorization == "Bearer " + *options_.token) return true;
  return field_value(cookie, kTokenCookie, ';') == token;
}

std::optional<std::pair<std::string, std::string_view>> WebServer::get(std::string_view path) {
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
  for (const File& f : kFiles) {
    if (f.path == path) return std::pair{std::string(f.text), f.type};
  }
  if (path == "/api/entities")
    return std::pair{json_text(entities(unix_now_s())), "application/json"};
  if (path == "/api/summary") {
    Json summary = node_.summary(unix_now_s());
    const WebCounters& c = counters_;
    summary["web"] = {{"http_requests", c.http_requests},
                      {"unauthorized", c.unauthorized},
                      {"bad_requests", c.bad_requests},
                      {"connections_refused", c.connections_refused},
                      {"websockets", c.websockets},
                      {"inputs", c.inputs},
                      {"inputs_bad", c.inputs_bad},
                      {"inputs_throttled", c.inputs_throttled},
                      {"frames_sent", c.frames_sent},
                      {"frames_dropped", c.frames_dropped},
                      {"updates_sent", c.updates_sent},
                      {"updates_dropped", c.updates_dropped},
                      {"frames_render_skipped", render_->frames_skipped()}};
    return std::pair{json_text(summary), "application/json"};
  }
  return std::nullopt;
}

Json WebServer::entities(double unix_s) const {
  Json list = Json::array();
  const LocalFlight& flight = node_.flight();
  const dis::Announcer& announcer = node_.announcer();
  const dyn::TangentPlane& plane = node_.plane();
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    const dyn::Snapshot s = flight.fleet().snapshot(i);
    const pdu::EntityState& pdu = announcer.pdu(i);
    const bool piloted = flight.setup(i).initial.status == dyn::FlightStatus::piloted;
    Json e = {{"id", id_json(pdu.entity_id)},
              {"marking", json_bytes(pdu.marking.text())},
              {"entity_type", pdu::to_string(pdu.entity_type)},
              {"force", pdu.force_id},
              {"local", true},
              {"piloted", piloted}};
    add_pose(e, plane, s.position_ned_m,
             Eigen::Quaterniond(s.attitude[0], s.attitude[1], s.attitude[2], s.attitude[3]));
    e["speed_mps"] = s.velocity_body_mps.norm();
    e["dr_algorithm"] = dyn::to_string(static_cast<dyn::DrAlgorithm>(pdu.dead_reckoning.algorithm));
    e["pdus"] = announcer.sent(i);
    e["seconds_since_heard"] = 0.0;
    if (piloted) {
      e["controls"] = controls_json(flight.fleet().controls(i));
      e["trim"] = controls_json(flight.trim_controls(i));
      e["live"] = pilots_[i].has_value();
    }
    list.push_back(std::move(e));
  }
  for (const dis::RemoteEntity& r : node_.entities().entities()) {
    Json e = {{"id", id_json(r.id)},
              {"marking", json_bytes(r.marking.text())},
              {"entity_type", pdu::to_string(r.entity_type)},
              {"force", r.force_id},
              {"local", false},
              {"piloted", false}};
    add_pose(e, plane, plane.ned_from_ecef(r.track.location_world_m()),
             plane.ned_attitude_from_ecef(r.track.orientation()));
    e["speed_mps"] = r.report.velocity_mps.norm();
    e["dr_algorithm"] = dyn::to_string(r.report.algorithm);
    e["pdus"] = r.pdus;
    e["seconds_since_heard"] = unix_s - r.last_heard_unix_s;
    list.push_back(std::move(e));
  }
  return list;
}

bool WebServer::take_message(std::uintptr_t session, std::string_view text) {
  const Json message = Json::parse(text, nullptr, false);
  if (!message.is_object()) return false;

  // {"view": "chase"}: the frames from now on
  if (const auto view = message.find("view"); view != message.end()) {
    if (!view->is_string()) return false;
    const std::optional<render::View> v = render::parse_view(view->get<std::string>());
    if (!v) return false;
    try {
      check_view(*v, node_.flight());
    } catch (const InputError&) {
      return false;  // a cockpit with nobody in it
    }
    views_[session].view = *v;
    send_view(session);
    return true;
  }

  // {"select": {"site": s, "application": a, "entity": e}} or {"select": null}: the tower follows
  if (const auto select = message.find("select"); select != message.end()) {
    if (select->is_null()) {
      views_[session].tower_target_id.reset();
      return true;
    }
    const auto site = number_in(*select, "site", 0, 65535);
    const auto application = number_in(*select, "application", 0, 65535);
    const auto entity = number_in(*select, "entity", 0, 65535);
    if (!site || !application || !entity) return false;
    const pdu::EntityId id{.site = static_cast<std::uint16_t>(*site),
                           .application = static_cast<std::uint16_t>(*application),
                           .entity = static_cast<std::uint16_t>(*entity)};
    // the snapshot's ids: a local aircraft's number, a remote entity's key (WorldView::update)
    std::uint64_t snapshot_id = pdu::entity_key(id);
    for (std::size_t i = 0; i < node_.announcer().size(); ++i) {
      if (pdu::entity_key(node_.announcer().pdu(i).entity_id) == snapshot_id) {
        snapshot_id = static_cast<std::uint64_t>(node_.flight().setup(i).initial.id);
      }
    }
    views_[session].tower_target_id = snapshot_id;
    return true;
  }

  // {"stick": {"elevator": e, "aileron": a, "rudder": r}, "throttle": t, "aircraft": id}
  const auto stick = message.find("stick");
  if (stick == message.end() || !stick->is_object()) return false;
  const auto elevator = number_in(*stick, "elevator", -1, 1);
  const auto aileron = number_in(*stick, "aileron", -1, 1);
  const auto rudder = number_in(*stick, "rudder", -1, 1);
  if (!elevator || !aileron || !rudder) return false;
  std::optional<double> throttle;
  if (message.contains("throttle")) {
    throttle = number_in(message, "throttle", 0, 1);
    if (!throttle) return false;
  }

  // the aircraft: by entity number, or the one piloted aircraft
  LocalFlight& flight = node_.flight();
  std::optional<std::size_t> aircraft;
  std::size_t piloted = 0;
  for (std::size_t i = 0; i < flight.fleet().size(); ++i) {
    if (flight.setup(i).initial.status != dyn::FlightStatus::piloted) continue;
    ++piloted;
    if (!message.contains("aircraft") ||
        (message["aircraft"].is_number_integer() &&
         message["aircraft"].get<std::int64_t>() == node_.announcer().pdu(i).entity_id.entity)) {
      aircraft = i;
    }
  }
  if (!aircraft || (!message.contains("aircraft") && piloted != 1)) return false;

  const dyn::Controls now = flight.fleet().controls(*aircraft);
  flight.set_live_controls(*aircraft, dyn::Controls{.elevator = *elevator,
                                                    .aileron = *aileron,
                                                    .rudder = *rudder,
                                                    .throttle = throttle.value_or(now.throttle)});
  if (!pilots_[*aircraft]) spdlog::info("web seat: aircraft {} flown from a page", *aircraft);
  pilots_[*aircraft] = session;
  ++counters_.inputs;
  return true;
}

void WebServer::release(std::uintptr_t session) {
  views_.erase(session);
  for (std::size_t i = 0; i < pilots_.size(); ++i) {
    if (pilots_[i] != session) continue;
    pilots_[i].reset();
    node_.flight().set_live_controls(i, std::nullopt);
    spdlog::info("web seat: aircraft {} back on its schedule", i);
  }
}

void WebServer::add_session(const std::shared_ptr<WebSession>& session) {
  std::erase_if(sessions_, [](const std::weak_ptr<WebSession>& s) { return s.expired(); });
  sessions_.push_back(session);
  views_[session->key()] = {.view = options_.view, .tower_target_id = std::nullopt};
  send_view(session->key());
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
    const auto asked = views_.find(s->key());
    if (asked == views_.end() || asked->second != view) continue;
    ++(s->send(jpeg, true) ? counters_.frames_sent : counters_.frames_dropped);
  }
}

void WebServer::send_view(std::uintptr_t session) {
  // {"type": "view", "view": "map"}: the view of the frames this page gets from now on
  const auto view = views_.find(session);
  if (view == views_.end()) return;
  const auto message = std::make_shared<const std::string>(
      json_text({{"type", "view"}, {"view", render::view_name(view->second.view)}}));
  for (const std::weak_ptr<WebSession>& weak : sessions_) {
    const std::shared_ptr<WebSession> s = weak.lock();
    if (s && s->key() == session) s->send(message, false);
  }
}

void WebServer::push_update() {
  std::erase_if(sessions_, [](const std::weak_ptr<WebSession>& s) { return s.expired(); });
  if (!sessions_.empty()) {
    const double now = unix_now_s();
    const Json update = {{"type", "entities"}, {"unix_s", now}, {"entities", entities(now)}};
    broadcast(std::make_shared<const std::string>(json_text(update)));
  }
  update_timer_.expires_after(kUpdatePeriod);
  update_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) push_update();
  });
}

void WebServer::offer_frame() {
  // a frame in each view some page asks for, up to kMaxViewsPerFrame (the views take turns
  // beyond that); the drawing thread skips the tick when still busy
  std::vector<PageView> distinct;
  for (const auto& [session, view] : views_) {
    if (std::find(distinct.begin(), distinct.end(), view) == distinct.end())
      distinct.push_back(view);
  }
  if (!distinct.empty()) {
    // a fixed order (the map's is not), so that the turns go round every view
    const auto order = [](const PageView& a, const PageView& b) {
      return std::pair(static_cast<int>(a.view), a.tower_target_id) <
             std::pair(static_cast<int>(b.view), b.tower_target_id);
    };
    std::sort(distinct.begin(), distinct.end(), order);
    const render::WorldSnapshot& world = world_view_.update(
        node_.flight().fleet().time_s(), node_.flight(), &node_.entities(), node_.plane());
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
  frame_timer_.expires_after(std::chrono::duration_cast<asio::steady_timer::duration>(
      std::chrono::duration<double>(1.0 / options_.fps)));
  frame_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec) offer_frame();
  });
}

}  // namespace disnode::node
