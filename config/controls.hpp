#pragma once
// A piloted aircraft's stick, pedal and throttle schedule, read from a CSV file:
//
//   t,elevator,aileron,rudder,throttle[,fire]
//   5.0,0.2,,,
//
// t in seconds from the start of the run, strictly increasing, >= 0; stick and pedals -1..1,
// throttle 0..1. Each row holds until the next. An empty cell keeps that control where it was
// before the row (the previous row's value, or the aircraft's trim before any row set it); the
// word "trim" puts it back to its trim value. Before the first row the aircraft keeps its trim.
// Lines starting with '#' are comments. The optional sixth column, `fire`, holds "gun" or
// "missile" to fire once at that row's time, or nothing. docs/exercise-format.md has the full
// rules.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "config/weapons.hpp"
#include "dynamics/aircraft.hpp"

namespace disnode::config {

class ControlSchedule {
 public:
  // One row, with its empty cells already resolved: bit i of from_before set means control i
  // (elevator, aileron, rudder, throttle) comes from the controls before the schedule.
  struct Step {
    double t_s = 0;
    dyn::Controls controls;
    std::uint8_t from_before = 0;
    std::optional<Weapon> fire;  // fired once at t_s
  };

  explicit ControlSchedule(std::vector<Step> steps) : steps_(std::move(steps)) {}

  // The controls at time t: the last row at or before t, its empty cells filled from `before`
  // (the aircraft's trim); `before` itself ahead of the first row. O(1) amortised for
  // non-decreasing t, O(log n) after a step back; never allocates.
  dyn::Controls at(double t_s, const dyn::Controls& before);

  // Calls fire(Weapon) for each row after after_s, up to and including upto_s, that fires.
  template <typename Fire>
  void fires_between(double after_s, double upto_s, Fire&& fire) const {
    auto row = std::upper_bound(steps_.begin(), steps_.end(), after_s,
                                [](double t, const Step& s) { return t < s.t_s; });
    for (; row != steps_.end() && row->t_s <= upto_s; ++row) {
      if (row->fire) fire(*row->fire);
    }
  }

  // The rows, in time order.
  const std::vector<Step>& steps() const { return steps_; }

 private:
  std::vector<Step> steps_;
  std::size_t next_ = 0;  // index of the first row after the last t asked for
};

// Parses the text of a controls CSV; `path` names it in errors. Throws ParseError.
ControlSchedule parse_controls(std::string_view text, const std::filesystem::path& path);

// Reads and parses a controls CSV. Throws ParseError, also when it cannot be read.
ControlSchedule load_controls(const std::filesystem::path& path);

}  // namespace disnode::config
