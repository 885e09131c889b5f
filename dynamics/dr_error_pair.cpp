#include "dynamics/dr_error_pair.hpp"

#include "dynamics/dead_reckoning.hpp"
#include "dynamics/fast_atan2.hpp"
#include "dynamics/lanes.hpp"

namespace disnode::dyn {

DrErrorPair dr_errors_of_two(const DrErrorTerms& a, const DrErrorTerms& b) {
  // both square roots, the division and the polynomial in one instruction each
  const Pair position = sqrt_of(Pair{a.position_sq_m2, b.position_sq_m2});
  const Pair half_sin = sqrt_of(Pair{a.half_sin_sq, b.half_sin_sq});
  const Pair half_cos = {a.half_cos, b.half_cos};
  const Pair short_form = 2.0 * atan_reduced(half_sin / half_cos);

  // the branch of rotation_angle_rad, entity by entity
  DrErrorPair errors;
  for (int j = 0; j < 2; ++j) {
    errors.position_m[j] = position[j];
    errors.orientation_rad[j] = rotation_angle_rad(half_sin[j], half_cos[j], short_form[j]);
  }
  return errors;
}

}  // namespace disnode::dyn
