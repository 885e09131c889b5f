#include "dis/dis_mapping.hpp"

#include <cmath>

#include "pdu/timestamp.hpp"

namespace disnode::dis {

namespace {

constexpr double kHourS = 3600.0;

// x wrapped into (-1800, 1800] s
double wrap_half_hour(double x_s) {
  x_s = std::fmod(x_s, kHourS);
  if (x_s > kHourS / 2) x_s -= kHourS;
  if (x_s <= -kHourS / 2) x_s += kHourS;
  return x_s;
}

}  // namespace

pdu::Vec3f to_wire_f32(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

pdu::Vec3d to_wire_f64(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

Eigen::Vector3d from_wire(const pdu::Vec3f& v) {
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d from_wire(const pdu::Vec3d& v) {
  return {v[0], v[1], v[2]};
}

dyn::EntityTruth ecef_truth(const NedState& state, const dyn::TangentPlane& plane, double time_s) {
  return {.time_s = time_s,
          .location_ecef_m = plane.ecef_from_ned(state.position_ned_m),
          .velocity_ecef_mps = plane.ecef_vector_from_ned(state.velocity_ned_mps),
          .acceleration_ecef_mps2 = plane.ecef_vector_from_ned(state.acceleration_ned_mps2),
          .orientation = plane.orientation_from_attitude(state.attitude),
          .body_rates_rps = state.body_rates_rps};
}

dyn::EntityTruth ecef_truth(const dyn::Snapshot& aircraft, const dyn::TangentPlane& plane,
                            double time_s) {
  return ecef_truth(NedState{.position_ned_m = aircraft.position_ned_m,
                             .velocity_ned_mps = aircraft.velocity_ned_mps,
                             .acceleration_ned_mps2 = aircraft.acceleration_ned_mps2,
                             .attitude = dyn::eigen_quaternion(aircraft.attitude),
                             .body_rates_rps = aircraft.body_rates_rps},
                    plane, time_s);
}

void write_kinematics(const dyn::DrKinematics& report, pdu::EntityState& pdu) {
  // the PDU's velocity is always in world axes; B algorithms report body velocity
  const Eigen::Vector3d velocity_world = dyn::uses_body_axes(report.algorithm)
                                             ? report.orientation * report.velocity_dr_axes_mps
                                             : report.velocity_dr_axes_mps;
  const dyn::EulerAngles e = dyn::dis_angles_from_orientation(report.orientation);
  pdu.location_ecef_m = {report.location_ecef_m.x(), report.location_ecef_m.y(),
                         report.location_ecef_m.z()};
  pdu.linear_velocity_ecef_mps = to_wire_f32(velocity_world);
  pdu.orientation_rad = {static_cast<float>(e.psi_rad), static_cast<float>(e.theta_rad),
                         static_cast<float>(e.phi_rad)};
  pdu.dead_reckoning.algorithm = static_cast<std::uint8_t>(report.algorithm);
  pdu.dead_reckoning.linear_acceleration_mps2 = to_wire_f32(report.acceleration_dr_axes_mps2);
  pdu.dead_reckoning.angular_velocity_body_rps = to_wire_f32(report.body_rates_rps);
}

dyn::DrKinematics read_kinematics(const pdu::EntityState& pdu) {
  const std::uint8_t wire = pdu.dead_reckoning.algorithm;
  dyn::DrKinematics k;
  k.algorithm =
      wire >= 1 && wire <= 9 ? static_cast<dyn::DrAlgorithm>(wire) : dyn::DrAlgorithm::static_;
  k.location_ecef_m = {pdu.location_ecef_m[0], pdu.location_ecef_m[1], pdu.location_ecef_m[2]};
  k.orientation = dyn::orientation_from_dis_angles(
      {pdu.orientation_rad[0], pdu.orientation_rad[1], pdu.orientation_rad[2]});
  const Eigen::Vector3d velocity_world = from_wire(pdu.linear_velocity_ecef_mps);
  k.velocity_dr_axes_mps = dyn::uses_body_axes(k.algorithm)
                               ? Eigen::Vector3d(k.orientation.conjugate() * velocity_world)
                               : velocity_world;
  k.acceleration_dr_axes_mps2 = from_wire(pdu.dead_reckoning.linear_acceleration_mps2);
  k.body_rates_rps = from_wire(pdu.dead_reckoning.angular_velocity_body_rps);
  return k;
}

double timestamp_age_s(std::uint32_t timestamp, double unix_s) {
  return wrap_half_hour(std::fmod(unix_s, kHourS) - pdu::timestamp_seconds(timestamp));
}

double timestamp_difference_s(std::uint32_t a, std::uint32_t b) {
  return wrap_half_hour(pdu::timestamp_seconds(b) - pdu::timestamp_seconds(a));
}

}  // namespace disnode::dis
