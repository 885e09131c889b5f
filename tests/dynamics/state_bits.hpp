#pragma once
// Model states number by number: bitwise comparison, for the tests that check that two ways of
// flying give the same bits, and finiteness.

#include <cmath>
#include <cstring>
#include <vector>

#include "dynamics/model.hpp"

namespace disnode::dyn::test {

// every number of a state, in order, for bitwise comparison (State has padding)
inline std::vector<double> numbers_of(const State& s) {
  return {s.velocity_body_mps[0],
          s.velocity_body_mps[1],
          s.velocity_body_mps[2],
          s.body_rates_rps[0],
          s.body_rates_rps[1],
          s.body_rates_rps[2],
          s.attitude[0],
          s.attitude[1],
          s.attitude[2],
          s.attitude[3],
          s.euler.psi_rad,
          s.euler.theta_rad,
          s.euler.phi_rad,
          s.position_ned_m[0],
          s.position_ned_m[1],
          s.position_ned_m[2],
          s.rpm};
}

// true when every number of a state is finite
inline bool is_finite(const State& s) {
  for (const double x : numbers_of(s)) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

inline bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace disnode::dyn::test
