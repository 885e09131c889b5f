#pragma once
// The dead-reckoning errors of two entities worked out side by side, for `disnode sweep`, which
// measures them for every aircraft every frame: the square roots, the division and the
// polynomial are long chains of latency, and two independent ones share each instruction.

#include <array>

namespace disnode::dyn {

// The terms of one entity's error, truth against dead reckoning.
struct DrErrorTerms {
  double position_sq_m2 = 0;  // squared distance between the two locations
  double half_sin_sq = 0;     // |vec(q_dr* q_truth)|^2: sin^2 of half the angle between them
  double half_cos = 0;        // |w(q_dr* q_truth)|: cos of half the angle
};

// The errors of two entities, each bit for bit those of position_error_m and
// orientation_error_rad (dynamics/dead_reckoning.hpp) on the same locations and attitudes.
struct DrErrorPair {
  std::array<double, 2> position_m{};
  std::array<double, 2> orientation_rad{};
};

// The errors of a and b (pass one entity twice for an odd last one).
DrErrorPair dr_errors_of_two(const DrErrorTerms& a, const DrErrorTerms& b);

}  // namespace disnode::dyn
