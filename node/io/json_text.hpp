#pragma once
// JSON text for the files and streams the node writes, through nlohmann-json: always strict
// JSON (a NaN or an infinity becomes null, never a bare nan), one line, ASCII only.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace disnode::node {

// A JSON value whose objects keep their keys in the order they were set.
using Json = nlohmann::ordered_json;

// Bytes from outside as a JSON string value (a DIS marking is bytes, not UTF-8): byte b becomes
// the character U+00bb (ISO 8859-1), so that every byte survives, whatever it is.
Json json_bytes(std::string_view bytes);

// A value as strict JSON text on one line: control and non-ASCII characters as \uXXXX,
// non-finite numbers as null.
std::string json_text(const Json& value);

// The bytes as a JSON string literal, quotes included: json_text(json_bytes(text)).
std::string json_string(std::string_view text);

}  // namespace disnode::node
