#pragma once
// The checks of the command line's numeric options: each a finite number inside a stated range
// (CLI11's own Range and PositiveNumber let NaN through and have no upper bound).

#include <CLI/CLI.hpp>
#include <string>

#include "config/text.hpp"

namespace disnode::node {

// The longest trail behind an aircraft, s.
inline constexpr double kMaxTrailS = 3600;

// A check that the option's text is a finite number in `range`; the message reads "expected a
// number in (0, 1e+07] s, got 'nan'".
CLI::Validator number_in(const config::Range& range, const std::string& unit);

// The check of every --duration: a number in (0, kMaxDurationS] s.
CLI::Validator duration_check();

}  // namespace disnode::node
