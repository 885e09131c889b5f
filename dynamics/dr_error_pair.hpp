#pragma once
// The dead-reckoning errors of two entities worked out side by side, for `disnode sweep`, which
// measures them for every aircraft every frame: the square roots, the division and the
// polynomial are long chains of latency, and two independent ones share each instruction.

#include <span>

namespace disnode::dyn {

// The terms of one entity's error, truth against dead reckoning.
struct DrErrorTerms {
  double position_sq_m2 = 0;  // squared distance between the two locations
  double half_sin_sq = 0;     // |vec(q_dr* q_truth)|^2: sin^2 of half the angle between them
  double half_cos = 0;        // |w(q_dr* q_truth)|: cos of half the angle
};

// The errors of one entity, bit for bit those of position_error_m and orientation_error_rad
// (dynamics/dead_reckoning.hpp) on the same locations and orientations.
struct DrError {
  double position_m = 0;
  double orientation_rad = 0;
};

// The errors of each entity's terms, errors[k] of terms[k] (errors holds terms.size()), worked
// out two entities at a time.
void dr_errors(std::span<const DrErrorTerms> terms, std::span<DrError> errors);

}  // namespace disnode::dyn
