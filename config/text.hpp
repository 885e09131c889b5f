#pragma once
// Pieces the text parsers share (aircraft data file, controls CSV, exercise TOML): reading a
// file, walking its meaningful lines, and turning tokens into checked numbers with one wording
// for every "expected ..., got ..." message.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "config/parse_error.hpp"

namespace disnode::config {

// How messages spell the dotted form of a DIS entity type.
inline constexpr std::string_view kEntityTypeForm =
    "kind.domain.country.category.subcategory.specific[.extra]";

// The largest text file the parsers read (aircraft, exercise and controls files), bytes.
inline constexpr std::uintmax_t kMaxTextFileBytes = 64u << 20;

// A file opened for reading, closed when the pointer goes.
struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using InputFile = std::unique_ptr<std::FILE, FileCloser>;

// Opens an input file that must be a regular file (symlinks followed) of at most max_bytes,
// without blocking on a FIFO or a device; a ParseError naming the file and what it is otherwise.
InputFile open_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

// Reads a whole input file (open_input_file with kMaxTextFileBytes); a ParseError naming the
// file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

// One line of input: its 1-based number and its text without surrounding whitespace.
struct Line {
  int number = 0;
  std::string_view text;
};

// Walks the lines of a text that hold something: blank lines and lines whose first visible
// character is '#' (comments) are skipped. LF and CRLF line ends both work.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : rest_(text) {}

  // The next meaningful line, or nullopt at the end of the text.
  std::optional<Line> next();
  // The number of the last line consumed (meaningful or not): where "ends early" points.
  int line_number() const { return number_; }

 private:
  std::string_view rest_;
  int number_ = 0;
};

// The text without leading and trailing spaces, tabs and carriage returns.
std::string_view trim(std::string_view text);

// The text split at runs of spaces and tabs; no empty tokens.
std::vector<std::string_view> split_whitespace(std::string_view text);

// The text split at each separator, each piece trimmed: split_at("a, b,", ',') is {"a", "b", ""}.
std::vector<std::string_view> split_at(std::string_view text, char separator);

// Whether two texts are equal but for the case of ASCII letters.
bool equals_ignoring_case(std::string_view a, std::string_view b);

// The items with the separator between them: join({"4", "10"}, ", ") is "4, 10".
std::string join(const std::vector<std::string>& items, std::string_view separator);

// A count and its noun, singular for one: counted(1, "entity", "entities") is "1 entity",
// counted(0, ...) "0 entities".
std::string counted(std::uint64_t count, std::string_view one, std::string_view many);

// The shortest text that reads back as the same double ("0.3048", "-3", "1e+20").
std::string format_number(double value);

// The values a number may take, and how a message words them.
struct Range {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = false;
  bool high_open = false;

  // Whether the value is finite and inside the range.
  bool contains(double value) const;
  // "a number", "a number >= 0", "a number > 0", "a number in [-1, 1]", "a number in (-90, 90)".
  std::string describe() const;
};

// Numbers >= low.
Range at_least(double low);
// Numbers > low.
Range above(double low);
// Numbers in [low, high].
Range within(double low, double high);
// Numbers in (low, high).
Range strictly_within(double low, double high);

// The whole token as a finite decimal number ("1e3", "-0.5", "+2"); nullopt for anything else,
// "nan" and "inf" included.
std::optional<double> parse_number(std::string_view token);

// The whole token as a decimal integer ("42", "-1"); nullopt for anything else ("1.0" too).
std::optional<long long> parse_integer(std::string_view token);

// An address as people write one, "HOST:PORT": the host as written and the port.
struct HostPort {
  std::string_view host;
  std::uint16_t port = 0;
};

// The text split at its last colon into a host of at least one character and a port of decimal
// digits in 1..65535 ("127.0.0.1:3000", "localhost:80"); nullopt for anything else (no colon,
// an empty host, port 0 or 65536, a sign, other characters). The host is not checked.
std::optional<HostPort> split_host_port(std::string_view text);

// "an integer in 1..65534", "an integer >= 0".
std::string describe_integer(long long low, long long high);

// The most characters of outside text (a token of a file, a DIS marking) a message shows.
inline constexpr std::size_t kMaxShownChars = 60;

// Outside text made safe for a message or a log line: printable ASCII as it is, a backslash as
// \\, every other byte (control characters, escape sequences, non-ASCII) as \xHH, and cut
// after max_chars characters of the original with "... (N bytes)" saying how long it was.
std::string printable(std::string_view text, std::size_t max_chars = kMaxShownChars);

// The text, made printable(), between two marks: in_quotes("x") is 'x', in_quotes("x", '"') is
// "x".
std::string in_quotes(std::string_view text, char mark = '\'');

// Throws the ParseError every parser uses for a bad value: "NAME: expected WHAT, got GOT".
[[noreturn]] void fail_expected(const SourceLocation& where, std::string_view name,
                                std::string_view what, std::string_view got);

// A token that must be a number in `range`; otherwise ParseError "NAME: expected RANGE, got
// 'TOKEN'" at `where`.
double expect_number(std::string_view token, const Range& range, const SourceLocation& where,
                     std::string_view name);

// A token that must be an integer in [low, high]; otherwise the same ParseError.
long long expect_integer(std::string_view token, long long low, long long high,
                         const SourceLocation& where, std::string_view name);

}  // namespace disnode::config
