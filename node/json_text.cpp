#include "node/json_text.hpp"

#include <nlohmann/json.hpp>

namespace disnode::node {

std::string utf8_from_latin1(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x80) {
      out += c;
    } else {
      out += static_cast<char>(0xC0 | (u >> 6));
      out += static_cast<char>(0x80 | (u & 0x3F));
    }
  }
  return out;
}

std::string json_string(std::string_view text) {
  return nlohmann::json(utf8_from_latin1(text)).dump(-1, ' ', true);
}

}  // namespace disnode::node
