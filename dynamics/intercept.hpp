#pragma once
// The geometry of weapons and collisions, in any one Cartesian frame (the node uses its NED
// tangent plane): where two bodies moving between two frames come closest, one step of a
// missile under proportional navigation, and a gun round's ballistic path.

#include <Eigen/Core>

namespace disnode::dyn {

// Where two bodies come closest during one frame, each moving in a straight line from where it
// was at the frame's start to where it is at its end.
struct Approach {
  double fraction = 0;    // of the frame, 0 (its start) .. 1 (its end)
  double distance_m = 0;  // between the two there
};

// The closest approach over one frame of two bodies whose relative position (the second less
// the first) was r_start at the frame's start and is r_end at its end: a frame-rate-independent
// test, which a body crossing another between two frames does not pass unseen.
Approach closest_approach(const Eigen::Vector3d& r_start, const Eigen::Vector3d& r_end);

// A missile as proportional navigation flies it: a point at constant speed whose velocity turns
// towards the line of sight's rotation, no faster than its turn limit.
struct MissileKinematics {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();       // |velocity| is the missile's speed
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();  // the last step's commanded turn
};

struct Guidance {
  double navigation_constant = 4;    // N of a = N * omega_los x v_missile (3 to 5 in practice)
  double max_acceleration_mps2 = 0;  // the turn limit, g0 times the limit in g
};

// The commanded lateral acceleration of pure proportional navigation, a = N (omega x v_m) with
// omega = (r x v_r) / |r|^2 the line of sight's rate (r the target less the missile, v_r its
// rate of change), perpendicular to the missile's velocity and at most the turn limit.
Eigen::Vector3d navigation_acceleration(const MissileKinematics& missile,
                                        const Eigen::Vector3d& target_position_m,
                                        const Eigen::Vector3d& target_velocity_mps,
                                        const Guidance& guidance);

// One step of dt_s: the velocity turned by the commanded acceleration and kept at its speed,
// the position moved on by the mean of the old and new velocities.
void guide(MissileKinematics& missile, const Eigen::Vector3d& target_position_m,
           const Eigen::Vector3d& target_velocity_mps, const Guidance& guidance, double dt_s);

// Where a gun round fired from `muzzle_m` at `velocity_mps` is t_s later, under gravity `g_mps2`
// (no drag): muzzle + v t + g t^2 / 2.
inline Eigen::Vector3d ballistic_position(const Eigen::Vector3d& muzzle_m,
                                          const Eigen::Vector3d& velocity_mps,
                                          const Eigen::Vector3d& g_mps2, double t_s) {
  return muzzle_m + velocity_mps * t_s + 0.5 * t_s * t_s * g_mps2;
}

}  // namespace disnode::dyn
