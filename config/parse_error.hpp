#pragma once
// The one error type of the config library: bad input, reported with the file and line it came
// from. what() reads "FILE:LINE: message" ("FILE: message" when no line applies).

#include <filesystem>
#include <string>

#include "dynamics/error.hpp"

namespace disnode::config {

// A place in an input file; line is 1-based, 0 when the error concerns the file as a whole.
struct SourceLocation {
  std::filesystem::path file;
  int line = 0;
};

class ParseError : public InputError {
 public:
  // An error at `where`; `message` says what was expected there.
  ParseError(SourceLocation where, std::string message);

  // The file the bad input is in.
  const std::filesystem::path& file() const noexcept { return where_.file; }
  // The 1-based line of the bad input, 0 if none applies.
  int line() const noexcept { return where_.line; }
  // The message without the "FILE:LINE: " prefix.
  const std::string& message() const noexcept { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// "FILE:LINE" for messages that point at a second place ("first defined at a.dat:12").
std::string to_string(const SourceLocation& where);

}  // namespace disnode::config
