#pragma once
// The engine (section 11): spool-up (11.1), jet thrust and propeller thrust (11.2), and the
// propeller slipstream over the tail that the tail-wash factor k of (3.3)-(3.4) and (3.10) needs.
//
// Choices the paper leaves open (docs/model.md):
// - throttle gain: rpm_desired = throttle * max_rpm, so full throttle spools to max_rpm;
// - jet: thrust = mil_thrust * (rpm / max_rpm) * (rho / rho0), linear in rpm and density;
//   max_thrust (afterburner) is not used;
// - propeller: the shaft power available is power * rpm / max_rpm, and (11.2) becomes
//   T = eta * P * (rho / rho0) / Vt; near Vt = 0 it is capped by the ideal static thrust of
//   momentum theory, (2 rho A)^(1/3) (eta P rho / rho0)^(2/3) for a disc of area A, or, when the
//   diameter is not known, by holding Vt at kPropellerMinSpeedMps.

#include <cmath>
#include <type_traits>

#include "dynamics/lanes.hpp"

namespace disnode::dyn {

// Airspeed below which (11.2) is held constant for a propeller of unknown diameter.
inline constexpr double kPropellerMinSpeedMps = 20.0;

// Rate of change of the engine speed (rpm/s) towards the demanded speed (11.1). T is double or
// Lanes (dynamics/lanes.hpp), here and below, taken from the first argument.
template <class T>
[[gnu::always_inline]] inline T rpm_rate(T rpm, std::type_identity_t<T> rpm_desired,
                                         double spool_rate_per_s) {
  return (rpm_desired - rpm) * spool_rate_per_s;  // (11.1) divided by dt
}

// Jet thrust (N) at a fraction rpm / max_rpm of full speed and a density ratio rho / rho0.
template <class T>
[[gnu::always_inline]] inline T jet_thrust_n(double mil_thrust_n, T rpm_fraction,
                                             std::type_identity_t<T> density_ratio) {
  return mil_thrust_n * rpm_fraction * density_ratio;
}

// Propeller thrust (N) for a thrust power eta * P * rho / rho0 (W) at an airspeed (m/s) (11.2),
// capped at the static thrust of a disc of area disc_area_m2 in air of the given density, or at
// kPropellerMinSpeedMps when the area is 0.
template <class T>
[[gnu::always_inline]] inline T propeller_thrust_n(T thrust_power_w,
                                                   std::type_identity_t<T> airspeed_mps,
                                                   std::type_identity_t<T> density_kgpm3,
                                                   double disc_area_m2) {
  if (disc_area_m2 <= 0) return thrust_power_w / max_of(airspeed_mps, T{} + kPropellerMinSpeedMps);
  // P / V exceeds the momentum-theory static thrust (2 rho A)^(1/3) P^(2/3) iff P > 2 rho A V^3
  const T two_rho_area = 2.0 * density_kgpm3 * disc_area_m2;
  const MaskOf<T> moving =
      thrust_power_w < two_rho_area * airspeed_mps * airspeed_mps * airspeed_mps;
  T thrust = thrust_power_w / airspeed_mps;  // (11.2)
  if (!all_of(moving)) {
    for (int i = 0; i < kLaneCount<T>; ++i) {
      if (lane(moving, i)) continue;
      const double p = lane(thrust_power_w, i);
      set_lane(thrust, i, std::cbrt(lane(two_rho_area, i) * p * p));
    }
  }
  return thrust;
}

// Extra speed of the fully developed slipstream over the tail (Delta Ve of (3.3), m/s): twice
// the induced velocity v_i of momentum theory, T = 2 rho A v_i (Vt + v_i); 0 without a disc.
template <class T>
[[gnu::always_inline]] inline T slipstream_increment_mps(T thrust_n,
                                                         std::type_identity_t<T> airspeed_mps,
                                                         std::type_identity_t<T> density_kgpm3,
                                                         double disc_area_m2) {
  if (disc_area_m2 <= 0) return T{};
  const T half_v = 0.5 * airspeed_mps;
  const T induced_mps =
      sqrt_of(half_v * half_v + thrust_n / (2.0 * density_kgpm3 * disc_area_m2)) - half_v;
  return select((thrust_n > 0.0) & (density_kgpm3 > 0.0), 2.0 * induced_mps, T{});
}

}  // namespace disnode::dyn
