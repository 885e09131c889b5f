// Tests of the shipped aircraft against their sources: the modes of config/aircraft/b747.dat and
// navion.dat, linearised from the full model (dynamics/linear_model.hpp) at the source's flight
// condition, against the classical small-perturbation equations in stability axes built here from
// the derivatives as the sources print them (Roskam's and Nelson's tables, written out below
// independently of the data files), and against Nelson's published eigenvalues; and the bank the
// shipped maneuver (config/exercises/maneuver.csv) flies.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "config/aircraft_file.hpp"
#include "config/controls.hpp"
#include "config/exercise.hpp"
#include "dynamics/fleet.hpp"
#include "dynamics/linear_model.hpp"
#include "dynamics/trim.hpp"
#include "test_files.hpp"
#include "tests/config/imperial_units.hpp"

namespace disnode {
namespace {

using Complex = std::complex<double>;

using config::testing::kFoot;
using config::testing::kPound;
using config::testing::kSlugFoot2;
constexpr double kG = config::testing::kStandardGravity;
constexpr double kDeg = std::numbers::pi / 180;

// A source's airplane at its flight condition: SI, derivatives per radian, in the stability axes
// of that condition; the inertias in body axes with the angle from body to stability axes.
struct Source {
  double altitude_m, airspeed_mps, mass_kg, area_m2, span_m, chord_m;
  double ixx_b, iyy, izz_b, ixz_b, stability_axes_rad;  // kg m^2, rad (nose-down of the body)
  // lift, drag, pitch about the condition (the trim's CL and CD come from the trim)
  double cl0, cl_alpha, cl_alpha_dot, cl_q, cl_elevator, cl_u;
  double cd0, cd_alpha, cd_u;
  double cm0, cm_alpha, cm_alpha_dot, cm_q, cm_elevator, cm_u;
  // lateral-directional
  double cy_beta, cl_beta, cl_p, cl_r, cn_beta, cn_p, cn_r;
  // thrust: a jet's does not change with speed (0), a propeller's at constant power is T/V (-1)
  double thrust_speed_exponent;
};

// Roskam, Airplane Flight Dynamics, Part I, App. B, Boeing 747-200, cruise (low): 20,000 ft,
// U1 = 673 ft/s, W = 636,636 lb, alpha1 = 2.5 deg, body-axis inertias, stability-axis
// derivatives; with his speed derivatives CLu, CDu, Cmu when `speed` is true.
Source roskam_747(bool speed) {
  Source s{};
  s.altitude_m = 20000 * kFoot;
  s.airspeed_mps = 673 * kFoot;
  s.mass_kg = 636636 * kPound / kG;
  s.area_m2 = 5500 * kFoot * kFoot;
  s.span_m = 196 * kFoot;
  s.chord_m = 27.3 * kFoot;
  s.ixx_b = 18.2e6 * kSlugFoot2;
  s.iyy = 33.1e6 * kSlugFoot2;
  s.izz_b = 49.7e6 * kSlugFoot2;
  s.ixz_b = 0.97e6 * kSlugFoot2;
  s.stability_axes_rad = 2.5 * kDeg;
  s.cl0 = 0.21, s.cl_alpha = 4.4, s.cl_alpha_dot = 7.0, s.cl_q = 6.6, s.cl_elevator = 0.32;
  s.cd0 = 0.0164, s.cd_alpha = 0.20;
  s.cm0 = 0, s.cm_alpha = -1.00, s.cm_alpha_dot = -4.0, s.cm_q = -20.5, s.cm_elevator = -1.30;
  if (speed) s.cl_u = 0.13, s.cd_u = 0, s.cm_u = 0.013;
  s.cy_beta = -0.90, s.cl_beta = -0.160, s.cl_p = -0.340, s.cl_r = 0.130;
  s.cn_beta = 0.160, s.cn_p = -0.026, s.cn_r = -0.280;
  s.thrust_speed_exponent = 0;
  return s;
}

// Nelson, Flight Stability and Automatic Control, 2nd ed., App. B, the Navion: sea level,
// u0 = 176 ft/s, W = 2750 lb, stability axes (Ixz = 0).
Source nelson_navion() {
  Source s{};
  s.altitude_m = 0;
  s.airspeed_mps = 176 * kFoot;
  s.mass_kg = 2750 * kPound / kG;
  s.area_m2 = 184 * kFoot * kFoot;
  s.span_m = 33.4 * kFoot;
  s.chord_m = 5.7 * kFoot;
  s.ixx_b = 1048 * kSlugFoot2;
  s.iyy = 3000 * kSlugFoot2;
  s.izz_b = 3530 * kSlugFoot2;
  s.cl0 = 0.41, s.cl_alpha = 4.44, s.cl_q = 3.8, s.cl_elevator = 0.355;
  s.cd0 = 0.05, s.cd_alpha = 0.33;
  s.cm_alpha = -0.683, s.cm_alpha_dot = -4.36, s.cm_q = -9.96, s.cm_elevator = -0.923;
  s.cy_beta = -0.564, s.cl_beta = -0.074, s.cl_p = -0.410, s.cl_r = 0.107;
  s.cn_beta = 0.071, s.cn_p = -0.0575, s.cn_r = -0.125;
  s.thrust_speed_exponent = -1;
  return s;
}

// Eigenvalues of the classical equations: longitudinal (u, w, q, theta, h), lateral (v, p, r,
// phi), both in the stability axes of level flight at the source's condition.
struct Classical {
  Eigen::VectorXcd longitudinal, lateral;
};

Classical classical_modes(const Source& s) {
  const config::testing::Air air = config::testing::troposphere(s.altitude_m);
  const double v = s.airspeed_mps, m = s.mass_kg, weight = m * kG;
  const double qs = 0.5 * air.density * v * v * s.area_m2, qsc = qs * s.chord_m;
  const double qsb = qs * s.span_m;

  // level trim, thrust along the body x axis (at alpha to the flight path), Cm = 0: elevator
  // from the moment, alpha from the lift, thrust from the drag
  double alpha = 0, thrust = 0, cl = 0, cd = 0;
  for (int i = 0; i < 100; ++i) {
    const double elevator = -(s.cm0 + s.cm_alpha * alpha) / s.cm_elevator;
    cd = s.cd0 + s.cd_alpha * alpha;
    thrust = cd * qs / std::cos(alpha);
    cl = (weight - thrust * std::sin(alpha)) / qs;
    alpha = (cl - s.cl0 - s.cl_elevator * elevator) / s.cl_alpha;
  }

  // longitudinal: dimensional derivatives (force per unit of the variable, per mass or inertia)
  const double xu = (-qs * (s.cd_u + 2 * cd) / v + s.thrust_speed_exponent * thrust / v) / m;
  const double xw = -qs * (s.cd_alpha - cl) / v / m;
  const double zu = -qs * (s.cl_u + 2 * cl) / v / m;
  const double zw = -qs * (s.cl_alpha + cd) / v / m;
  const double zwdot = -qs * s.chord_m / (2 * v) * s.cl_alpha_dot / v / m;
  const double zq = -qs * s.chord_m / (2 * v) * s.cl_q / m;
  const double zh = -kG * air.gradient;  // the lift and thrust that balanced the weight, thinner
  const double mu = qsc * s.cm_u / v / s.iyy;
  const double mw = qsc * s.cm_alpha / v / s.iyy;
  const double mwdot = qsc * s.chord_m / (2 * v) * s.cm_alpha_dot / v / s.iyy;
  const double mq = qsc * s.chord_m / (2 * v) * s.cm_q / s.iyy;
  // w-dot (1 - Zw-dot) = Zu u + Zw w + (Zq + V) q + Zh h; q-dot carries Mw-dot w-dot
  const double k = 1 / (1 - zwdot);
  Eigen::Matrix<double, 5, 5> lon;
  lon << xu, xw, 0, -kG, 0,                                                                    //
      k * zu, k * zw, k * (zq + v), 0, k * zh,                                                 //
      mu + mwdot * k * zu, mw + mwdot * k * zw, mq + mwdot * k * (zq + v), 0, mwdot * k * zh,  //
      0, 0, 1, 0, 0,                                                                           //
      0, -1, 0, v, 0;

  // lateral, in the stability axes of this trim (x along the flight path, so that W1 = 0 and
  // the classical equations hold exactly): they lie alpha nose-down of the body axes, and
  // alpha - stability_axes_rad of the source's (0.15 deg for the 747, -0.05 deg for the Navion)
  const auto rotation = [](double angle_rad) {  // new components from old, about y
    const double c = std::cos(angle_rad), sn = std::sin(angle_rad);
    Eigen::Matrix3d r;
    r << c, 0, sn, 0, 1, 0, -sn, 0, c;
    return r;
  };
  Eigen::Matrix3d inertia_b;
  inertia_b << s.ixx_b, 0, -s.ixz_b, 0, s.iyy, 0, -s.ixz_b, 0, s.izz_b;
  const Eigen::Matrix3d inertia = rotation(alpha) * inertia_b * rotation(alpha).transpose();
  Eigen::Matrix2d roll_yaw_inertia;
  roll_yaw_inertia << inertia(0, 0), inertia(0, 2), inertia(2, 0), inertia(2, 2);
  // the source's derivatives: rows roll, pitch, yaw moment; columns beta, then p, q, r
  Eigen::Matrix3d beta_derivatives = Eigen::Matrix3d::Zero(), rate_derivatives;
  beta_derivatives.col(0) << s.cl_beta, 0, s.cn_beta;
  rate_derivatives << s.cl_p, 0, s.cl_r, 0, 0, 0, s.cn_p, 0, s.cn_r;
  // moments turn as vectors and so do the rates they answer: C_new = R C_old, w_old = R^T w_new
  const Eigen::Matrix3d turn = rotation(alpha - s.stability_axes_rad);
  const Eigen::Matrix3d beta_turned = turn * beta_derivatives;
  const Eigen::Matrix3d rate_turned = turn * rate_derivatives * turn.transpose();
  Eigen::Matrix<double, 2, 3> moments;  // L, N per v, p, r
  const double rate = s.span_m / (2 * v);
  moments << qsb * beta_turned(0, 0) / v, qsb * rate * rate_turned(0, 0),
      qsb * rate * rate_turned(0, 2),  //
      qsb * beta_turned(2, 0) / v, qsb * rate * rate_turned(2, 0), qsb * rate * rate_turned(2, 2);
  const Eigen::Matrix<double, 2, 3> accelerations = roll_yaw_inertia.inverse() * moments;
  Eigen::Matrix4d lat;
  lat << qs * s.cy_beta / v / m, 0, -v, kG,                              //
      accelerations(0, 0), accelerations(0, 1), accelerations(0, 2), 0,  //
      accelerations(1, 0), accelerations(1, 1), accelerations(1, 2), 0,  //
      0, 1, 0, 0;
  return {Eigen::EigenSolver<Eigen::MatrixXd>(lon).eigenvalues(),
          Eigen::EigenSolver<Eigen::MatrixXd>(lat).eigenvalues()};
}

// the eigenvalue among these nearest to lambda
Complex nearest(const Eigen::VectorXcd& values, Complex lambda) {
  Eigen::Index i = 0;
  (values.array() - lambda).abs().minCoeff(&i);
  return values[i];
}

// The shipped file's aircraft trimmed level at the source's condition, and its modes by name.
struct Flown {
  dyn::ModeAnalysis analysis;
  Complex mode(const std::string& name) const {
    for (const dyn::Mode& m : analysis.modes) {
      if (m.name == name) return m.eigenvalue;
    }
    ADD_FAILURE() << "no " << name << " mode";
    return {};
  }
};

dyn::AircraftSpec shipped(const std::string& file) {
  const config::AircraftFile f =
      config::load_aircraft_file(std::string(DISNODE_SOURCE_DIR) + "/config/aircraft/" + file);
  return f.specifications.at(0).spec;
}

Flown fly(const dyn::AircraftSpec& spec, const Source& s) {
  const dyn::Airframe af = dyn::make_airframe(spec);
  const dyn::Trim trim =
      dyn::trim_level_flight(af, s.airspeed_mps, {0, 0, -s.altitude_m}, 0, "shipped");
  return {dyn::analyse_modes(af, trim)};
}

// The real and imaginary parts of each named mode within `tolerance` of the classical
// eigenvalue nearest to it, relative to each part (the damping of a lightly damped mode is a
// small real part: a 5 % error in its damping ratio is a 5 % error in it)
void expect_modes(const Flown& flown, const Classical& classical,
                  const std::vector<std::string>& names, double tolerance) {
  for (const std::string& name : names) {
    const Complex lambda = flown.mode(name);
    const bool lateral = name == "dutch roll" || name == "roll" || name == "spiral";
    const Complex expected = nearest(lateral ? classical.lateral : classical.longitudinal, lambda);
    EXPECT_NEAR(lambda.real(), expected.real(), tolerance * std::abs(expected.real()))
        << name << ": flown " << lambda << ", classical " << expected;
    EXPECT_NEAR(lambda.imag(), expected.imag(), tolerance * std::abs(expected.imag()))
        << name << ": flown " << lambda << ", classical " << expected;
  }
}

// The 747 of b747.dat at Roskam's condition has the modes of Roskam's derivatives: within 0.2 %
// of each eigenvalue's real and imaginary part (they agree to 0.12 %: the file rounds its
// body-axis derivatives to 4 digits). Stability-axis derivatives with body-axis inertias put the
// dutch roll's damping ratio 5 % and the spiral's time constant 14 % off.
TEST(ShippedAircraft, B747ModesAreThoseOfRoskamsDerivatives) {
  const Source roskam = roskam_747(true);
  expect_modes(fly(shipped("b747.dat"), roskam), classical_modes(roskam),
               {"short period", "phugoid", "altitude", "dutch roll", "roll", "spiral"}, 0.002);
}

// Without the speed derivatives the phugoid is the classical one without them too, and they
// change it (the documented figures: docs/workbench.md).
TEST(ShippedAircraft, B747SpeedDerivativesMoveThePhugoidAsTheClassicalEquationsSay) {
  dyn::AircraftSpec spec = shipped("b747.dat");
  ASSERT_EQ(spec.aero.cl_u, 0.13);
  ASSERT_EQ(spec.aero.cm_u, 0.013);
  const Complex with = fly(spec, roskam_747(true)).mode("phugoid");
  spec.aero.cl_u = spec.aero.cd_u = spec.aero.cm_u = spec.aero.speed_reference_mps = 0;
  const Flown without = fly(spec, roskam_747(false));
  expect_modes(without, classical_modes(roskam_747(false)), {"phugoid", "short period"}, 0.002);
  // CLu adds to Z_u and Cmu > 0 (the nose rises with speed) stiffens the phugoid: its frequency
  // rises by more than the 1 % the tolerance above allows
  EXPECT_GT(std::abs(with), 1.05 * std::abs(without.mode("phugoid")));
}

// The Navion of navion.dat at Nelson's condition, sea level and 176 ft/s: the modes of Nelson's
// derivatives in the classical equations, with this model's propeller thrust (constant power, so
// T falls as 1/V), within 0.01 % (they agree to 0.005 %: the same equations, linearised two ways).
TEST(ShippedAircraft, NavionModesAreThoseOfNelsonsDerivatives) {
  const Source nelson = nelson_navion();
  expect_modes(fly(shipped("navion.dat"), nelson), classical_modes(nelson),
               {"short period", "phugoid", "altitude", "dutch roll", "roll", "spiral"}, 1e-4);
}

// ... and near Nelson's published eigenvalues (his worked examples, Ch. 4 and 5): within 5 % but
// for the phugoid's damping, which his equations take from the drag alone (Xu = -2 CD q S /
// (m u0)); this model's propeller loses thrust with speed too, which damps it more.
TEST(ShippedAircraft, NavionModesAreNearNelsonsPublishedOnes) {
  const Flown flown = fly(shipped("navion.dat"), nelson_navion());
  const struct {
    const char* name;
    Complex nelson;
  } published[] = {{"short period", {-2.51, 2.59}},
                   {"dutch roll", {-0.487, 2.335}},
                   {"roll", {-8.43, 0}},
                   {"spiral", {-0.0087, 0}}};
  for (const auto& p : published) {
    const Complex lambda = flown.mode(p.name);
    EXPECT_LE(std::abs(lambda - p.nelson), 0.05 * std::abs(p.nelson))
        << p.name << ": flown " << lambda << ", Nelson " << p.nelson;
  }
  const Complex phugoid = flown.mode("phugoid");
  EXPECT_NEAR(std::abs(phugoid), std::abs(Complex(-0.017, 0.213)), 0.05 * 0.214);
  EXPECT_LT(phugoid.real(), -0.017);
}

// The A-4 of a4_solo.toml through maneuver.csv banks as maneuver.csv, paper_maneuver.toml, the
// README and docs/network-load.md say: 44 deg at most (at 23.3 s), 40 deg still at 31 s, when
// the roll back out begins. That is more than the 33 deg of the roll mode alone (its steady rate
// -Clda da / Clp * 2V/b for the 1 s of aileron), computed here from the data.
TEST(ShippedAircraft, A4ManeuverBanksAsDocumented) {
  const config::Exercise exercise =
      config::load_exercise(std::string(DISNODE_SOURCE_DIR) + "/config/exercises/a4_solo.toml");
  ASSERT_EQ(exercise.aircraft.size(), 1u);
  const config::AircraftSetup& setup = exercise.aircraft[0];
  const dyn::AircraftSpec& spec = exercise.find_specification(setup.initial.type)->spec;
  dyn::Fleet fleet;
  fleet.add(spec, setup.initial, dyn::OrientationMethod::quaternion);
  const dyn::Controls trimmed = fleet.controls(0);
  config::ControlSchedule schedule = config::load_controls(setup.controls_path);

  constexpr int kRateHz = 60;
  double peak_deg = 0, peak_t_s = 0, at_31_s_deg = 0;
  for (int frame = 0; frame <= 31 * kRateHz; ++frame) {
    const double t_s = static_cast<double>(frame) / kRateHz;
    fleet.set_controls(0, schedule.at(t_s, trimmed));
    const double bank_deg = std::abs(fleet.snapshot(0).euler.phi_rad) / kDeg;
    if (bank_deg > peak_deg) peak_deg = bank_deg, peak_t_s = t_s;
    at_31_s_deg = bank_deg;
    fleet.advance(1.0 / kRateHz);
  }
  EXPECT_NEAR(peak_deg, 44, 0.5) << "at " << peak_t_s << " s";
  EXPECT_NEAR(peak_t_s, 23.3, 0.2);
  EXPECT_NEAR(at_31_s_deg, 40, 0.5);

  const dyn::AeroCoefficients& k = spec.aero;
  const double roll_mode_deg = std::abs(k.croll_aileron * 0.1 * spec.aileron_limit_rad / k.croll_p *
                                        2 * setup.initial.velocity_body_mps.norm() / spec.span_m) /
                               kDeg;
  EXPECT_NEAR(roll_mode_deg, 33, 0.5);
  EXPECT_GT(peak_deg, roll_mode_deg + 10);
}

}  // namespace
}  // namespace disnode
