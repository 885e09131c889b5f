#pragma once
// The flight model linearised about a trim, x' = A x + B u in deviations from the trim, and its
// modes. A and B are central differences of evaluate() (dynamics/model.hpp), the derivative
// function the fleet integrates, with the air looked up at each altitude: alpha-dot terms,
// engine and atmosphere included, no second copy of the equations.
//
// State, deviations in SI units: u, w (m/s, body), q (rad/s), theta (rad), altitude (m, up),
// rpm, then v (m/s), p, r (rad/s), phi, psi (rad): the longitudinal set, then the
// lateral-directional one. The attitude rows are the Euler-angle kinematics (6.1)-(6.3), the
// attitude the quaternion method (8.12) carries in other coordinates. Inputs: elevator,
// aileron and rudder deflection (rad), throttle (0..1).
//
// Modes are named from their eigenvectors, with each component scaled to an angle: u / Vt,
// alpha = w / Vt, beta = v / Vt, rates over max(|lambda|, g / Vt), altitude times that rate over
// Vt (a flight path angle), rpm / max_rpm.

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/model.hpp"
#include "dynamics/trim.hpp"

namespace disnode::dyn {

// Indices of the linear model's state.
enum LinearState : int { kLu, kLw, kLq, kLtheta, kLaltitude, kLrpm, kLv, kLp, kLr, kLphi, kLpsi };
inline constexpr int kLinearStates = 11;
inline constexpr int kLongitudinalStates = 6;  // u .. rpm; v .. psi are lateral-directional

// Indices of the linear model's inputs.
enum LinearInput : int { kLelevator, kLaileron, kLrudder, kLthrottle };
inline constexpr int kLinearInputs = 4;

using StateVector = Eigen::Matrix<double, kLinearStates, 1>;
using InputVector = Eigen::Matrix<double, kLinearInputs, 1>;
using StateMatrix = Eigen::Matrix<double, kLinearStates, kLinearStates>;
using InputMatrix = Eigen::Matrix<double, kLinearStates, kLinearInputs>;

// Jacobians df/dx and df/du of rates f(x, u) at (x0, u0) by central differences, with step
// hx[j] in x[j] and hu[j] in u[j]. X and U are Eigen column vectors; f returns one like X.
template <class X, class U, class F>
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> central_differences(F f, const X& x0, const U& u0,
                                                                const X& hx, const U& hu) {
  Eigen::MatrixXd a(x0.size(), x0.size()), b(x0.size(), u0.size());
  for (Eigen::Index j = 0; j < x0.size(); ++j) {
    X lo = x0, hi = x0;
    lo[j] -= hx[j];
    hi[j] += hx[j];
    a.col(j) = (f(hi, u0) - f(lo, u0)) / (2 * hx[j]);
  }
  for (Eigen::Index j = 0; j < u0.size(); ++j) {
    U lo = u0, hi = u0;
    lo[j] -= hu[j];
    hi[j] += hu[j];
    b.col(j) = (f(x0, hi) - f(x0, lo)) / (2 * hu[j]);
  }
  return {a, b};
}

// Rates of the linear model's state (the deviations' derivatives) at deviations dx and du from
// a trim: evaluate() of the full model there.
StateVector deviation_rates(const Airframe& airframe, const Trim& trim, const StateVector& dx,
                            const InputVector& du);

// x' = A x + B u in deviations from a trim.
struct LinearModel {
  StateMatrix a = StateMatrix::Zero();
  InputMatrix b = InputMatrix::Zero();
};

// Relative difference step of linearise(): 1e-5 of Vt in the velocities, of 1 rad(/s) in the
// angles and rates, of 1 km in the altitude, of max_rpm in the rpm, of the limits in the
// deflections, of full throttle.
inline constexpr double kLinearStep = 1e-5;

// A and B of the model about a trim, by central differences with steps relative_step times the
// scales of kLinearStep.
LinearModel linearise(const Airframe& airframe, const Trim& trim,
                      double relative_step = kLinearStep);

// The figures of one mode from its eigenvalue (1/s); nullopt where one does not apply.
struct ModeFigures {
  std::optional<double> omega_n_radps, zeta, period_s;  // oscillatory modes only
  std::optional<double> time_constant_s;                // 1 / |Re|; none for a neutral mode
  std::optional<double> time_to_half_s, time_to_double_s;
};
ModeFigures mode_figures(std::complex<double> eigenvalue);

// One mode: its name, eigenvalue (of a pair, the one with positive imaginary part) and
// eigenvector (unit length in the angle-scaled components of this file's header).
struct Mode {
  std::string name;  // short period, phugoid, altitude, engine, dutch roll, roll, spiral, heading
  std::complex<double> eigenvalue;
  Eigen::Matrix<std::complex<double>, kLinearStates, 1> eigenvector;
  bool longitudinal = true;  // most of the eigenvector in u .. rpm
  ModeFigures figures;
};

// The names modes() gives, in the order it lists them.
inline constexpr const char* kModeNames[] = {"short period", "phugoid", "altitude", "engine",
                                             "dutch roll",   "roll",    "spiral",   "heading"};

// Linearisation and modes of an airframe about a trim.
struct ModeAnalysis {
  LinearModel model;
  std::vector<Mode> modes;  // in the order of kModeNames, by name
  // largest change of an eigenvalue when the difference step is halved, relative to
  // max(|lambda|, 1e-3 / s): how well the linearisation has converged in the step
  double step_change = 0;
  // largest change of an eigenvalue when the longitudinal and lateral-directional sets are
  // solved apart (the coupling blocks of A dropped), relative as above
  double coupling = 0;
};

// Linearises about a trim (steps kLinearStep and half that) and names the modes of A.
ModeAnalysis analyse_modes(const Airframe& airframe, const Trim& trim);

// Response of a linear model from zero deviation to inputs held over each interval of dt_s
// (zero-order hold, exact through the matrix exponential): the state at times 0, dt, 2 dt, ...
// for du[0], du[1], ... applied in turn (one more state than inputs).
std::vector<StateVector> simulate(const LinearModel& model, const std::vector<InputVector>& du,
                                  double dt_s);

}  // namespace disnode::dyn
