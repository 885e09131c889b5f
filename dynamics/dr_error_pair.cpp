#include "dynamics/dr_error_pair.hpp"

#include "dynamics/dead_reckoning.hpp"
#include "dynamics/fast_atan2.hpp"
#include "dynamics/lanes.hpp"

namespace disnode::dyn {

void dr_errors(std::span<const DrErrorTerms> terms, std::span<DrError> errors) {
  for (std::size_t k = 0; k < terms.size(); k += 2) {
    // two side by side (an odd last one beside itself): both square roots, the division and the
    // polynomial in one instruction each
    const bool two = k + 1 < terms.size();
    const DrErrorTerms& a = terms[k];
    const DrErrorTerms& b = terms[two ? k + 1 : k];
    const Pair position = sqrt_of(Pair{a.position_sq_m2, b.position_sq_m2});
    const Pair half_sin = sqrt_of(Pair{a.half_sin_sq, b.half_sin_sq});
    const Pair half_cos = {a.half_cos, b.half_cos};
    const Pair short_form = 2.0 * atan_reduced(half_sin / half_cos);

    // the branch of rotation_angle_rad, entity by entity
    for (int j = 0; j < (two ? 2 : 1); ++j) {
      errors[k + static_cast<std::size_t>(j)] = {
          position[j], rotation_angle_rad(half_sin[j], half_cos[j], short_form[j])};
    }
  }
}

}  // namespace disnode::dyn
