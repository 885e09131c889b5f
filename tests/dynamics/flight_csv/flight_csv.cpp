// flight_csv FILE [quaternion|euler]: flies the aircraft of an aircraft data or exercise file for
// 60 s at 60 Hz as `disnode fly FILE` does (piloted aircraft through their controls schedule, or
// hands off at the trimmed controls), and writes one CSV row per aircraft per frame to standard
// output: t, id, every number of the state and of the snapshot in C's exact hexadecimal form (%a).
// tests/dynamics/flight_hashes.py hashes it on each CPU variant the build can choose. Needs only
// the dynamics and config libraries, so that it cross-builds.

#include <cstdio>
#include <exception>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <vector>

#include "config/controls.hpp"
#include "config/exercise.hpp"
#include "dynamics/fleet.hpp"
#include "tests/dynamics/state_bits.hpp"

namespace {

using namespace disnode;

constexpr double kDurationS = 60.0;
constexpr int kRateHz = 60;

// t, id, every number of the state (tests/dynamics/state_bits.hpp), then what the snapshot
// derives from it
void write_row(double t_s, const dyn::State& state, const dyn::Snapshot& s) {
  std::printf("%a,%d", t_s, s.id);
  for (const double value : dyn::test::numbers_of(state)) std::printf(",%a", value);
  const Eigen::Vector3d& vn = s.velocity_ned_mps;
  const Eigen::Vector3d& an = s.acceleration_ned_mps2;
  for (const double value : {s.euler.psi_rad, s.euler.theta_rad, s.euler.phi_rad, s.alpha_rad,
                             s.beta_rad, s.airspeed_mps, s.thrust_n, s.elevator_rad, s.aileron_rad,
                             s.rudder_rad, s.throttle, vn[0], vn[1], vn[2], an[0], an[1], an[2]}) {
    std::printf(",%a", value);
  }
  std::printf("\n");
}

int fly(const char* path, dyn::OrientationMethod method) {
  const config::Exercise exercise = config::load_exercise(path);
  dyn::Fleet fleet;
  std::vector<std::optional<config::ControlSchedule>> schedules;
  std::vector<dyn::Controls> trimmed;
  for (const config::AircraftSetup& setup : exercise.aircraft) {
    const std::size_t i =
        fleet.add(exercise.find_specification(setup.initial.type)->spec, setup.initial, method);
    trimmed.push_back(fleet.controls(i));
    const bool piloted = setup.initial.status == dyn::FlightStatus::piloted;
    schedules.push_back(piloted && !setup.controls_path.empty()
                            ? std::optional(config::load_controls(setup.controls_path))
                            : std::nullopt);
  }
  const double dt_s = 1.0 / kRateHz;
  const int frames = static_cast<int>(kDurationS) * kRateHz;
  for (int frame = 0;; ++frame) {
    const double t_s = static_cast<double>(frame) * dt_s;
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      if (schedules[i]) fleet.set_controls(i, schedules[i]->at(t_s, trimmed[i]));
    }
    for (std::size_t i = 0; i < fleet.size(); ++i)
      write_row(t_s, fleet.state(i), fleet.snapshot(i));
    if (frame == frames) break;
    fleet.advance(dt_s);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string_view method = argc == 3 ? argv[2] : "quaternion";
  if (argc < 2 || argc > 3 || (method != "quaternion" && method != "euler")) {
    std::fprintf(stderr, "error: usage: flight_csv FILE [quaternion|euler]\n");
    return 2;
  }
  try {
    return fly(argv[1], method == "euler" ? dyn::OrientationMethod::euler
                                          : dyn::OrientationMethod::quaternion);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
