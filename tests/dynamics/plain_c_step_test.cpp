// The plain C transcription that BM_PlainCStep measures (tests/bench/dynamics/plain_c_step.hpp)
// computes the state the library computes: the same trimmed A-4s, a little aileron and rudder,
// flown for 5 s by Fleet (a lone aircraft by heun_step, a batch by the lanes) and by the
// transcription agree to a few parts in 10^10, where the manoeuvre itself moves every number.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dynamics/fleet.hpp"
#include "tests/bench/dynamics/plain_c_step.hpp"
#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

// the state of a plain aircraft in the order of its fields
std::vector<double> plain_numbers(const plain_c::Aircraft& a) {
  return {a.u, a.v, a.w, a.p, a.q, a.r, a.north, a.east, a.down, a.rpm, a.q0, a.q1, a.q2, a.q3};
}

// the same of a library state
std::vector<double> library_numbers(const State& s) {
  return {s.velocity_body_mps[0], s.velocity_body_mps[1],
          s.velocity_body_mps[2], s.body_rates_rps[0],
          s.body_rates_rps[1],    s.body_rates_rps[2],
          s.position_ned_m[0],    s.position_ned_m[1],
          s.position_ned_m[2],    s.rpm,
          s.attitude[0],          s.attitude[1],
          s.attitude[2],          s.attitude[3]};
}

// flies count A-4s for 5 s in frames of frame_s both ways and compares every number, each to a
// tolerance of its own scale (m/s, rad/s, m, rpm, quaternion)
void expect_same_flight(int count, double timestep_factor, double frame_s) {
  AircraftSpec spec = test::a4_spec();
  spec.timestep_factor = timestep_factor;
  Fleet fleet;
  for (int k = 0; k < count; ++k) {
    InitialState init = test::a4_cruise();
    init.id = k;
    init.velocity_body_mps = {120.0 + 2.0 * k, 0, 0};
    init.position_ned_m = {10.0 * k, 0, -1000.0 - k};
    init.heading_rad = 0.1 * k;
    const std::size_t i = fleet.add(spec, init);
    Controls c = fleet.controls(i);
    c.aileron = 0.05;
    c.rudder = -0.02;
    c.elevator += 0.01 * (k % 3);
    fleet.set_controls(i, c);
  }
  const plain_c::Airframe airframe = plain_c::plain_airframe(spec);
  std::vector<plain_c::Aircraft> plain;
  for (int k = 0; k < count; ++k) {
    plain.push_back(plain_c::plain_aircraft(spec, fleet.state(k), fleet.controls(k)));
  }
  const std::vector<double> start = library_numbers(fleet.state(0));

  const int frames = static_cast<int>(std::lround(5 / frame_s));
  for (int f = 0; f < frames; ++f) {
    fleet.advance(frame_s);
    plain_c::plain_frame(airframe, plain.data(), count, frame_s);
  }

  // scales: 150 m/s, 1 rad/s, 1000 m, 10,000 rpm, 1
  const double scale[14] = {150, 150, 150, 1, 1, 1, 1000, 1000, 1000, 1e4, 1, 1, 1, 1};
  const double tolerance = 1e-10;
  for (int k = 0; k < count; ++k) {
    const std::vector<double> ours = plain_numbers(plain[k]);
    const std::vector<double> theirs = library_numbers(fleet.state(k));
    for (std::size_t j = 0; j < ours.size(); ++j) {
      EXPECT_NEAR(ours[j], theirs[j], tolerance * scale[j]) << "aircraft " << k << " number " << j;
    }
  }

  // the manoeuvre moved the body rates and the attitude far beyond the tolerance
  const std::vector<double> end = library_numbers(fleet.state(0));
  for (const int j : {3, 5, 11, 13}) EXPECT_GT(std::abs(end[j] - start[j]), 1e-4) << j;
}

TEST(PlainCStep, FliesAsTheLoneAircraftStep) {
  expect_same_flight(1, 0, 1.0 / 180);
}

TEST(PlainCStep, FliesAsTheFleetStep) {
  expect_same_flight(9, 0, 1.0 / 180);  // a batch of 8 in lanes and one by itself
}

TEST(PlainCStep, FliesAsTheSubSteps) {
  expect_same_flight(9, 0.02, 1.0 / 60);  // 3 sub-steps a frame
}

}  // namespace
}  // namespace disnode::dyn
