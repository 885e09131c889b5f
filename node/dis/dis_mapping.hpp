#pragma once
// Between the flight model's local NED world and what an Entity State PDU carries: ECEF
// location and velocity, DIS orientation, dead-reckoning parameters, and DIS times.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "dynamics/dead_reckoning.hpp"
#include "dynamics/fleet.hpp"
#include "dynamics/geodesy.hpp"
#include "dynamics/send_policy.hpp"
#include "pdu/entity_state.hpp"

namespace disnode::dis {

// Appearance bit 23 (all platform kinds): 1 = deactivated, the entity has left the exercise.
inline constexpr std::uint32_t kAppearanceDeactivated = std::uint32_t{1} << 23;
// Appearance bits 3-4 (all platform kinds, SISO-REF-010): damage, 0 none .. 3 destroyed.
inline constexpr std::uint32_t kAppearanceDamageMask = std::uint32_t{3} << 3;
inline constexpr std::uint32_t kAppearanceDestroyed = std::uint32_t{3} << 3;

// One entity's motion in the NED axes of a tangent plane, as a flight model carries it.
struct NedState {
  Eigen::Vector3d position_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_ned_mps2 = Eigen::Vector3d::Zero();  // d(velocity_ned)/dt
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();     // body to NED
  Eigen::Vector3d body_rates_rps = Eigen::Vector3d::Zero();         // P, Q, R
};

// Vectors to and from a PDU's fields: f32 (velocities, accelerations, rates, offsets) and f64
// (ECEF locations).
pdu::Vec3f to_wire_f32(const Eigen::Vector3d& v);
pdu::Vec3d to_wire_f64(const Eigen::Vector3d& v);
Eigen::Vector3d from_wire(const pdu::Vec3f& v);
Eigen::Vector3d from_wire(const pdu::Vec3d& v);

// The truth of an entity at time_s, in the DIS world frame (ECEF axes).
dyn::EntityTruth ecef_truth(const NedState& state, const dyn::TangentPlane& plane, double time_s);

// The truth of a local aircraft at time_s, in the DIS world frame (ECEF axes).
dyn::EntityTruth ecef_truth(const dyn::Snapshot& aircraft, const dyn::TangentPlane& plane,
                            double time_s);

// Writes what a dead-reckoning report carries into an ESPDU: ECEF location and velocity, DIS
// orientation, algorithm, acceleration (in the algorithm's frame) and body rates.
void write_kinematics(const dyn::DrKinematics& report, pdu::EntityState& pdu);

// What an ESPDU reports for dead reckoning, in double. An algorithm outside 1..9 ("other") is
// read as Static: the entity is drawn where it was reported.
dyn::DrKinematics read_kinematics(const pdu::EntityState& pdu);

// Seconds between a DIS timestamp and a UNIX time, wrapped into (-1800, 1800]: positive when the
// timestamp lies before unix_s.
double timestamp_age_s(std::uint32_t timestamp, double unix_s);

// Seconds from timestamp a to timestamp b, wrapped into (-1800, 1800].
double timestamp_difference_s(std::uint32_t a, std::uint32_t b);

}  // namespace disnode::dis
