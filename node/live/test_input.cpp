#include "node/live/test_input.hpp"

#include <string>

#include "config/text.hpp"
#include "node/io/usage_error.hpp"

namespace disnode::node {
TestInput parse_test_input(std::string_view spec) {
  const auto fail = [&](const std::string& what) {
    return UsageError("--input " + std::string(spec) + ": " + what);
  };
  const std::vector<std::string_view> f = config::split_at(spec, ':');
  TestInput in;

  // shape and surface
  if (f[0] == "doublet") {
    in.shape = TestInput::Shape::doublet;
  } else if (f[0] == "pulse") {
    in.shape = TestInput::Shape::pulse;
  } else if (f[0] == "step") {
    in.shape = TestInput::Shape::step;
  } else {
    throw fail("expected doublet:, pulse: or step: first");
  }
  const std::size_t count = in.shape == TestInput::Shape::step ? 4 : 5;
  if (f.size() != count) {
    throw fail(in.shape == TestInput::Shape::step
                   ? "expected step:SURFACE:AMPLITUDE:START_S"
                   : "expected " + std::string(f[0]) + ":SURFACE:AMPLITUDE:START_S:WIDTH_S");
  }
  if (f[1] == "elevator") {
    in.surface = TestInput::Surface::elevator;
  } else if (f[1] == "aileron") {
    in.surface = TestInput::Surface::aileron;
  } else if (f[1] == "rudder") {
    in.surface = TestInput::Surface::rudder;
  } else if (f[1] == "throttle") {
    in.surface = TestInput::Surface::throttle;
  } else {
    throw fail("the surface '" + std::string(f[1]) +
               "' is none of elevator, aileron, rudder, throttle");
  }

  // amplitude, start and width
  const auto number = [&](std::string_view text, const char* name) {
    const std::optional<double> x = config::parse_number(text);
    if (!x) throw fail(std::string(name) + " '" + std::string(text) + "' is not a number");
    return *x;
  };
  in.amplitude = number(f[2], "AMPLITUDE");
  if (in.amplitude < -1 || in.amplitude > 1) throw fail("AMPLITUDE must lie in -1..1 (stick)");
  in.start_s = number(f[3], "START_S");
  if (in.start_s < 0) throw fail("START_S must be >= 0");
  if (count == 5) {
    in.width_s = number(f[4], "WIDTH_S");
    if (!(in.width_s > 0)) throw fail("WIDTH_S must be > 0");
  }
  return in;
}

dyn::Controls test_input_offset(const std::vector<TestInput>& inputs, double t_s) {
  dyn::Controls out;
  for (const TestInput& in : inputs) {
    // the shape's value now
    const double t = t_s - in.start_s;
    double value = 0;
    if (t >= 0) {
      switch (in.shape) {
        case TestInput::Shape::step:
          value = in.amplitude;
          break;
        case TestInput::Shape::pulse:
          value = t < in.width_s ? in.amplitude : 0;
          break;
        case TestInput::Shape::doublet:
          value = t < in.width_s ? in.amplitude : t < 2 * in.width_s ? -in.amplitude : 0;
          break;
      }
    }
    switch (in.surface) {
      case TestInput::Surface::elevator:
        out.elevator += value;
        break;
      case TestInput::Surface::aileron:
        out.aileron += value;
        break;
      case TestInput::Surface::rudder:
        out.rudder += value;
        break;
      case TestInput::Surface::throttle:
        out.throttle += value;
        break;
    }
  }
  return out;
}

}  // namespace disnode::node
