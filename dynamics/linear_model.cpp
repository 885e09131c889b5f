#include "dynamics/linear_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

namespace disnode::dyn {
namespace {

using ComplexVector = Eigen::Matrix<std::complex<double>, kLinearStates, 1>;
// one solver of dynamic size for the whole matrix and its blocks: each fixed size would be a
// template instance of its own, and together they made this the slowest file to compile
using Solver = Eigen::EigenSolver<Eigen::MatrixXd>;

// an eigenvalue whose modulus is below this (1/s) is neutral: no time constant
constexpr double kNeutralRps = 1e-9;
// the largest other component of the heading mode's angle-scaled eigenvector
constexpr double kPureHeading = 1e-8;
// the floor of |lambda| (1/s) in the relative eigenvalue changes of ModeAnalysis
constexpr double kEigenvalueFloorRps = 1e-3;

// the scales (state, input) that kLinearStep is relative to
std::pair<StateVector, InputVector> step_scales(const Airframe& af, const Trim& trim) {
  const double v = trim.state.velocity_body_mps.norm();
  StateVector x;
  x << v, v, 1, 1, 1000, af.max_rpm, v, 1, 1, 1, 1;
  auto limit = [](double rad) { return rad > 0 ? rad : 1.0; };
  InputVector u;
  u << limit(af.elevator_limit_rad), limit(af.aileron_limit_rad), limit(af.rudder_limit_rad), 1;
  return {x, u};
}

// largest change from each eigenvalue of a to the nearest of b, relative to max(|lambda|, floor)
double eigenvalue_change(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double nearest = (b.array() - a[i]).abs().minCoeff();
    worst = std::max(worst, nearest / std::max(std::abs(a[i]), kEigenvalueFloorRps));
  }
  return worst;
}

// the eigenvalues of A with its longitudinal and lateral-directional sets solved apart
Eigen::VectorXcd split_eigenvalues(const StateMatrix& a) {
  constexpr int lon = kLongitudinalStates, lat = kLinearStates - kLongitudinalStates;
  Eigen::VectorXcd all(kLinearStates);
  all.head<lon>() = Solver(a.topLeftCorner<lon, lon>(), false).eigenvalues();
  all.tail<lat>() = Solver(a.bottomRightCorner<lat, lat>(), false).eigenvalues();
  return all;
}

// an eigenvector scaled to angles (this file's header), unit length
ComplexVector angle_scaled(const ComplexVector& vector, std::complex<double> eigenvalue,
                           double airspeed_mps, double max_rpm) {
  const double rate = std::max(std::abs(eigenvalue), kGravityMps2 / airspeed_mps);
  StateVector scale;
  scale << 1 / airspeed_mps, 1 / airspeed_mps, 1 / rate, 1, rate / airspeed_mps, 1 / max_rpm,
      1 / airspeed_mps, 1 / rate, 1 / rate, 1, 1;
  const ComplexVector scaled = vector.cwiseProduct(scale.cast<std::complex<double>>());
  return scaled / scaled.norm();
}

// the name of a mode from its angle-scaled eigenvector
std::string name_of(const ComplexVector& v, std::complex<double> eigenvalue, bool longitudinal) {
  const StateVector m = v.cwiseAbs();
  const bool oscillatory = std::abs(eigenvalue.imag()) > kNeutralRps;
  if (longitudinal) {
    // short period: alpha (and q) over speed; phugoid: speed (and theta) over alpha; the real
    // modes of altitude and engine are mostly that
    Eigen::Index largest = 0;
    m.head<kLongitudinalStates>().maxCoeff(&largest);
    if (!oscillatory && largest == kLrpm) return "engine";
    if (!oscillatory && largest == kLaltitude) return "altitude";
    return m[kLw] > m[kLu] ? "short period" : "phugoid";
  }
  // dutch roll oscillates; roll is more bank than heading, spiral more heading than bank, and
  // heading is nothing but heading (nothing depends on psi: its column of A is 0), while a
  // spiral's bank, however slow it is, is |lambda| V / g of its heading
  if (oscillatory) return "dutch roll";
  StateVector others = m;
  others[kLpsi] = 0;
  if (others.maxCoeff() < kPureHeading) return "heading";
  return m[kLphi] > m[kLpsi] ? "roll" : "spiral";
}

}  // namespace

StateVector deviation_rates(const Airframe& af, const Trim& trim, const StateVector& dx,
                            const InputVector& du) {
  // the full state and inputs at these deviations
  State s = trim.state;
  s.velocity_body_mps += Eigen::Vector3d{dx[kLu], dx[kLv], dx[kLw]};
  s.body_rates_rps += Eigen::Vector3d{dx[kLp], dx[kLq], dx[kLr]};
  s.euler.psi_rad += dx[kLpsi];
  s.euler.theta_rad += dx[kLtheta];
  s.euler.phi_rad += dx[kLphi];
  s.attitude = quaternion_from_euler(s.euler);
  s.position_ned_m[2] -= dx[kLaltitude];
  s.rpm += dx[kLrpm];
  const double altitude_m = -s.position_ned_m[2];
  FrameInputs in;
  set_air(af, altitude_m, in);
  set_deflections(af, trim.elevator_rad + du[kLelevator], du[kLaileron], du[kLrudder], in);
  in.rpm_desired = (trim.controls.throttle + du[kLthrottle]) * af.max_rpm;  // (11.1)

  // the model's rates, in the linear model's variables
  const State r = evaluate(af, in, OrientationMethod::euler, s).rate;
  StateVector rate;
  rate << r.velocity_body_mps[0], r.velocity_body_mps[2], r.body_rates_rps[1], r.euler.theta_rad,
      -r.position_ned_m[2], r.rpm, r.velocity_body_mps[1], r.body_rates_rps[0], r.body_rates_rps[2],
      r.euler.phi_rad, r.euler.psi_rad;
  return rate;
}

LinearModel linearise(const Airframe& af, const Trim& trim, double relative_step) {
  const auto [x_scale, u_scale] = step_scales(af, trim);
  const auto rates = [&](const StateVector& dx, const InputVector& du) {
    return deviation_rates(af, trim, dx, du);
  };
  const auto [a, b] =
      central_differences(rates, StateVector::Zero().eval(), InputVector::Zero().eval(),
                          (relative_step * x_scale).eval(), (relative_step * u_scale).eval());
  return {a, b};
}

ModeFigures mode_figures(std::complex<double> eigenvalue) {
  ModeFigures f;
  const double sigma = eigenvalue.real(), omega_d = std::abs(eigenvalue.imag());
  if (omega_d > kNeutralRps) {
    f.omega_n_radps = std::abs(eigenvalue);
    f.zeta = -sigma / std::abs(eigenvalue);
    f.period_s = 2 * std::numbers::pi / omega_d;
  }
  if (std::abs(sigma) > kNeutralRps) {
    f.time_constant_s = 1 / std::abs(sigma);
    (sigma < 0 ? f.time_to_half_s : f.time_to_double_s) = std::numbers::ln2 / std::abs(sigma);
  }
  return f;
}

ModeAnalysis analyse_modes(const Airframe& af, const Trim& trim) {
  ModeAnalysis out;
  out.model = linearise(af, trim);
  const Solver eigen(out.model.a);
  const Eigen::VectorXcd lambda = eigen.eigenvalues();

  // convergence in the step and the size of the coupling, on the eigenvalues
  const StateMatrix half_step = linearise(af, trim, kLinearStep / 2).a;
  out.step_change = eigenvalue_change(lambda, Solver(half_step, false).eigenvalues());
  out.coupling = eigenvalue_change(lambda, split_eigenvalues(out.model.a));

  // one mode per real eigenvalue and per pair, named from its eigenvector
  const double airspeed_mps = trim.state.velocity_body_mps.norm();
  for (int i = 0; i < kLinearStates; ++i) {
    if (lambda[i].imag() < -kNeutralRps) continue;
    Mode m;
    m.eigenvalue = {lambda[i].real(),
                    std::abs(lambda[i].imag()) > kNeutralRps ? lambda[i].imag() : 0};
    m.eigenvector = angle_scaled(eigen.eigenvectors().col(i), lambda[i], airspeed_mps, af.max_rpm);
    m.longitudinal = m.eigenvector.head<kLongitudinalStates>().squaredNorm() > 0.5;
    m.name = name_of(m.eigenvector, m.eigenvalue, m.longitudinal);
    m.figures = mode_figures(m.eigenvalue);
    out.modes.push_back(m);
  }
  const auto rank = [](const Mode& m) {
    return std::find_if(std::begin(kModeNames), std::end(kModeNames),
                        [&](const char* name) { return m.name == name; }) -
           std::begin(kModeNames);
  };
  std::stable_sort(out.modes.begin(), out.modes.end(),
                   [&](const Mode& a, const Mode& b) { return rank(a) < rank(b); });
  return out;
}

std::vector<StateVector> simulate(const LinearModel& model, const std::vector<InputVector>& du,
                                  double dt_s) {
  // zero-order hold: exp([A B; 0 0] dt) = [Phi Gamma; 0 I]
  constexpr int n = kLinearStates, m = kLinearInputs;
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner<n, n>() = model.a * dt_s;
  augmented.topRightCorner<n, m>() = model.b * dt_s;
  const Eigen::MatrixXd transition = augmented.exp();
  const StateMatrix phi = transition.topLeftCorner<n, n>();
  const InputMatrix gamma = transition.topRightCorner<n, m>();

  std::vector<StateVector> x{StateVector::Zero()};
  x.reserve(du.size() + 1);
  for (const InputVector& u : du) x.push_back(phi * x.back() + gamma * u);
  return x;
}

}  // namespace disnode::dyn
