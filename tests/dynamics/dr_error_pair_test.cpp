// Tests of dynamics/dr_error_pair.hpp: entities' errors worked out two side by side are, bit for
// bit, those of position_error_m and orientation_error_rad one at a time.

#include "dynamics/dr_error_pair.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "dynamics/dead_reckoning.hpp"

namespace disnode::dyn {
namespace {

struct Case {
  Eigen::Vector3d truth_m, dr_m;
  Eigen::Quaterniond truth, dr;
};

// the terms as `disnode sweep` forms them
DrErrorTerms terms_of(const Case& c) {
  const Eigen::Quaterniond d = c.dr.conjugate() * c.truth;
  return {(c.dr_m - c.truth_m).squaredNorm(), d.vec().squaredNorm(), std::abs(d.w())};
}

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

TEST(DrErrors, GiveTheBitsOfOneAtATime) {
  std::mt19937_64 random(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto quaternion = [&] {
    return Eigen::Quaterniond(unit(random), unit(random), unit(random), unit(random)).normalized();
  };
  const auto location = [&] { return Eigen::Vector3d(unit(random), unit(random), unit(random)); };

  // random pairs of orientations (mostly large angles), small ones (the sweep's usual) and the
  // edges: the same orientation, half a turn (scalar part 0), the same location; an odd number of
  // them, so that the last is worked out beside itself
  std::vector<Case> cases;
  for (int k = 0; k < 2001; ++k) {
    const Eigen::Quaterniond q = quaternion();
    const double scale = std::pow(10.0, -8.0 * (unit(random) + 1.0));
    const Eigen::Quaterniond small =
        (q * Eigen::Quaterniond(1.0, scale * unit(random), scale * unit(random), 0.0)).normalized();
    cases.push_back({location() * 1e6, location() * 1e6, q, k % 2 ? small : quaternion()});
  }
  const Eigen::Quaterniond q = quaternion();
  cases.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), q, q});
  cases.push_back({location(), location(), q, q * Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0)});

  std::vector<DrErrorTerms> terms;
  for (const Case& c : cases) terms.push_back(terms_of(c));
  std::vector<DrError> errors(terms.size());
  dr_errors(terms, errors);
  int small_angles = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const double angle = orientation_error_rad(c.dr, c.truth);
    ASSERT_EQ(bits(errors[k].position_m), bits(position_error_m(c.dr_m, c.truth_m))) << k;
    ASSERT_EQ(bits(errors[k].orientation_rad), bits(angle)) << k;
    small_angles += angle < 0.5;
  }
  EXPECT_GT(small_angles, 900);  // the short form was taken, not only fast_atan2
}

}  // namespace
}  // namespace disnode::dyn
