#include "dynamics/intercept.hpp"

#include <Eigen/Geometry>

#include <algorithm>

namespace disnode::dyn {

Approach closest_approach(const Eigen::Vector3d& r_start, const Eigen::Vector3d& r_end) {
  // |r_start + s d|^2 is least at s = -(r_start . d) / |d|^2, kept within the frame
  const Eigen::Vector3d d = r_end - r_start;
  const double dd = d.squaredNorm();
  const double s = dd > 0 ? std::clamp(-r_start.dot(d) / dd, 0.0, 1.0) : 0.0;
  return {s, (r_start + s * d).norm()};
}

Eigen::Vector3d navigation_acceleration(const MissileKinematics& missile,
                                        const Eigen::Vector3d& target_position_m,
                                        const Eigen::Vector3d& target_velocity_mps,
                                        const Guidance& guidance) {
  const Eigen::Vector3d r = target_position_m - missile.position_m;
  const double r2 = r.squaredNorm();
  if (r2 <= 0) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d omega = r.cross(target_velocity_mps - missile.velocity_mps) / r2;
  Eigen::Vector3d a = guidance.navigation_constant * omega.cross(missile.velocity_mps);
  const double magnitude = a.norm();
  if (magnitude > guidance.max_acceleration_mps2) a *= guidance.max_acceleration_mps2 / magnitude;
  return a;
}

void guide(MissileKinematics& missile, const Eigen::Vector3d& target_position_m,
           const Eigen::Vector3d& target_velocity_mps, const Guidance& guidance, double dt_s) {
  const double speed = missile.velocity_mps.norm();
  missile.acceleration_mps2 =
      navigation_acceleration(missile, target_position_m, target_velocity_mps, guidance);
  const Eigen::Vector3d before = missile.velocity_mps;
  Eigen::Vector3d after = before + missile.acceleration_mps2 * dt_s;
  after *= speed / after.norm();
  missile.position_m += 0.5 * (before + after) * dt_s;
  missile.velocity_mps = after;
}

}  // namespace disnode::dyn
