#pragma once
// Text from outside (a DIS marking is bytes, not UTF-8) for the JSON the node writes, which
// nlohmann-json builds.

#include <string>
#include <string_view>

namespace disnode::node {

// Bytes read as ISO 8859-1 (each byte its own code point), encoded as UTF-8 for a JSON string.
std::string utf8_from_latin1(std::string_view bytes);

// text as a JSON string literal, quotes included, every byte outside printable ASCII escaped as
// \u00XX.
std::string json_string(std::string_view text);

}  // namespace disnode::node
