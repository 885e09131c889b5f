#include "config/controls.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "config/text.hpp"

namespace disnode::config {
namespace {

constexpr std::array<std::string_view, 5> kColumns = {"t", "elevator", "aileron", "rudder",
                                                      "throttle"};
constexpr std::string_view kFireColumn = "fire";  // optional, last
constexpr std::uint8_t kAllFromBefore = 0b1111;
constexpr std::string_view kTrim = "trim";

// the control a column sets (Controls or const Controls)
template <typename C>
auto& control(C& controls, std::size_t column) {
  switch (column) {
    case 1:
      return controls.elevator;
    case 2:
      return controls.aileron;
    case 3:
      return controls.rudder;
    default:
      return controls.throttle;
  }
}

}  // namespace

ControlSchedule parse_controls(std::string_view text, const std::filesystem::path& path) {
  LineReader lines(text);

  // the header names the columns in this order, `fire` after them or not at all
  const auto header = lines.next();
  const std::string expected_header = join({kColumns.begin(), kColumns.end()}, ",");
  if (!header) throw ParseError({path, 0}, "expected the header line " + expected_header);
  auto names = split_at(header->text, ',');
  const bool has_fire = names.size() == kColumns.size() + 1 && names.back() == kFireColumn;
  if (has_fire) names.pop_back();
  if (!std::equal(names.begin(), names.end(), kColumns.begin(), kColumns.end())) {
    fail_expected({path, header->number}, "header",
                  expected_header + " (and ," + std::string(kFireColumn) + " or not)",
                  in_quotes(header->text));
  }
  const std::size_t columns = kColumns.size() + (has_fire ? 1 : 0);

  // rows: a time, then four cells that may be empty
  std::vector<ControlSchedule::Step> steps;
  ControlSchedule::Step step;
  step.from_before = kAllFromBefore;
  while (const auto line = lines.next()) {
    const SourceLocation where{path, line->number};
    const auto cells = split_at(line->text, ',');
    if (cells.size() != columns) {
      fail_expected(where, "row", std::to_string(columns) + " comma-separated cells",
                    std::to_string(cells.size()));
    }

    // time, strictly increasing
    const double t_s = expect_number(cells[0], at_least(0), where, "t");
    if (!steps.empty() && t_s <= steps.back().t_s) {
      fail_expected(where, "t",
                    "a time > " + format_number(steps.back().t_s) + " (times strictly increase)",
                    in_quotes(cells[0]));
    }
    step.t_s = t_s;

    // controls: an empty cell keeps what held before this row, "trim" goes back to the value
    // before the schedule
    for (std::size_t column = 1; column < kColumns.size(); ++column) {
      const std::uint8_t bit = static_cast<std::uint8_t>(1u << (column - 1));
      if (cells[column].empty()) continue;
      if (cells[column] == kTrim) {
        step.from_before |= bit;
        continue;
      }
      const Range range = column == 4 ? within(0, 1) : within(-1, 1);
      const std::string what = range.describe() + " or \"trim\"";
      const auto value = parse_number(cells[column]);
      if (!value || !range.contains(*value)) {
        fail_expected(where, kColumns[column], what, in_quotes(cells[column]));
      }
      control(step.controls, column) = *value;
      step.from_before &= static_cast<std::uint8_t>(~bit);
    }

    // a weapon fired once, or nothing
    step.fire.reset();
    if (has_fire && !cells.back().empty()) {
      step.fire = parse_weapon(cells.back());
      if (!step.fire)
        fail_expected(where, kFireColumn, "gun, missile or nothing", in_quotes(cells.back()));
    }
    steps.push_back(step);
  }
  if (steps.empty()) {
    throw ParseError({path, lines.line_number()}, "expected at least one row after the header");
  }
  return ControlSchedule(std::move(steps));
}

ControlSchedule load_controls(const std::filesystem::path& path) {
  return parse_controls(read_text_file(path), path);
}

dyn::Controls ControlSchedule::at(double t_s, const dyn::Controls& before) {
  // move the cursor: back by bisection, forward a row at a time
  if (next_ > 0 && t_s < steps_[next_ - 1].t_s) {
    const auto later = std::upper_bound(steps_.begin(), steps_.end(), t_s,
                                        [](double t, const Step& s) { return t < s.t_s; });
    next_ = static_cast<std::size_t>(later - steps_.begin());
  }
  while (next_ < steps_.size() && steps_[next_].t_s <= t_s) ++next_;
  if (next_ == 0) return before;

  // the row in force, its empty cells from before
  const Step& step = steps_[next_ - 1];
  dyn::Controls controls = step.controls;
  for (std::size_t column = 1; column < kColumns.size(); ++column) {
    if (step.from_before & (1u << (column - 1))) {
      control(controls, column) = control(before, column);
    }
  }
  return controls;
}

}  // namespace disnode::config
