#pragma once
// Built-in test inputs for `disnode fly --input SPEC`, added to every piloted aircraft's
// controls (its trim, or its schedule's): SPEC is
//
//   doublet:SURFACE:AMPLITUDE:START_S:WIDTH_S   +AMPLITUDE for WIDTH_S, then -AMPLITUDE as long
//   pulse:SURFACE:AMPLITUDE:START_S:WIDTH_S     +AMPLITUDE for WIDTH_S
//   step:SURFACE:AMPLITUDE:START_S              +AMPLITUDE from START_S on
//
// with SURFACE elevator, aileron, rudder or throttle and AMPLITUDE in stick units (-1..1; for
// the throttle a fraction of full throttle). Inputs of one surface add up.

#include <string_view>
#include <vector>

#include "dynamics/aircraft.hpp"

namespace disnode::node {

struct TestInput {
  enum class Shape { doublet, pulse, step };
  enum class Surface { elevator, aileron, rudder, throttle };
  Shape shape = Shape::step;
  Surface surface = Surface::elevator;
  double amplitude = 0, start_s = 0, width_s = 0;
};

// Parses one SPEC. Throws UsageError naming --input, the spec and what was expected.
TestInput parse_test_input(std::string_view spec);

// What the inputs add to the controls at time t_s.
dyn::Controls test_input_offset(const std::vector<TestInput>& inputs, double t_s);

}  // namespace disnode::node
