#include "config/text.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace disnode::config {

namespace {

// what a file that is not a regular file is, for messages
std::string_view kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

InputFile open_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer returns at once instead of waiting for one
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw ParseError({path, 0}, std::string("cannot open the file: ") + std::strerror(errno));
  }
  struct stat status {};
  if (::fstat(fd, &status) != 0) {
    const int error = errno;
    ::close(fd);
    throw ParseError({path, 0}, std::string("cannot examine the file: ") + std::strerror(error));
  }
  if (!S_ISREG(status.st_mode)) {
    ::close(fd);
    throw ParseError({path, 0},
                     "expected a regular file, got " + std::string(kind_of(status.st_mode)));
  }
  if (static_cast<std::uintmax_t>(status.st_size) > max_bytes) {
    ::close(fd);
    throw ParseError({path, 0}, "expected a file of at most " + std::to_string(max_bytes) +
                                    " bytes, got " + std::to_string(status.st_size));
  }
  std::FILE* file = ::fdopen(fd, "rb");
  if (file == nullptr) {
    ::close(fd);
    throw ParseError({path, 0}, std::string("cannot open the file: ") + std::strerror(errno));
  }
  return InputFile(file);
}

std::string read_text_file(const std::filesystem::path& path) {
  const InputFile file = open_input_file(path, kMaxTextFileBytes);
  // read at most one byte past the limit, in case the file grew after it was examined
  std::string text;
  char buffer[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) {
    text.append(buffer, got);
    if (text.size() > kMaxTextFileBytes) {
      throw ParseError({path, 0}, "expected a file of at most " +
                                      std::to_string(kMaxTextFileBytes) + " bytes; it grew");
    }
  }
  if (std::ferror(file.get()) != 0) throw ParseError({path, 0}, "cannot read the file");
  return text;
}

std::string_view trim(std::string_view text) {
  constexpr std::string_view kBlank = " \t\r";
  const auto first = text.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(kBlank);
  return text.substr(first, last - first + 1);
}

std::optional<Line> LineReader::next() {
  while (!rest_.empty()) {
    // cut the next line off the rest
    const auto end = rest_.find('\n');
    const std::string_view raw = rest_.substr(0, end);
    rest_ = end == std::string_view::npos ? std::string_view{} : rest_.substr(end + 1);
    ++number_;

    // skip blank lines and comments
    const std::string_view text = trim(raw);
    if (text.empty() || text.front() == '#') continue;
    return Line{number_, text};
  }
  return std::nullopt;
}

std::vector<std::string_view> split_at(std::string_view text, char separator) {
  std::vector<std::string_view> pieces;
  while (true) {
    const auto at = text.find(separator);
    pieces.push_back(trim(text.substr(0, at)));
    if (at == std::string_view::npos) break;
    text.remove_prefix(at + 1);
  }
  return pieces;
}

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> tokens;
  constexpr std::string_view kBlank = " \t\r";
  std::size_t pos = 0;
  while (true) {
    pos = text.find_first_not_of(kBlank, pos);
    if (pos == std::string_view::npos) break;
    const auto end = text.find_first_of(kBlank, pos);
    tokens.push_back(text.substr(pos, end - pos));
    if (end == std::string_view::npos) break;
    pos = end;
  }
  return tokens;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string text;
  for (const std::string& item : items) {
    if (!text.empty()) text += separator;
    text += item;
  }
  return text;
}

std::string counted(std::uint64_t count, std::string_view one, std::string_view many) {
  return std::to_string(count) + " " + std::string(count == 1 ? one : many);
}

std::string format_number(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return ec == std::errc{} ? std::string(buffer, end) : std::string("?");
}

bool Range::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above_low = low_open ? value > low : value >= low;
  const bool below_high = high_open ? value < high : value <= high;
  return above_low && below_high;
}

std::string Range::describe() const {
  const bool bounded_low = std::isfinite(low);
  const bool bounded_high = std::isfinite(high);
  if (bounded_low && bounded_high) {
    return std::string("a number in ") + (low_open ? "(" : "[") + format_number(low) + ", " +
           format_number(high) + (high_open ? ")" : "]");
  }
  if (bounded_low) return std::string("a number ") + (low_open ? "> " : ">= ") + format_number(low);
  if (bounded_high) {
    return std::string("a number ") + (high_open ? "< " : "<= ") + format_number(high);
  }
  return "a number";
}

Range at_least(double low) {
  return Range{.low = low};
}
Range above(double low) {
  return Range{.low = low, .low_open = true};
}
Range within(double low, double high) {
  return Range{.low = low, .high = high};
}
Range strictly_within(double low, double high) {
  return Range{.low = low, .high = high, .low_open = true, .high_open = true};
}

std::optional<double> parse_number(std::string_view token) {
  // from_chars takes no leading '+'; accept one in front of a digit or a point
  if (token.size() > 1 && token.front() == '+' && token[1] != '-' && token[1] != '+') {
    token.remove_prefix(1);
  }
  double value = 0;
  const char* end = token.data() + token.size();
  const auto [next, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc{} || next != end || token.empty() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<long long> parse_integer(std::string_view token) {
  if (token.size() > 1 && token.front() == '+' && token[1] != '-' && token[1] != '+') {
    token.remove_prefix(1);
  }
  long long value = 0;
  const char* end = token.data() + token.size();
  const auto [next, ec] = std::from_chars(token.data(), end, value);
  if (ec != std::errc{} || next != end || token.empty()) return std::nullopt;
  return value;
}

std::optional<HostPort> split_host_port(std::string_view text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) return std::nullopt;
  const std::string_view port_text = text.substr(colon + 1);
  unsigned port = 0;
  const char* end = port_text.data() + port_text.size();
  const auto [next, ec] = std::from_chars(port_text.data(), end, port);
  if (ec != std::errc{} || next != end || port < 1 || port > 65535) return std::nullopt;
  return HostPort{text.substr(0, colon), static_cast<std::uint16_t>(port)};
}

std::string describe_integer(long long low, long long high) {
  if (high == std::numeric_limits<long long>::max()) {
    return "an integer >= " + std::to_string(low);
  }
  return "an integer in " + std::to_string(low) + ".." + std::to_string(high);
}

std::string printable(std::string_view text, std::size_t max_chars) {
  std::string result;
  for (std::size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte == '\\') {
      result += "\\\\";
    } else if (byte >= 0x20 && byte < 0x7F) {
      result += static_cast<char>(byte);
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      result += escaped;
    }
  }
  if (text.size() > max_chars) result += "... (" + std::to_string(text.size()) + " bytes)";
  return result;
}

std::string in_quotes(std::string_view text, char mark) {
  return mark + printable(text) + mark;
}

void fail_expected(const SourceLocation& where, std::string_view name, std::string_view what,
                   std::string_view got) {
  std::string message(name);
  message += ": expected ";
  message += what;
  message += ", got ";
  message += got;
  throw ParseError(where, std::move(message));
}

double expect_number(std::string_view token, const Range& range, const SourceLocation& where,
                     std::string_view name) {
  const auto value = parse_number(token);
  if (!value || !range.contains(*value))
    fail_expected(where, name, range.describe(), in_quotes(token));
  return *value;
}

long long expect_integer(std::string_view token, long long low, long long high,
                         const SourceLocation& where, std::string_view name) {
  const auto value = parse_integer(token);
  if (!value || *value < low || *value > high) {
    fail_expected(where, name, describe_integer(low, high), in_quotes(token));
  }
  return *value;
}

}  // namespace disnode::config
