#include "dynamics/send_policy.hpp"

#include <algorithm>
#include <cmath>

#include "dynamics/units.hpp"

namespace disnode::dyn {

const char* to_string(SendReason reason) {
  switch (reason) {
    case SendReason::none:
      return "none";
    case SendReason::initial:
      return "initial";
    case SendReason::position_error:
      return "position";
    case SendReason::orientation_error:
      return "orientation";
    case SendReason::rate_change:
      return "rate change";
    case SendReason::heartbeat:
      return "heartbeat";
    case SendReason::fixed_rate:
      return "fixed rate";
    case SendReason::cell_change:
      return "cell change";
  }
  return "unknown";
}

Eigen::Vector3d world_acceleration(const Eigen::Quaterniond& body_to_world,
                                   const Eigen::Vector3d& velocity_body_mps,
                                   const Eigen::Vector3d& velocity_body_rate_mps2,
                                   const Eigen::Vector3d& body_rates_rps) {
  return body_to_world * (velocity_body_rate_mps2 + body_rates_rps.cross(velocity_body_mps));
}

DrKinematics kinematics_for_pdu(const EntityTruth& truth, DrAlgorithm algorithm) {
  DrKinematics k;
  k.algorithm = algorithm;
  k.location_ecef_m = truth.location_ecef_m;
  k.orientation = truth.orientation.normalized();
  k.body_rates_rps = truth.body_rates_rps;

  // W algorithms: world axes as they are
  if (!uses_body_axes(algorithm)) {
    k.velocity_dr_axes_mps = truth.velocity_ecef_mps;
    k.acceleration_dr_axes_mps2 = truth.acceleration_ecef_mps2;
    return k;
  }

  // B algorithms: body axes; the acceleration is d(v_b)/dt, the inertial one less omega x v_b
  const Eigen::Quaterniond world_to_body = k.orientation.conjugate();
  k.velocity_dr_axes_mps = world_to_body * truth.velocity_ecef_mps;
  k.acceleration_dr_axes_mps2 = world_to_body * truth.acceleration_ecef_mps2 -
                                truth.body_rates_rps.cross(k.velocity_dr_axes_mps);
  return k;
}

SendScheduler::SendScheduler(const SendPolicy& policy)
    : policy_(policy),
      cos_half_orientation_threshold_(
          std::cos(0.5 * std::min(policy.orientation_threshold_deg, 360.0) * kRadPerDeg)),
      rate_threshold_rps_(policy.rate_change_threshold_dps * kRadPerDeg),
      fixed_period_s_(policy.fixed_rate_hz > 0 ? 1.0 / policy.fixed_rate_hz : 0.0) {
  const double t = policy.position_threshold_m, c = cos_half_orientation_threshold_;
  const double c_under = c - kDecisionBand, c_over = c + kDecisionBand;
  position_over_sq_m2_ = t * t * (1 + kDecisionBand);
  position_under_sq_m2_ = t * t * (1 - kDecisionBand);
  // |qa . qb| below c - band: over the threshold; above c + band: not (never below c < 0)
  cos_half_under_sq_ = c_under > 0 ? c_under * c_under : -1.0;
  cos_half_over_sq_ = c_over > 0 ? c_over * c_over : 0.0;
}

SendReason SendScheduler::update(const EntityTruth& truth, bool now) {
  const double t = truth.time_s;
  SendReason reason = due(t, truth.location_ecef_m, truth.orientation, truth.body_rates_rps);
  if (reason == SendReason::none && now) reason = SendReason::cell_change;
  if (reason == SendReason::none) return reason;

  // a send: remember what the receivers held before (take_back) and now dead-reckon from; the
  // fixed-rate slot is used up even when another rule sends
  before_ = {has_sent_, sent_time_s_, next_fixed_time_s_, heartbeat_early_s_, sent_};
  if (has_sent_) heartbeat_early_s_ = 0;
  if (fixed_due(t)) {
    const double slots = std::floor((t + kTimeTolS - next_fixed_time_s_) / fixed_period_s_) + 1.0;
    next_fixed_time_s_ += slots * fixed_period_s_;
  }
  if (!has_sent_) next_fixed_time_s_ = t + fixed_period_s_;
  sent_ = kinematics_for_pdu(truth, policy_.algorithm);
  reckoner_ = DrReckoner(sent_);
  sent_time_s_ = t;
  has_sent_ = true;
  return reason;
}

void SendScheduler::take_back() {
  has_sent_ = before_.has_sent;
  sent_time_s_ = before_.time_s;
  next_fixed_time_s_ = before_.next_fixed_time_s;
  heartbeat_early_s_ = before_.heartbeat_early_s;
  sent_ = before_.kinematics;
  reckoner_ = DrReckoner(sent_);
}

}  // namespace disnode::dyn
