#pragma once
// The web seat's settings (`disnode run --web` and its options) and who may use the seat: the
// address, the token, the Host and Origin headers accepted. Apart from the server so that the
// command line needs no Boost.Asio. docs/web.md describes each rule.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "render/snapshot.hpp"

namespace disnode::node {

struct WebOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;
  std::optional<std::string> token;  // --web-token: every request and WebSocket must carry it
  std::vector<std::string> hosts;    // --web-host: Host names accepted beside the bound address
  std::vector<std::string> origins;  // --web-origin: origins accepted beside the seat's own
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

// The token of --web-token, else of --web-token-file (its first line), else of the environment
// variable DISNODE_WEB_TOKEN (`environment`, null when unset), else none. Throws UsageError
// naming the option for both options at once, an empty token, or a file that is not a regular
// file of at most kMaxTokenFileBytes.
std::optional<std::string> web_token_from(const std::optional<std::string>& token,
                                          const std::optional<std::filesystem::path>& token_file,
                                          const char* environment);

// Largest --web-token-file, bytes.
inline constexpr std::uintmax_t kMaxTokenFileBytes = 4096;

// Whether an Authorization header carries the token: "Bearer TOKEN", the scheme in any case.
bool bearer_carries(std::string_view authorization, std::string_view token);

// Whether a Host header names this server: `local_address` (the address the client connected
// to), "localhost", or one of `names`, each with this server's `port` or none.
bool host_accepted(std::string_view host, std::string_view local_address, std::uint16_t port,
                   const std::vector<std::string>& names);

// Whether an Origin header may use the seat: none given (not a browser, or a same-origin
// navigation), "http://" and a Host that host_accepted takes, or one of `origins` exactly. "null"
// (a sandboxed or file page) is refused.
bool origin_accepted(std::string_view origin, bool given, std::string_view local_address,
                     std::uint16_t port, const std::vector<std::string>& names,
                     const std::vector<std::string>& origins);

// Whether a request carries the token (true when there is none): in its target's query
// (?token=), its Authorization header or its cookie kTokenCookie.
bool token_carried(const std::optional<std::string>& token, std::string_view target,
                   std::string_view authorization, std::string_view cookie);

// The cookie that keeps the token for a page opened with ?token=.
inline constexpr std::string_view kTokenCookie = "disnode_token";

// The value of `name` in "a=1&b=2" (fields split by `separator`; no percent-decoding: tokens are
// plain), or nothing.
std::optional<std::string_view> field_value(std::string_view text, std::string_view name,
                                            char separator);

// A query's value as it was before the browser encoded it: "%XX" the byte of hex XX, '+' a space;
// nothing when a '%' is not followed by two hex digits.
std::optional<std::string> percent_decoded(std::string_view text);

// A request target's path (before '?') and query (after it, empty when none).
std::string_view path_of(std::string_view target);
std::string_view query_of(std::string_view target);

}  // namespace disnode::node
