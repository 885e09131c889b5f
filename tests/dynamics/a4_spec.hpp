#pragma once
// The paper's A-4 (Fig. 14), converted here from US customary units to SI so that the tests and
// benchmarks of dynamics/ need neither the config library nor config/aircraft/a4.dat.

#include "dynamics/aircraft.hpp"
#include "dynamics/units.hpp"

namespace disnode::dyn::test {

inline constexpr double kSlugKg = 14.59390294;
inline constexpr double kLbfN = 4.4482216152605;
inline constexpr double kSlugFt2Kgm2 = kSlugKg * kMetresPerFoot * kMetresPerFoot;

// The specification record of Fig. 14 in SI.
// 1,000 m above the origin (NED), where the A-4 is trimmed in the tests
inline const Eigen::Vector3d kAt1000m{0, 0, -1000};

inline AircraftSpec a4_spec() {
  AircraftSpec s;
  s.type = 4;
  s.propulsion = Propulsion::jet;
  s.span_m = 27.5 * kMetresPerFoot;
  s.area_m2 = 260.0 * kMetresPerFoot * kMetresPerFoot;
  s.chord_m = 10.8 * kMetresPerFoot;
  s.mass_kg = 546.0 * kSlugKg;
  s.ixx_kgm2 = 8090.0 * kSlugFt2Kgm2;
  s.iyy_kgm2 = 25900.0 * kSlugFt2Kgm2;
  s.izz_kgm2 = 29200.0 * kSlugFt2Kgm2;
  s.ixz_kgm2 = 1300.0 * kSlugFt2Kgm2;
  s.max_thrust_n = 0;
  s.mil_thrust_n = 8000.0 * kLbfN;
  AeroCoefficients& a = s.aero;
  a.cd0 = 0.03, a.cd_alpha = 0.3;
  a.cl0 = 0.28, a.cl_alpha = 3.45, a.cl_q = 0.0, a.cl_alpha_dot = 0.72, a.cl_elevator = 0.36;
  a.cm0 = 0.0, a.cm_q = -3.6, a.cm_alpha = -0.38, a.cm_alpha_dot = -1.1, a.cm_elevator = -0.5;
  a.cy_beta = -0.98, a.cy_rudder = 0.17;
  a.croll_beta = -0.12, a.croll_p = -0.26, a.croll_r = 0.14, a.croll_aileron = 0.08;
  a.croll_rudder = -0.105;
  a.cn_beta = 0.25, a.cn_p = 0.022, a.cn_r = -0.35, a.cn_aileron = 0.06, a.cn_rudder = 0.032;
  s.rudder_limit_rad = 0.2618;
  s.aileron_limit_rad = 0.5236;
  s.elevator_limit_rad = 0.5236;
  return s;
}

// A piloted A-4 in level flight at 150 m/s, 1000 m, heading 30 deg, to be trimmed.
inline InitialState a4_cruise() {
  InitialState i;
  i.id = 1;
  i.type = 4;
  i.status = FlightStatus::piloted;
  i.position_ned_m = {0, 0, -1000};
  i.velocity_body_mps = {150, 0, 0};
  i.heading_rad = 0.5235987755982988;
  return i;
}

}  // namespace disnode::dyn::test
