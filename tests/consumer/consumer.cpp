// Someone else's program, built against an installed disnode found by find_package: it encodes
// and decodes an Entity State PDU, then flies the shipped A-4 for 10 s, announces it by the send
// policy and dead-reckons it in a receiver's table, checking each step. Exit status 0 when every
// check holds. Usage: consumer SHARE_DIR (the installed share/disnode).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>
#include <vector>

#include <disnode/config/exercise.hpp>
#include <disnode/dis/dis.hpp>
#include <disnode/dynamics/fleet.hpp>

namespace {

using namespace disnode;

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "consumer: FAILED: %s\n", what);
    ++failures;
  }
}

// an ESPDU decodes to what was encoded, and encodes again to the same bytes
void check_codec() {
  pdu::EntityState sent;
  sent.header.exercise_id = 4;
  sent.entity_id = {11, 22, 33};
  sent.force_id = 3;
  sent.entity_type = {1, 2, 225, 2, 1, 0, 0};
  sent.marking.assign("CONSUMER");
  sent.location_ecef_m = {-2707135.985, -4353750.737, 3781611.558};
  sent.linear_velocity_ecef_mps = {100.5F, -20.25F, 5.0F};
  sent.orientation_rad = {0.3F, -0.9F, 2.5F};
  sent.dead_reckoning.algorithm = 4;
  sent.dead_reckoning.angular_velocity_body_rps = {0.01F, 0.02F, 0.1F};
  std::vector<std::byte> bytes(pdu::kMaxPduSize), again(pdu::kMaxPduSize);
  const std::size_t size = pdu::encode_entity_state(sent, bytes);
  check(size == 144, "an ESPDU without parameters is 144 bytes");

  pdu::EntityState received;
  check(pdu::decode_entity_state(std::span(bytes.data(), size), received).status ==
            pdu::DecodeStatus::ok,
        "the encoded PDU decodes");
  check(received.entity_id == sent.entity_id && received.entity_type == sent.entity_type &&
            received.force_id == sent.force_id && received.marking.text() == "CONSUMER" &&
            received.location_ecef_m == sent.location_ecef_m &&
            received.linear_velocity_ecef_mps == sent.linear_velocity_ecef_mps &&
            received.orientation_rad == sent.orientation_rad && received.header.exercise_id == 4 &&
            received.dead_reckoning.algorithm == 4,
        "decoded equals encoded");
  check(pdu::encode_entity_state(received, again) == size &&
            std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size),
                       again.begin()),
        "the decoded PDU encodes to the same bytes");
}

// the A-4 flown 10 s at 60 Hz: the receiver's dead reckoning stays within the send policy's
// threshold of the truth, and matches it at each report
void check_flight(const std::filesystem::path& share) {
  constexpr double kStep = 1.0 / 60, kT0 = 1.8e9;
  constexpr double kWireTolM = 0.05;  // float velocities on the wire, the frame-by-frame track
  // at a report: its timestamp's rounding to 3600 / 2^31 s (0.84 us at most) times the speed
  constexpr double kReportTolM = 1e-3;
  const config::Exercise exercise = config::load_exercise(share / "aircraft" / "a4.dat");
  check(exercise.aircraft.size() == 1, "a4.dat has one flight record");
  const config::AircraftSetup& setup = exercise.aircraft.at(0);
  dyn::Fleet fleet;
  fleet.add(exercise.find_specification(setup.initial.type)->spec, setup.initial);
  const dyn::TangentPlane plane(dyn::geodetic_from_deg(
      exercise.origin.latitude_deg, exercise.origin.longitude_deg, exercise.origin.altitude_m));

  const dis::LocalEntity me{.entity_id = {1, 1, 1},
                            .entity_type = setup.entity_type,
                            .marking = "A4",
                            .algorithm = dyn::DrAlgorithm::fvw};
  dis::Announcer announcer(std::span(&me, 1), {.send_policy = dyn::SendPolicy{}});
  dis::EntityTable table({.frame_step_s = kStep});
  const auto gone = [](const dis::RemoteEntity&) { check(false, "the A-4 stays in the table"); };
  const Eigen::Vector3d start_m = fleet.snapshot(0).position_ned_m;
  int reports = 0;
  double max_error_m = 0, max_error_at_report_m = 0;
  for (int frame = 0; frame <= 600; ++frame) {
    const double unix_s = kT0 + frame * kStep;
    if (frame > 0) fleet.advance(kStep);
    table.advance(unix_s, gone);
    const dyn::EntityTruth truth = dis::ecef_truth(fleet.snapshot(0), plane, unix_s);
    dyn::SendReason reason{};
    const std::span<const std::byte> bytes = announcer.update(0, truth, reason);
    pdu::EntityState pdu;
    if (!bytes.empty() && pdu::decode_entity_state(bytes, pdu).status == pdu::DecodeStatus::ok) {
      table.apply(pdu, unix_s, gone);
      ++reports;
    }
    if (table.size() != 1) continue;
    const double error_m =
        (table.track_of(table.entities()[0]).location_ecef_m() - truth.location_ecef_m).norm();
    max_error_m = std::max(max_error_m, error_m);
    if (!bytes.empty()) max_error_at_report_m = std::max(max_error_at_report_m, error_m);
  }
  const double flown_m = (fleet.snapshot(0).position_ned_m - start_m).norm();
  std::printf(
      "A-4: %.1f m in 10 s, %d reports, dead reckoning off by %.2g m at most (%.2g m at a "
      "report)\n",
      flown_m, reports, max_error_m, max_error_at_report_m);
  check(std::abs(flown_m - 10 * setup.initial.velocity_body_mps.norm()) < 0.05 * flown_m,
        "the trimmed A-4 flies at its initial airspeed");
  check(reports >= 2, "the send policy sent the initial report and a heartbeat");
  check(max_error_at_report_m < kReportTolM, "at a report the receiver has the truth");
  check(max_error_m < dyn::SendPolicy{}.position_threshold_m + kWireTolM,
        "between reports dead reckoning stays within the position threshold");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SHARE_DIR\n");
    return 2;
  }
  check_codec();
  check_flight(argv[1]);
  return failures == 0 ? 0 : 1;
}
