#pragma once
// When a node sends an Entity State PDU for one of its aircraft (IEEE 1278.1 send rules plus the
// NPSNET rule of sending on a change of angular rate). Any rule whose value is 0 is switched off.
//
// The sender runs the same dead reckoning as its receivers (dead_reckon() from what it last
// sent) and compares it with the truth every frame. Frames: "world" as in dead_reckoning.hpp
// (ECEF on the wire), body rates about body axes, orientations body to ECEF.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dynamics/dead_reckoning.hpp"

namespace disnode::dyn {

// Send-rule settings; the defaults are the standard's (DRA_POS_THRSH_DFLT, DRA_ORIENT_THRSH_DFLT,
// the air-platform heartbeat).
struct SendPolicy {
  DrAlgorithm algorithm = DrAlgorithm::rvb;  // what the node announces and runs itself
  double position_threshold_m = 1.0;         // dead-reckoning position error
  double orientation_threshold_deg = 3.0;    // dead-reckoning orientation error
  double rate_change_threshold_dps = 1.0;    // change of any body rate since the last send
  double heartbeat_s = 5.0;                  // longest silence
  double fixed_rate_hz = 0.0;                // baseline: send at this rate regardless
};

// Why a PDU goes out (or none); when several rules fire in one frame, the first in this order.
enum class SendReason : std::uint8_t {
  none,
  initial,            // nothing sent yet
  position_error,     // dead-reckoned location off by more than position_threshold_m
  orientation_error,  // dead-reckoned orientation off by more than orientation_threshold_deg
  rate_change,        // a body rate changed by more than rate_change_threshold_dps
  heartbeat,          // heartbeat_s without a send
  fixed_rate,         // the fixed_rate_hz schedule
  cell_change,        // asked for now: the aircraft crossed into another area-of-interest cell
};

// SendReasons, none included.
inline constexpr std::size_t kSendReasonCount = 8;

// A short lowercase name of a reason, for logs.
const char* to_string(SendReason reason);

// The sender's truth about one aircraft at one frame.
struct EntityTruth {
  double time_s = 0;
  Eigen::Vector3d location_ecef_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ecef_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ecef_mps2 = Eigen::Vector3d::Zero();  // d(velocity_world)/dt
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();   // body to ECEF
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();
};

// World (inertial) acceleration of a body moving with body velocity v_b changing at d(v_b)/dt
// in a body frame turning at omega: C (d(v_b)/dt + omega x v_b).
Eigen::Vector3d world_acceleration(const Eigen::Quaterniond& body_to_world,
                                   const Eigen::Vector3d& velocity_body_mps,
                                   const Eigen::Vector3d& velocity_body_rate_mps2,
                                   const Eigen::Vector3d& body_rates_rps);

// What an ESPDU announcing `algorithm` carries for this truth: world velocity and acceleration
// for the W algorithms; for the B ones v_b = C^T v and a_b = d(v_b)/dt = C^T a - omega x v_b.
DrKinematics kinematics_for_pdu(const EntityTruth& truth, DrAlgorithm algorithm);

// Decides, frame by frame, when one aircraft's next ESPDU goes out. No allocation; its state is
// the last send and the fixed-rate schedule.
class SendScheduler {
 public:
  // A scheduler for the given rules.
  explicit SendScheduler(const SendPolicy& policy);

  // Checks the rules against this frame's truth; on a send, last_sent() becomes the PDU content.
  // With `now`, it sends whatever the rules say (SendReason::cell_change when none fires).
  SendReason update(const EntityTruth& truth, bool now = false);

  // The rule update() would send by at this truth (none: no send), changing nothing. Of the
  // truth it needs only these; the body rates are read only with the rate-change rule on.
  // Inline: `disnode sweep` asks it of every aircraft every frame.
  SendReason due(double time_s, const Eigen::Vector3d& location_ecef_m,
                 const Eigen::Quaterniond& orientation,
                 const Eigen::Vector3d& body_rates_rps) const;

  // Makes the first heartbeat after the initial PDU come early_s (in [0, heartbeat_s)) sooner,
  // to spread the heartbeats of aircraft that started together (`disnode sweep`'s
  // heartbeat_stagger); the heartbeats after it keep their period.
  void stagger_first_heartbeat(double early_s) { heartbeat_early_s_ = early_s; }

  // Undoes the send the last update() decided, which never reached the network (the kernel
  // refused it): the receivers still hold the report before it, so the next frame is judged
  // against that and the same rules send its state instead.
  void take_back();

  // Whether anything has been sent yet.
  bool has_sent() const { return has_sent_; }
  // What the last PDU carried (the frames policy().algorithm needs).
  const DrKinematics& last_sent() const { return sent_; }
  // Truth time of the last send.
  double last_send_time_s() const { return sent_time_s_; }
  // The rules.
  const SendPolicy& policy() const { return policy_; }

 private:
  // frame times are sums of frame steps: a due time counts as met within this
  static constexpr double kTimeTolS = 1e-9;
  // relative (position) and absolute (|cos|) half-width of the band where the exact tests decide
  static constexpr double kDecisionBand = 1e-9;

  // whether the fixed-rate schedule has a slot due at this time
  bool fixed_due(double time_s) const {
    return fixed_period_s_ > 0 && has_sent_ && time_s >= next_fixed_time_s_ - kTimeTolS;
  }
  // the dead-reckoning error over the threshold
  bool position_over(const Eigen::Vector3d& dr_m, const Eigen::Vector3d& truth_m) const;
  bool orientation_over(const Eigen::Quaterniond& dr, const Eigen::Quaterniond& truth) const;

  // what due() reads, first, in as few cache lines as may be
  SendPolicy policy_;
  double cos_half_orientation_threshold_ = 0;  // |qa . qb| below this: angle over the threshold
  // squared bounds outside which the squared forms decide (position_over, orientation_over)
  double position_over_sq_m2_ = 0, position_under_sq_m2_ = 0;
  double cos_half_over_sq_ = 0, cos_half_under_sq_ = 0;
  double rate_threshold_rps_ = 0;
  double fixed_period_s_ = 0;
  bool has_sent_ = false;
  double sent_time_s_ = 0;
  double next_fixed_time_s_ = 0;
  double heartbeat_early_s_ = 0;  // until the first send after the initial one
  DrReckoner reckoner_;           // of sent_

  DrKinematics sent_;

  // the state before the last send, for take_back()
  struct Before {
    bool has_sent = false;
    double time_s = 0, next_fixed_time_s = 0, heartbeat_early_s = 0;
    DrKinematics kinematics;
  } before_;
};

// The tests decide as the exact expressions after them do, bit for bit: the squared forms
// (no square root, no normalisation) settle every case outside a band of kDecisionBand around
// the threshold, far wider than their rounding; inside it, and for NaN, the exact one decides.
inline bool SendScheduler::position_over(const Eigen::Vector3d& dr_m,
                                         const Eigen::Vector3d& truth_m) const {
  const double d2 = (dr_m - truth_m).squaredNorm();
  if (d2 > position_over_sq_m2_) return true;
  if (d2 < position_under_sq_m2_) return false;
  return position_error_m(dr_m, truth_m) > policy_.position_threshold_m;
}

inline bool SendScheduler::orientation_over(const Eigen::Quaterniond& dr,
                                            const Eigen::Quaterniond& truth) const {
  // |qa . qb| < cos(threshold/2) is 2 acos(|qa . qb|) > threshold; qb = truth / |truth|
  const double dot = dr.dot(truth), n2 = truth.squaredNorm();
  if (dot * dot < cos_half_under_sq_ * n2) return true;
  if (dot * dot > cos_half_over_sq_ * n2) return false;
  return std::abs(dr.dot(truth.normalized())) < cos_half_orientation_threshold_;
}

inline SendReason SendScheduler::due(double time_s, const Eigen::Vector3d& location_ecef_m,
                                     const Eigen::Quaterniond& orientation,
                                     const Eigen::Vector3d& body_rates_rps) const {
  if (!has_sent_) return SendReason::initial;
  const double since_s = time_s - sent_time_s_;

  // dead-reckoning error: what the receivers draw against the truth
  const bool position_on = policy_.position_threshold_m > 0;
  const bool orientation_on = policy_.orientation_threshold_deg > 0;
  if (position_on || orientation_on) {
    const DrPose dr = reckoner_.pose(since_s);
    if (position_on && position_over(dr.location_ecef_m, location_ecef_m)) {
      return SendReason::position_error;
    }
    if (orientation_on && orientation_over(dr.orientation, orientation)) {
      return SendReason::orientation_error;
    }
  }

  // the paper's rule: any body rate changed since the last send
  if (rate_threshold_rps_ > 0 &&
      (body_rates_rps - sent_.body_rates_rps).cwiseAbs().maxCoeff() > rate_threshold_rps_) {
    return SendReason::rate_change;
  }

  // heartbeat: the longest silence
  if (policy_.heartbeat_s > 0 && since_s >= policy_.heartbeat_s - heartbeat_early_s_ - kTimeTolS) {
    return SendReason::heartbeat;
  }

  // fixed rate: its own schedule
  return fixed_due(time_s) ? SendReason::fixed_rate : SendReason::none;
}

}  // namespace disnode::dyn
