// libFuzzer target for the controls CSV parser (scripts/fuzz builds and runs it under
// ASan+UBSan): any text is either refused with a ParseError at a line of it, or gives a schedule
// of strictly increasing finite times >= 0 and controls in range, which at() reads back.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "config/controls.hpp"
#include "tests/fuzz/parser_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace disnode;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    config::ControlSchedule schedule = config::parse_controls(text, "fuzz.csv");
    const auto& steps = schedule.steps();
    fuzz::check(!steps.empty());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const config::ControlSchedule::Step& s = steps[i];
      fuzz::check(fuzz::finite(s.t_s) && s.t_s >= 0);
      if (i > 0) fuzz::check(s.t_s > steps[i - 1].t_s);
      fuzz::check(s.controls.elevator >= -1 && s.controls.elevator <= 1);
      fuzz::check(s.controls.aileron >= -1 && s.controls.aileron <= 1);
      fuzz::check(s.controls.rudder >= -1 && s.controls.rudder <= 1);
      fuzz::check(s.controls.throttle >= 0 && s.controls.throttle <= 1);
      // at a row's time the schedule gives that row (its empty cells from `before`)
      const dyn::Controls before{0.5, -0.5, 0.25, 0.75};
      const dyn::Controls at = schedule.at(s.t_s, before);
      fuzz::check(s.from_before & 1 ? at.elevator == before.elevator
                                    : at.elevator == s.controls.elevator);
      fuzz::check(s.from_before & 8 ? at.throttle == before.throttle
                                    : at.throttle == s.controls.throttle);
    }
  } catch (const config::ParseError& error) {
    fuzz::check_error(error, "fuzz.csv", text);
  }
  return 0;
}
