#include "node/io/json_text.hpp"

namespace disnode::node {

Json json_bytes(std::string_view bytes) {
  std::string utf8;
  utf8.reserve(bytes.size() * 2);
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (b < 0x80) {
      utf8 += c;
    } else {
      // U+0080..U+00FF in two bytes
      utf8 += static_cast<char>(0xC0 | (b >> 6));
      utf8 += static_cast<char>(0x80 | (b & 0x3F));
    }
  }
  return utf8;
}

std::string json_text(const Json& value) {
  return value.dump(-1, ' ', /*ensure_ascii=*/true);
}

std::string json_string(std::string_view text) {
  return json_text(json_bytes(text));
}

}  // namespace disnode::node
