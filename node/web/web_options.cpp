#include "node/web/web_options.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>

#include "config/text.hpp"
#include "node/io/usage_error.hpp"
#include "node/net/address.hpp"

namespace disnode::node {

namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// the same bytes, in a time that does not depend on where they first differ
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ |= static_cast<unsigned char>(a[i] ^ b[i]);
  return differ == 0;
}

}  // namespace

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

std::optional<std::string> percent_decoded(std::string_view text) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] == '+') {
      out += ' ';
    } else if (text[k] != '%') {
      out += text[k];
    } else if (k + 2 < text.size() && hex(text[k + 1]) >= 0 && hex(text[k + 2]) >= 0) {
      out += static_cast<char>(16 * hex(text[k + 1]) + hex(text[k + 2]));
      k += 2;
    } else {
      return std::nullopt;
    }
  }
  return out;
}

std::string_view path_of(std::string_view target) {
  return target.substr(0, target.find('?'));
}

std::string_view query_of(std::string_view target) {
  const std::size_t q = target.find('?');
  return q == std::string_view::npos ? std::string_view{} : target.substr(q + 1);
}

void parse_web_address(const std::string& text, WebOptions& options) {
  // a port alone is on loopback
  const std::optional<boost::asio::ip::udp::endpoint> endpoint =
      parse_ipv4_endpoint(text.find(':') == std::string::npos ? "127.0.0.1:" + text : text);
  if (!endpoint) {
    throw UsageError("--web: expected [ADDRESS:]PORT, an IPv4 address and a port 1..65535, got " +
                     config::in_quotes(text));
  }
  options.address = endpoint->address().to_string();
  options.port = endpoint->port();
}

void check_web_access(const WebOptions& options) {
  // anyone on the network could fly the aircraft: beyond this machine, only with a token
  if (options.address != "127.0.0.1" && !options.token) {
    throw UsageError("--web " + options.address + ":" + std::to_string(options.port) +
                     ": serving beyond 127.0.0.1 needs --web-token TOKEN");
  }
  if (options.token && options.token->empty()) throw UsageError("--web-token: an empty token");
}

std::optional<std::string> web_token_from(const std::optional<std::string>& token,
                                          const std::optional<std::filesystem::path>& token_file,
                                          const char* environment) {
  if (token && token_file) throw UsageError("--web-token and --web-token-file: give one of them");
  if (token) return token;
  if (token_file) {
    const std::string name = "--web-token-file " + config::in_quotes(token_file->string());
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*token_file, ec)) {
      throw UsageError(name + ": expected a regular file holding the token");
    }
    const std::uintmax_t size = std::filesystem::file_size(*token_file, ec);
    if (ec || size > kMaxTokenFileBytes) {
      throw UsageError(name + ": expected at most " + std::to_string(kMaxTokenFileBytes) +
                       " bytes");
    }
    std::ifstream in(*token_file, std::ios::binary);
    std::string line;
    std::getline(in, line);
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!in && !in.eof()) throw UsageError(name + ": cannot read it");
    if (line.empty()) throw UsageError(name + ": expected the token on its first line");
    return line;
  }
  if (environment != nullptr) {
    if (*environment == '\0') throw UsageError("DISNODE_WEB_TOKEN: an empty token");
    return std::string(environment);
  }
  return std::nullopt;
}

bool bearer_carries(std::string_view authorization, std::string_view token) {
  constexpr std::string_view kScheme = "bearer";
  if (authorization.size() <= kScheme.size() ||
      !equal_ignoring_case(authorization.substr(0, kScheme.size()), kScheme) ||
      authorization[kScheme.size()] != ' ') {
    return false;
  }
  std::string_view given = authorization.substr(kScheme.size());
  while (!given.empty() && given.front() == ' ') given.remove_prefix(1);
  while (!given.empty() && given.back() == ' ') given.remove_suffix(1);
  return same_secret(given, token);
}

bool host_accepted(std::string_view host, std::string_view local_address, std::uint16_t port,
                   const std::vector<std::string>& names) {
  // "name" or "name:port", the port this server's
  std::string_view name = host;
  if (const std::size_t colon = host.rfind(':'); colon != std::string_view::npos) {
    name = host.substr(0, colon);
    if (host.substr(colon + 1) != std::to_string(port)) return false;
  }
  if (name.empty()) return false;
  if (equal_ignoring_case(name, local_address) || equal_ignoring_case(name, "localhost")) {
    return true;
  }
  return std::any_of(names.begin(), names.end(),
                     [&](const std::string& n) { return equal_ignoring_case(name, n); });
}

bool origin_accepted(std::string_view origin, bool given, std::string_view local_address,
                     std::uint16_t port, const std::vector<std::string>& names,
                     const std::vector<std::string>& origins) {
  if (!given) return true;
  if (std::find(origins.begin(), origins.end(), origin) != origins.end()) return true;
  constexpr std::string_view kHttp = "http://";
  if (origin.size() <= kHttp.size() || !equal_ignoring_case(origin.substr(0, kHttp.size()), kHttp))
    return false;
  const std::string_view host = origin.substr(kHttp.size());
  return host.find('/') == std::string_view::npos &&
         host_accepted(host, local_address, port, names);
}

bool token_carried(const std::optional<std::string>& token_text, std::string_view target,
                   std::string_view authorization, std::string_view cookie) {
  if (!token_text) return true;
  const std::string_view token = *token_text;
  const auto in_query = field_value(query_of(target), "token", '&');
  if (in_query && same_secret(*in_query, token)) return true;
  if (bearer_carries(authorization, token)) return true;
  const auto in_cookie = field_value(cookie, kTokenCookie, ';');
  return in_cookie && same_secret(*in_cookie, token);
}

}  // namespace disnode::node
