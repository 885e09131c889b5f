#include "cli/option_checks.hpp"

#include "node/fly.hpp"

namespace disnode::node {

CLI::Validator number_in(const config::Range& range, const std::string& unit) {
  const std::string what = range.describe() + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [range, what](std::string& text) -> std::string {
        const auto value = config::parse_number(text);
        if (value && range.contains(*value)) return {};
        return "expected " + what + ", got " + config::in_quotes(text);
      },
      what);
}

CLI::Validator duration_check() {
  return number_in(kDurationRangeS, "s");
}

}  // namespace disnode::node
