#include "dynamics/dead_reckoning.hpp"

#include <array>
#include <cmath>

namespace disnode::dyn {

namespace {

// Taylor coefficients of the DR functions of beta: c[k] multiplies beta^(2k)
constexpr int kSeriesTerms = 10;
using Series = std::array<double, kSeriesTerms>;

constexpr double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

constexpr double alternating(int k) {
  return k % 2 == 0 ? 1.0 : -1.0;
}

// sin(b)/b
constexpr Series kSinc = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) c[k] = alternating(k) / factorial(2 * k + 1);
  return c;
}();

// (1 - cos b)/b^2
constexpr Series kVersine = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) c[k] = alternating(k) / factorial(2 * k + 2);
  return c;
}();

// (b - sin b)/b^3
constexpr Series kR1Axial = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) c[k] = alternating(k) / factorial(2 * k + 3);
  return c;
}();

// (b^2/2 + 1 - cos b - b sin b)/b^4: the b^(2m) term of the numerator is (-1)^m (2m-1)/(2m)!
constexpr Series kR2Axial = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) {
    const int m = k + 2;
    c[k] = alternating(m) * (2 * m - 1) / factorial(2 * m);
  }
  return c;
}();

// (cos b + b sin b - 1)/b^2: the b^(2m) term of the numerator is (-1)^(m+1) (2m-1)/(2m)!
constexpr Series kR2Identity = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) {
    const int m = k + 1;
    c[k] = alternating(m + 1) * (2 * m - 1) / factorial(2 * m);
  }
  return c;
}();

// (sin b - b cos b)/b^3: the b^(2n+1) term of the numerator is (-1)^(n+1) 2n/(2n+1)!
constexpr Series kR2Skew = [] {
  Series c{};
  for (int k = 0; k < kSeriesTerms; ++k) {
    const int n = k + 1;
    c[k] = alternating(n + 1) * (2 * n) / factorial(2 * n + 1);
  }
  return c;
}();

double horner(const Series& c, double x) {
  double value = c[kSeriesTerms - 1];
  for (int k = kSeriesTerms - 2; k >= 0; --k) value = value * x + c[k];
  return value;
}

// The scalar factors of DR, R1, R2 as functions of beta, each free of 1/|omega|: with t = dt,
//   DR = t^2 versine ww' + cos_beta I - t sinc Omega
//   R1 = t^3 r1_axial ww' + t sinc I + t^2 versine Omega
//   R2 = t^4 r2_axial ww' + t^2 r2_identity I + t^3 r2_skew Omega
struct DrCoefficients {
  double cos_beta, sinc, versine, r1_axial, r2_axial, r2_identity, r2_skew;
};

DrCoefficients coefficients(double beta) {
  const double b = std::abs(beta);  // every factor is even in beta
  const double c = std::cos(b);

  // near 0 the closed forms cancel: use the series
  if (b < kDrSeriesSwitch) {
    const double x = b * b;
    return {c,
            horner(kSinc, x),
            horner(kVersine, x),
            horner(kR1Axial, x),
            horner(kR2Axial, x),
            horner(kR2Identity, x),
            horner(kR2Skew, x)};
  }
  const double s = std::sin(b);
  const double b2 = b * b, b3 = b2 * b;
  return {c,
          s / b,
          (1.0 - c) / b2,
          (b - s) / b3,
          (0.5 * b2 + 1.0 - c - b * s) / (b2 * b2),
          (c + b * s - 1.0) / b2,
          (s - b * c) / b3};
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(),  //
      w.z(), 0.0, -w.x(),   //
      -w.y(), w.x(), 0.0;
  return m;
}

Eigen::Matrix3d r1_from(const DrCoefficients& k, const Eigen::Vector3d& w, double t) {
  return (t * t * t * k.r1_axial) * (w * w.transpose()) +
         (t * k.sinc) * Eigen::Matrix3d::Identity() + (t * t * k.versine) * skew(w);
}

Eigen::Matrix3d r2_from(const DrCoefficients& k, const Eigen::Vector3d& w, double t) {
  const double t2 = t * t;
  return (t2 * t2 * k.r2_axial) * (w * w.transpose()) +
         (t2 * k.r2_identity) * Eigen::Matrix3d::Identity() + (t2 * t * k.r2_skew) * skew(w);
}

// displacement in the reported body axes: R1 v_b + R2 a_b (w_norm = |w|)
Eigen::Vector3d body_displacement(const Eigen::Vector3d& w, double w_norm, double t,
                                  const Eigen::Vector3d& v_b, const Eigen::Vector3d& a_b) {
  const DrCoefficients k = coefficients(w_norm * t);
  return r1_from(k, w, t) * v_b + r2_from(k, w, t) * a_b;
}

Eigen::Vector3d reported_acceleration(const DrKinematics& sent) {
  return uses_acceleration(sent.algorithm) ? sent.acceleration_dr_axes_mps2
                                           : Eigen::Vector3d::Zero();
}

// rotation_increment() with |omega| given
Eigen::Quaterniond rotation_increment(const Eigen::Vector3d& body_rates_rps, double rate_rps,
                                      double dt_s) {
  // the exact solution of q_dot = q (0, omega)/2 (8.11) for constant omega:
  // (cos(beta/2), omega dt/2 * sinc(beta/2)), omega_hat sin(beta/2) without dividing by |omega|
  const double half_beta = 0.5 * rate_rps * dt_s;
  const DrCoefficients k = coefficients(half_beta);
  const Eigen::Vector3d vec = (0.5 * dt_s * k.sinc) * body_rates_rps;
  return Eigen::Quaterniond(k.cos_beta, vec.x(), vec.y(), vec.z());
}

}  // namespace

const char* to_string(DrAlgorithm algorithm) {
  switch (algorithm) {
    case DrAlgorithm::static_:
      return "STATIC";
    case DrAlgorithm::fpw:
      return "FPW";
    case DrAlgorithm::rpw:
      return "RPW";
    case DrAlgorithm::rvw:
      return "RVW";
    case DrAlgorithm::fvw:
      return "FVW";
    case DrAlgorithm::fpb:
      return "FPB";
    case DrAlgorithm::rpb:
      return "RPB";
    case DrAlgorithm::rvb:
      return "RVB";
    case DrAlgorithm::fvb:
      return "FVB";
  }
  return "unknown";
}

bool rotates(DrAlgorithm algorithm) {
  switch (algorithm) {
    case DrAlgorithm::rpw:
    case DrAlgorithm::rvw:
    case DrAlgorithm::rpb:
    case DrAlgorithm::rvb:
      return true;
    default:
      return false;
  }
}

bool uses_body_axes(DrAlgorithm algorithm) {
  switch (algorithm) {
    case DrAlgorithm::fpb:
    case DrAlgorithm::rpb:
    case DrAlgorithm::rvb:
    case DrAlgorithm::fvb:
      return true;
    default:
      return false;
  }
}

bool uses_acceleration(DrAlgorithm algorithm) {
  switch (algorithm) {
    case DrAlgorithm::rvw:
    case DrAlgorithm::fvw:
    case DrAlgorithm::rvb:
    case DrAlgorithm::fvb:
      return true;
    default:
      return false;
  }
}

Eigen::Matrix3d dr_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s) {
  const Eigen::Vector3d& w = body_rates_rps;
  const DrCoefficients k = coefficients(w.norm() * dt_s);
  return (dt_s * dt_s * k.versine) * (w * w.transpose()) +
         k.cos_beta * Eigen::Matrix3d::Identity() - (dt_s * k.sinc) * skew(w);
}

Eigen::Matrix3d r1_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s) {
  return r1_from(coefficients(body_rates_rps.norm() * dt_s), body_rates_rps, dt_s);
}

Eigen::Matrix3d r2_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s) {
  return r2_from(coefficients(body_rates_rps.norm() * dt_s), body_rates_rps, dt_s);
}

Eigen::Quaterniond rotation_increment(const Eigen::Vector3d& body_rates_rps, double dt_s) {
  return rotation_increment(body_rates_rps, body_rates_rps.norm(), dt_s);
}

DrReckoner::DrReckoner(const DrKinematics& sent)
    : algorithm_(sent.algorithm),
      fixed_world_(sent.algorithm == DrAlgorithm::fpw || sent.algorithm == DrAlgorithm::fvw),
      location_ecef_m_(sent.location_ecef_m),
      velocity_mps_(sent.velocity_dr_axes_mps),
      acceleration_mps2_(reported_acceleration(sent)),
      body_rates_rps_(sent.body_rates_rps),
      rate_rps_(sent.body_rates_rps.norm()),
      orientation_(sent.orientation.normalized()) {}

DrPose DrReckoner::pose_of_any(double dt_s) const {
  const Eigen::Quaterniond& q0 = orientation_;
  const Eigen::Vector3d& w = body_rates_rps_;

  // position: world polynomial (W), rotating body axes (B), or none (static)
  DrPose pose{location_ecef_m_, q0};
  if (algorithm_ == DrAlgorithm::static_) return pose;
  if (uses_body_axes(algorithm_)) {
    pose.location_ecef_m +=
        q0 * body_displacement(w, rate_rps_, dt_s, velocity_mps_, acceleration_mps2_);
  } else {
    pose.location_ecef_m += ecef_displacement(velocity_mps_, acceleration_mps2_, dt_s);
  }

  // orientation: q0 * dq(dt) for the rotating algorithms
  if (rotates(algorithm_)) pose.orientation = q0 * rotation_increment(w, rate_rps_, dt_s);
  return pose;
}

DrPose dead_reckon(const DrKinematics& sent, double dt_s) {
  return DrReckoner(sent).pose(dt_s);
}

void DrTrack::reset(const DrKinematics& sent, double frame_step_s, double first_offset_s) {
  const Eigen::Quaterniond q0 = sent.orientation.normalized();
  const Eigen::Vector3d& w = sent.body_rates_rps;
  const Eigen::Vector3d& v = sent.velocity_dr_axes_mps;
  const Eigen::Vector3d a = reported_acceleration(sent);
  const double h = frame_step_s, t0 = first_offset_s;

  sent_location_ecef_m_ = sent.location_ecef_m;
  sent_orientation_ = q0;
  frame_step_s_ = h;
  elapsed_s_ = t0;
  rotating_ = rotates(sent.algorithm);

  // the rotating frame: what the orientation of R algorithms and the path of B algorithms follow
  turns_ = rotating_ || uses_body_axes(sent.algorithm);
  step_rotation_ = turns_ ? rotation_increment(w, h) : Eigen::Quaterniond::Identity();
  path_orientation_ = turns_ ? q0 * rotation_increment(w, t0) : q0;

  // static: nothing moves
  if (sent.algorithm == DrAlgorithm::static_) {
    path_ = Path::none;
    displacement_ecef_m_.setZero();
    step_base_.setZero();
    step_rate_.setZero();
    return;
  }

  // B: the step over [t, t+h] is C(t) (R1(h) v_b(t) + R2(h) a_b), v_b(t) = v_b + a_b t
  if (uses_body_axes(sent.algorithm)) {
    path_ = Path::body;
    const DrCoefficients k = coefficients(w.norm() * h);
    const Eigen::Matrix3d r1 = r1_from(k, w, h);
    step_base_ = r1 * v + r2_from(k, w, h) * a;
    step_rate_ = r1 * a;
    displacement_ecef_m_ = q0 * body_displacement(w, w.norm(), t0, v, a);
    return;
  }

  // W: the step over [t, t+h] is (V h + A h^2/2) + t (A h)
  path_ = Path::world;
  step_base_ = ecef_displacement(v, a, h);
  step_rate_ = h * a;
  displacement_ecef_m_ = ecef_displacement(v, a, t0);
}

}  // namespace disnode::dyn
