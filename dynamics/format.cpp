#include "dynamics/format.hpp"

#include <cstdio>

namespace disnode {

std::string format_number(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

}  // namespace disnode
