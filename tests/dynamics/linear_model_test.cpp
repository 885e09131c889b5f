// Tests of dynamics/linear_model.hpp: central differences against an analytic Jacobian and
// their convergence in the step, the kinematic entries of the aircraft's A and B against their
// closed forms, the trim as an equilibrium, the modes against responses flown by heun_step,
// mode figures and the zero-order-hold response against exact solutions.

#include "dynamics/linear_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "tests/dynamics/a4_spec.hpp"

namespace disnode::dyn {
namespace {

// a test system with an analytic Jacobian: f(x, u) for x in R^3, u in R^2
Eigen::Vector3d test_rates(const Eigen::Vector3d& x, const Eigen::Vector2d& u) {
  return {x[0] * x[0] * x[1] + std::sin(u[0]), std::exp(x[1]) - x[0] * u[1],
          std::cos(x[2]) * x[0] + u[0] * u[1] * x[2]};
}
std::pair<Eigen::Matrix3d, Eigen::Matrix<double, 3, 2>> test_jacobians(const Eigen::Vector3d& x,
                                                                       const Eigen::Vector2d& u) {
  Eigen::Matrix3d a;
  a << 2 * x[0] * x[1], x[0] * x[0], 0,  //
      -u[1], std::exp(x[1]), 0,          //
      std::cos(x[2]), 0, -std::sin(x[2]) * x[0] + u[0] * u[1];
  Eigen::Matrix<double, 3, 2> b;
  b << std::cos(u[0]), 0,  //
      0, -x[0],            //
      u[1] * x[2], u[0] * x[2];
  return {a, b};
}

// largest error of the central differences with step h (in every variable) on the test system
double test_error(double h) {
  const Eigen::Vector3d x{0.7, -0.3, 1.1};
  const Eigen::Vector2d u{0.4, -1.2};
  const auto [a, b] = central_differences(test_rates, x, u, Eigen::Vector3d::Constant(h).eval(),
                                          Eigen::Vector2d::Constant(h).eval());
  const auto [a_exact, b_exact] = test_jacobians(x, u);
  return std::max((a - a_exact).cwiseAbs().maxCoeff(), (b - b_exact).cwiseAbs().maxCoeff());
}

TEST(LinearModel, CentralDifferencesGiveTheAnalyticJacobian) {
  EXPECT_LT(test_error(1e-5), 1e-9);
}

TEST(LinearModel, CentralDifferencesConvergeAsTheSquareOfTheStep) {
  // second order: halving the step quarters the error, while truncation dominates rounding
  for (const double h : {0.1, 0.05, 0.02}) {
    const double ratio = test_error(h) / test_error(h / 2);
    EXPECT_NEAR(ratio, 4, 0.1) << "h " << h;
  }
}

// the A-4 trimmed at 150 m/s, 1000 m, heading 0.5 rad, flight path gamma
struct A4 {
  Airframe af = make_airframe(test::a4_spec());
  Trim trim;
  explicit A4(double gamma_rad = 0, double v_mps = 150)
      : trim(trim_level_flight(af, v_mps, test::kAt1000m, 0.5, "A-4", gamma_rad)) {}
};

TEST(LinearModel, TrimIsAnEquilibriumOfTheDeviationRates) {
  for (const double gamma_deg : {0.0, 5.0, -3.0}) {
    const A4 a4(gamma_deg * std::numbers::pi / 180);
    const StateVector rate =
        deviation_rates(a4.af, a4.trim, StateVector::Zero(), InputVector::Zero());
    // every rate is zero to the trim's tolerance but the altitude's, which is V sin(gamma)
    constexpr double kRateTol = 1e-9;
    for (int i = 0; i < kLinearStates; ++i) {
      const double expected =
          i == kLaltitude ? 150 * std::sin(gamma_deg * std::numbers::pi / 180) : 0;
      EXPECT_NEAR(rate[i], expected, kRateTol) << "state " << i << ", gamma " << gamma_deg;
    }
    EXPECT_NEAR(a4.trim.pitch_rad - a4.trim.alpha_rad, gamma_deg * std::numbers::pi / 180, 1e-15);
  }
}

TEST(LinearModel, KinematicEntriesOfTheA4MatchTheirClosedForms) {
  // without the alpha-dot lift, through which every force feels W-dot, gravity's entries too
  A4 a4(0.1);
  a4.af.aero.cl_alpha_dot = a4.af.scaled.lift_alpha_dot_m = 0;
  const LinearModel m = linearise(a4.af, a4.trim);
  const double theta = a4.trim.pitch_rad, u0 = a4.trim.state.velocity_body_mps[0],
               w0 = a4.trim.state.velocity_body_mps[2];
  constexpr double kTol = 1e-7;
  // (6.1)-(6.3) at phi = 0: theta-dot = q, phi-dot = p + r tan(theta), psi-dot = r / cos(theta)
  EXPECT_NEAR(m.a(kLtheta, kLq), 1, kTol);
  EXPECT_NEAR(m.a(kLphi, kLp), 1, kTol);
  EXPECT_NEAR(m.a(kLphi, kLr), std::tan(theta), kTol);
  EXPECT_NEAR(m.a(kLpsi, kLr), 1 / std::cos(theta), kTol);
  // gravity in (3.18) and (3.20): -g cos(theta) and -g sin(theta) per rad of pitch
  EXPECT_NEAR(m.a(kLu, kLtheta), -kGravityMps2 * std::cos(theta), kTol);
  EXPECT_NEAR(m.a(kLw, kLtheta), -kGravityMps2 * std::sin(theta), kTol);
  // climb rate u sin(theta) - w cos(theta): per u, per w, per theta
  EXPECT_NEAR(m.a(kLaltitude, kLu), std::sin(theta), kTol);
  EXPECT_NEAR(m.a(kLaltitude, kLw), -std::cos(theta), kTol);
  EXPECT_NEAR(m.a(kLaltitude, kLtheta), u0 * std::cos(theta) + w0 * std::sin(theta), 1e-5);
  // the engine (11.1): rpm-dot = spool (throttle max_rpm - rpm)
  EXPECT_NEAR(m.a(kLrpm, kLrpm), -a4.af.spool_rate_per_s, kTol);
  EXPECT_NEAR(m.b(kLrpm, kLthrottle), a4.af.spool_rate_per_s * a4.af.max_rpm, 1e-3);
  // nothing depends on the heading; symmetric flight does not couple the two sets
  EXPECT_LT(m.a.col(kLpsi).cwiseAbs().maxCoeff(), kTol);
  constexpr int lon = kLongitudinalStates, lat = kLinearStates - kLongitudinalStates;
  EXPECT_LT((m.a.topRightCorner<lon, lat>().cwiseAbs().maxCoeff()), 1e-6);
  EXPECT_LT((m.a.bottomLeftCorner<lat, lon>().cwiseAbs().maxCoeff()), 1e-6);
}

TEST(LinearModel, TheA4LinearisationHasConvergedAndIsUncoupled) {
  const A4 a4;
  const ModeAnalysis analysis = analyse_modes(a4.af, a4.trim);
  EXPECT_LT(analysis.step_change, 1e-7);
  EXPECT_LT(analysis.coupling, 1e-9);
}

TEST(LinearModel, EveryA4ModeIsNamedOnceAtEverySpeed) {
  // through the speed where the spiral turns stable (about 91 m/s near the ground), where its
  // eigenvalue passes 0 beside the heading's
  const Airframe af = make_airframe(test::a4_spec());
  for (double v = 70; v <= 250; v += 0.5) {
    const Trim trim = trim_level_flight(af, v, {0, 0, -91}, 0, "A-4");
    const std::vector<Mode> modes = analyse_modes(af, trim).modes;
    ASSERT_EQ(modes.size(), std::size(kModeNames)) << v;
    for (std::size_t i = 0; i < modes.size(); ++i) EXPECT_EQ(modes[i].name, kModeNames[i]) << v;
  }
}

// the extrema of a sampled signal after t0_s: times by parabolic interpolation, and values
struct Extremum {
  double t_s, value;
};
std::vector<Extremum> extrema(const std::vector<double>& x, double dt_s, double t0_s) {
  std::vector<Extremum> out;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    const double a = x[i - 1], b = x[i], c = x[i + 1];
    if (static_cast<double>(i) * dt_s < t0_s || (b - a) * (c - b) > 0 || b == a) continue;
    const double offset = 0.5 * (a - c) / (a - 2 * b + c);
    out.push_back({(static_cast<double>(i) + offset) * dt_s, b - 0.25 * (a - c) * offset});
  }
  return out;
}

// damped frequency and decay rate (1/s) from successive extrema k and k + 1 of a response
std::complex<double> eigenvalue_from(const std::vector<Extremum>& e, std::size_t k) {
  const double half_period_s = e[k + 1].t_s - e[k].t_s;
  return {std::log(std::abs(e[k + 1].value / e[k].value)) / half_period_s,
          std::numbers::pi / half_period_s};
}

// flies the A-4 from trim with heun_step (quaternion method) for t_s seconds, the input
// surface deflected by amplitude_rad from start_s for width_s, then the other way for width_s
// when doublet; records the signal
std::vector<double> fly_response(
    const A4& a4, LinearInput surface, double amplitude_rad, bool doublet, double t_s, double dt_s,
    const std::function<double(const State&, const Evaluation&)>& signal) {
  constexpr double kStartS = 0.5, kWidthS = 0.3;
  State s = a4.trim.state;
  std::vector<double> out;
  for (double t = 0; t < t_s; t += dt_s) {
    double offset = 0;
    if (t >= kStartS && t < kStartS + kWidthS) offset = amplitude_rad;
    if (doublet && t >= kStartS + kWidthS && t < kStartS + 2 * kWidthS) offset = -amplitude_rad;
    FrameInputs in = frame_inputs(a4.af, a4.trim.controls, -s.position_ned_m[2]);
    set_deflections(a4.af, a4.trim.elevator_rad + (surface == kLelevator ? offset : 0), 0,
                    surface == kLrudder ? offset : 0, in);
    out.push_back(signal(s, evaluate(a4.af, in, OrientationMethod::quaternion, s)));
    EXPECT_TRUE(heun_step(a4.af, in, OrientationMethod::quaternion, false, dt_s, s));
  }
  return out;
}

// omega_n and zeta of an eigenvalue agree with those of the mode named within 3 %
void expect_agrees(const std::vector<Mode>& modes, const std::string& name,
                   std::complex<double> flown) {
  const auto m =
      std::find_if(modes.begin(), modes.end(), [&](const Mode& x) { return x.name == name; });
  ASSERT_NE(m, modes.end()) << name;
  const ModeFigures f = mode_figures(flown);
  constexpr double kAgreement = 0.03;
  EXPECT_NEAR(*f.omega_n_radps / *m->figures.omega_n_radps, 1, kAgreement) << name;
  EXPECT_NEAR(*f.zeta / *m->figures.zeta, 1, kAgreement) << name;
}

TEST(LinearModel, ShortPeriodOfAFlownElevatorDoubletMatchesTheEigenvalue) {
  const A4 a4;
  const std::vector<Mode> modes = analyse_modes(a4.af, a4.trim).modes;
  constexpr double kDtS = 1e-3;
  const std::vector<double> q =
      fly_response(a4, kLelevator, 0.005, true, 5, kDtS,
                   [](const State& s, const Evaluation&) { return s.body_rates_rps[1]; });
  // the free response: extrema of q after the doublet has ended
  const std::vector<Extremum> e = extrema(q, kDtS, 1.2);
  ASSERT_GE(e.size(), 3u);
  expect_agrees(modes, "short period", eigenvalue_from(e, 0));
  expect_agrees(modes, "short period", eigenvalue_from(e, 1));
}

TEST(LinearModel, DutchRollOfAFlownRudderPulseMatchesTheEigenvalue) {
  const A4 a4;
  const std::vector<Mode> modes = analyse_modes(a4.af, a4.trim).modes;
  constexpr double kDtS = 1e-3;
  const std::vector<double> beta =
      fly_response(a4, kLrudder, 0.01, false, 8, kDtS,
                   [](const State&, const Evaluation& ev) { return ev.beta_rad; });
  // the rate of beta, free of the slow spiral's offset, after the pulse and once the roll mode
  // (time constant 0.5 s) has died away
  std::vector<double> beta_rate(beta.size(), 0.0);
  for (std::size_t i = 1; i + 1 < beta.size(); ++i) {
    beta_rate[i] = (beta[i + 1] - beta[i - 1]) / (2 * kDtS);
  }
  const std::vector<Extremum> e = extrema(beta_rate, kDtS, 3);
  ASSERT_GE(e.size(), 5u);
  expect_agrees(modes, "dutch roll", eigenvalue_from(e, 1));
  expect_agrees(modes, "dutch roll", eigenvalue_from(e, 3));
}

TEST(LinearModel, ModeFiguresOfKnownEigenvalues) {
  const ModeFigures pair = mode_figures({-1, 2});
  EXPECT_DOUBLE_EQ(*pair.omega_n_radps, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(*pair.zeta, 1 / std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(*pair.period_s, std::numbers::pi);
  EXPECT_DOUBLE_EQ(*pair.time_constant_s, 1);
  EXPECT_DOUBLE_EQ(*pair.time_to_half_s, std::log(2.0));
  EXPECT_FALSE(pair.time_to_double_s);

  const ModeFigures unstable = mode_figures({0.1, 0});
  EXPECT_FALSE(unstable.omega_n_radps);
  EXPECT_FALSE(unstable.zeta);
  EXPECT_FALSE(unstable.period_s);
  EXPECT_DOUBLE_EQ(*unstable.time_constant_s, 10);
  EXPECT_DOUBLE_EQ(*unstable.time_to_double_s, 10 * std::log(2.0));
  EXPECT_FALSE(unstable.time_to_half_s);

  const ModeFigures neutral = mode_figures({0, 0});
  EXPECT_FALSE(neutral.time_constant_s || neutral.time_to_half_s || neutral.time_to_double_s);
}

TEST(LinearModel, SimulateGivesTheExactStepResponse) {
  // x0'' = -w^2 x0 + u (states 0 and 1), x2' = -k x2 + u: from rest under u = 1,
  // x0 = (1 - cos(w t)) / w^2 and x2 = (1 - exp(-k t)) / k at every sample, whatever dt
  constexpr double w = 2.0, k = 0.5, dt = 0.25;
  LinearModel m;
  m.a(0, 1) = 1;
  m.a(1, 0) = -w * w;
  m.a(2, 2) = -k;
  m.b(1, 0) = 1;
  m.b(2, 0) = 1;
  const std::vector<InputVector> du(40, InputVector::UnitX());
  const std::vector<StateVector> x = simulate(m, du, dt);
  ASSERT_EQ(x.size(), du.size() + 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    EXPECT_NEAR(x[i][0], (1 - std::cos(w * t)) / (w * w), 1e-12) << t;
    EXPECT_NEAR(x[i][2], (1 - std::exp(-k * t)) / k, 1e-12) << t;
  }
}

}  // namespace
}  // namespace disnode::dyn
