#include "config/parse_error.hpp"

#include <utility>

namespace disnode::config {

std::string to_string(const SourceLocation& where) {
  std::string text = where.file.string();
  if (where.line > 0) {
    text += ':';
    text += std::to_string(where.line);
  }
  return text;
}

ParseError::ParseError(SourceLocation where, std::string message)
    : InputError(to_string(where) + ": " + message),
      where_(std::move(where)),
      message_(std::move(message)) {}

}  // namespace disnode::config
