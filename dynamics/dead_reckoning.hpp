#pragma once
// The nine DIS dead-reckoning algorithms (IEEE 1278.1 annex E; spec/dis.md), exact, in double.
//
// Frames. "World" is ECEF, DIS's world coordinates (the maths holds in any Cartesian frame held
// fixed), and names say `ecef`; the node converts to its local NED plane only for drawing. A
// vector in the algorithm's own axes (ECEF for the W algorithms, body for the B ones) says
// `dr_axes`. "Body" is x nose, y right wing, z belly. An orientation q
// is an Eigen::Quaterniond (scalar first) taking body vectors to ECEF vectors; R0 = C(q0)^T is
// the world-to-body matrix of dis.md. omega is the body angular velocity (rad/s about body axes).
//
// Rotation over dt: q(dt) = q0 * (cos(beta/2), omega_hat sin(beta/2)), beta = |omega| dt, which
// equals R(dt) = DR * R0. The removable singularities of DR, R1, R2 at omega -> 0 are taken by
// Taylor series below kDrSeriesSwitch (in beta), so every function is smooth through omega = 0.
//
// Body-axis acceleration (RVB, FVB): the rate of change of the body-axis velocity components as
// seen in the body frame, d(v_b)/dt, NOT the inertial acceleration in body axes (which is
// d(v_b)/dt + omega x v_b). A steady turn has a_b = 0. See docs/dead-reckoning.md.

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/fast_atan2.hpp"

namespace disnode::dyn {

// The nine DIS dead-reckoning algorithms, numbered as on the wire.
enum class DrAlgorithm : std::uint8_t {
  static_ = 1,  // no motion
  fpw = 2,      // fixed orientation, constant velocity, world frame
  rpw = 3,      // rotating, constant velocity, world frame
  rvw = 4,      // rotating, constant acceleration, world frame
  fvw = 5,      // fixed, constant acceleration, world frame
  fpb = 6,      // fixed, constant velocity, body frame
  rpb = 7,      // rotating, constant velocity, body frame
  rvb = 8,      // rotating, constant acceleration, body frame
  fvb = 9,      // fixed, constant acceleration, body frame
};

// Every algorithm, in wire order: to_string() names each.
inline constexpr std::array<DrAlgorithm, 9> kDrAlgorithms = {
    DrAlgorithm::static_, DrAlgorithm::fpw, DrAlgorithm::rpw, DrAlgorithm::rvw, DrAlgorithm::fvw,
    DrAlgorithm::fpb,     DrAlgorithm::rpb, DrAlgorithm::rvb, DrAlgorithm::fvb};

// Below this beta = |omega| dt (rad) the DR coefficients come from their Taylor series.
inline constexpr double kDrSeriesSwitch = 0.5;

// The algorithm's name as the standard writes it: "STATIC", "FPW", ... "FVB".
const char* to_string(DrAlgorithm algorithm);

// True for the algorithms whose orientation rotates (RPW, RVW, RPB, RVB).
bool rotates(DrAlgorithm algorithm);
// True for the algorithms that take velocity and acceleration in body axes (FPB..FVB).
bool uses_body_axes(DrAlgorithm algorithm);
// True for the algorithms that extrapolate with acceleration (RVW, FVW, RVB, FVB).
bool uses_acceleration(DrAlgorithm algorithm);

// What an Entity State PDU reports for dead reckoning, in double, in the frames its algorithm
// uses: velocity and acceleration in world axes for the W algorithms, body axes for the B ones.
struct DrKinematics {
  DrAlgorithm algorithm = DrAlgorithm::fpw;
  Eigen::Vector3d location_ecef_m = Eigen::Vector3d::Zero();  // P0
  // in the algorithm's axes: V0 and A0 in ECEF (W algorithms), or v_b and a_b = d(v_b)/dt in
  // body axes (B algorithms)
  Eigen::Vector3d velocity_dr_axes_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_dr_axes_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // q0, body to ECEF
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();         // omega, body axes
};

// A dead-reckoned location and orientation.
struct DrPose {
  Eigen::Vector3d location_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body to ECEF
};

// The DR matrix of dis.md: the world-to-body matrix propagates as R(dt) = DR * R0.
Eigen::Matrix3d dr_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s);

// R1 = integral over [0, dt] of exp(Omega tau): body displacement per unit constant body velocity.
Eigen::Matrix3d r1_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s);

// R2 = integral over [0, dt] of exp(Omega tau) tau: body displacement per unit body acceleration.
Eigen::Matrix3d r2_matrix(const Eigen::Vector3d& body_rates_rps, double dt_s);

// The body-frame rotation over dt at constant body rates: (cos(beta/2), omega_hat sin(beta/2)).
Eigen::Quaterniond rotation_increment(const Eigen::Vector3d& body_rates_rps, double dt_s);

// The displacement of the W algorithms t_s after the report: V t + A t^2 / 2.
inline Eigen::Vector3d ecef_displacement(const Eigen::Vector3d& velocity_ecef_mps,
                                         const Eigen::Vector3d& acceleration_ecef_mps2,
                                         double t_s) {
  return t_s * velocity_ecef_mps + (0.5 * t_s * t_s) * acceleration_ecef_mps2;
}

// The exact dead-reckoned pose dt_s after the report (any dt, negative included).
DrPose dead_reckon(const DrKinematics& sent, double dt_s);

// dead_reckon() of one report at many times: what does not depend on dt (the normalized
// orientation, |omega|, the acceleration the algorithm uses) is worked out once. pose(dt) is
// dead_reckon(sent, dt) bit for bit; the sender's send rules evaluate it every frame.
class DrReckoner {
 public:
  DrReckoner() = default;
  explicit DrReckoner(const DrKinematics& sent);

  DrPose pose(double dt_s) const {
    // FPW and FVW, which the send rules evaluate most, here; the others out of line
    if (fixed_world_) {
      return {location_ecef_m_ + ecef_displacement(velocity_mps_, acceleration_mps2_, dt_s),
              orientation_};
    }
    return pose_of_any(dt_s);
  }

 private:
  // pose() of any algorithm
  DrPose pose_of_any(double dt_s) const;

  DrAlgorithm algorithm_ = DrAlgorithm::static_;
  bool fixed_world_ = false;  // FPW or FVW
  Eigen::Vector3d location_ecef_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps_ = Eigen::Vector3d::Zero();
  // zero unless the algorithm uses it
  Eigen::Vector3d acceleration_mps2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d body_rates_rps_ = Eigen::Vector3d::Zero();
  double rate_rps_ = 0;  // |omega|
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
};

// Distance between two locations, the position error of the DR thresholds.
inline double position_error_m(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m) {
  return (a_m - b_m).norm();
}

// The angle 2 atan2(y, x) of a rotation whose quaternion has a vector part of norm y and a
// scalar part of magnitude x, given short_form = 2 atan_reduced(y / x): under 45 degrees (nearly
// always) that is the angle, bit for bit the branch fast_atan2 would take; larger angles, and
// x = 0, go to fast_atan2. `disnode sweep` works out short_form for two entities at a time.
inline double rotation_angle_rad(double y, double x, double short_form) {
  return x > 0 && y <= kTanPi8 * x ? short_form : 2.0 * fast_atan2(y, x);
}

// Rotation angle between two orientations, 2 acos(|qa . qb|) in [0, pi], evaluated as
// 2 atan2(|vec(qa* qb)|, |w(qa* qb)|), which is the same angle but stays accurate near 0
// (fast_atan2: `disnode sweep` measures it for every aircraft every frame).
inline double orientation_error_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // w(a* b) = a . b; |.| because q and -q are the same rotation
  const Eigen::Quaterniond d = a.conjugate() * b;
  const double y = d.vec().norm(), x = std::abs(d.w());
  return rotation_angle_rad(y, x, 2.0 * atan_reduced(y / x));
}

// One remote entity dead-reckoned frame by frame at a fixed frame step. reset() (one call per
// received PDU, trigonometry allowed) precomputes the per-frame rotation increment dq and the
// body-axis position step; advance() then costs one quaternion product, one vector rotation and
// a few additions, no trigonometry. The track stays within rounding of dead_reckon().
class DrTrack {
 public:
  // Restarts from a report; the first pose is first_offset_s after the report's time (a late PDU
  // or a frame not aligned with it), and each advance() moves on by frame_step_s.
  void reset(const DrKinematics& sent, double frame_step_s, double first_offset_s = 0.0);

  // Moves the track on by one frame step.
  void advance() {
    // position over [t, t + h]: world steps for W algorithms, rotating body steps for B ones
    const Eigen::Vector3d step = step_base_ + elapsed_s_ * step_rate_;
    if (path_ == Path::world) {
      displacement_ecef_m_ += step;
    } else if (path_ == Path::body) {
      displacement_ecef_m_ += path_orientation_ * step;
    }

    // orientation: q <- q * dq in the rotating frame (R algorithms, B paths); nothing reads it
    // for the others
    if (turns_) path_orientation_ *= step_rotation_;
    elapsed_s_ += frame_step_s_;
  }

  // Dead-reckoned location now.
  Eigen::Vector3d location_ecef_m() const { return sent_location_ecef_m_ + displacement_ecef_m_; }
  // Dead-reckoned orientation now (body to ECEF); the reported one for the fixed algorithms.
  const Eigen::Quaterniond& orientation() const {
    return rotating_ ? path_orientation_ : sent_orientation_;
  }
  // Time since the report.
  double elapsed_s() const { return elapsed_s_; }
  // The frame step reset() was given.
  double frame_step_s() const { return frame_step_s_; }

 private:
  enum class Path : std::uint8_t { none, world, body };

  // per-frame state
  Eigen::Vector3d displacement_ecef_m_ = Eigen::Vector3d::Zero();
  double elapsed_s_ = 0;
  Eigen::Quaterniond path_orientation_ = Eigen::Quaterniond::Identity();

  // constants of the current report
  Eigen::Quaterniond step_rotation_ = Eigen::Quaterniond::Identity();  // dq over one frame
  Eigen::Vector3d step_base_ = Eigen::Vector3d::Zero();  // step over [t, t+h] is base + t * rate
  Eigen::Vector3d step_rate_ = Eigen::Vector3d::Zero();
  double frame_step_s_ = 0;
  Path path_ = Path::none;
  bool rotating_ = false;
  bool turns_ = false;  // path_orientation_ moves
  Eigen::Vector3d sent_location_ecef_m_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond sent_orientation_ = Eigen::Quaterniond::Identity();
};

}  // namespace disnode::dyn
