#pragma once
// atan2 without the C library's call: the model needs alpha = atan2(W, U) and beta = atan2(V, U)
// twice per Heun step, and the library's atan2 was a quarter of the step's time. The result
// agrees with std::atan2 to a few units in the last place (tests/dynamics/fast_atan2_test.cpp).
//
// Method: reduce to t = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; above tan(pi/8) use
// atan(t) = pi/4 + atan((t - 1) / (t + 1)), so the argument lies in [-tan(pi/8), tan(pi/8)];
// there atan(t) = t P(t^2), with P of degree 10 interpolating atan(sqrt(s)) / sqrt(s) at
// Chebyshev nodes on [0, tan^2(pi/8)] (relative error below 7e-17, fitted for this project in
// 60-digit arithmetic). Quadrants and signed zeros as std::atan2; zeros, infinities and NaN go
// to std::atan2.

#include <cmath>
#include <numbers>

namespace disnode::dyn {

// sqrt(2) - 1 = tan(pi / 8), the largest |t| that atan_reduced() takes.
inline constexpr double kTanPi8 = 0.41421356237309504880;

// atan(t) for |t| <= tan(pi / 8): t P(t^2), Estrin's scheme; T is double or Lanes
// (dynamics/lanes.hpp).
template <class T>
[[gnu::always_inline]] inline T atan_reduced(T t) {
  constexpr double c0 = 1.0, c1 = -0.3333333333332844, c2 = 0.1999999999885511,
                   c3 = -0.14285714180976467, c4 = 0.11111106180455946, c5 = -0.09090773074808414,
                   c6 = 0.07689953496306857, c7 = -0.06640233930429408, c8 = 0.056883492268090106,
                   c9 = -0.04348052215716462, c10 = 0.021135373157693243;
  const T s = t * t, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  const T p = (c0 + c1 * s) + (c2 + c3 * s) * s2 + ((c4 + c5 * s) + (c6 + c7 * s) * s2) * s4 +
              ((c8 + c9 * s) + c10 * s2) * s8;
  return t * p;
}

// atan2(y, x) in (-pi, pi], to within a few ulp of std::atan2.
[[gnu::always_inline]] inline double fast_atan2(double y, double x) {
  // reduce to an octant: num <= den
  const double ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;
  const double num = steep ? ax : ay, den = steep ? ay : ax;
  if (!(den > 0) || !(den < HUGE_VAL)) return std::atan2(y, x);

  // then to |t| <= tan(pi/8)
  double t = 0, base = 0;
  if (num > kTanPi8 * den) {
    t = (num - den) / (num + den);
    base = std::numbers::pi / 4;
  } else {
    t = num / den;
  }

  double angle = base + atan_reduced(t);

  // back to the quadrant of (x, y)
  if (steep) angle = std::numbers::pi / 2 - angle;
  if (x < 0) angle = std::numbers::pi - angle;
  return std::copysign(angle, y);
}

}  // namespace disnode::dyn
