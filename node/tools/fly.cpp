#include "node/tools/fly.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dis/announcer.hpp"
#include "dis/dis_mapping.hpp"
#include "dynamics/units.hpp"
#include "node/io/csv_writer.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"
#include "node/net/pcap.hpp"
#include "node/tools/plot.hpp"

namespace disnode::node {

namespace {

// A one-line progress report on stderr, only when stderr is a terminal.
class Progress {
 public:
  explicit Progress(double total_s) : total_s_(total_s), enabled_(isatty(STDERR_FILENO) != 0) {}
  ~Progress() {
    if (enabled_ && shown_) std::fputc('\n', stderr);
  }
  void update(double t_s) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\rfly: %.1f / %.1f s simulated", t_s, total_s_);
  }

 private:
  double total_s_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

// The ESPDUs the send policy would emit during the flight, written to a pcap as UDP from
// 127.0.0.1:3000 to 239.1.2.3:3000, stamped with simulation time (relative DIS timestamps).
class PduRecorder {
 public:
  PduRecorder(const config::Exercise& exercise, const LocalFlight& flight,
              const std::filesystem::path& path, std::optional<int> dis_version)
      : plane_(dyn::geodetic_from_deg(exercise.origin.latitude_deg, exercise.origin.longitude_deg,
                                      exercise.origin.altitude_m)),
        announcer_(make_announcer(flight, with_version(exercise.network, dis_version),
                                  pdu::TimeReference::relative)),
        writer_(path) {}

  void record(std::size_t i, const dyn::Snapshot& aircraft, double t_s) {
    dyn::SendReason reason{};
    const std::span<const std::byte> pdu =
        announcer_.update(i, dis::ecef_truth(aircraft, plane_, t_s), reason);
    if (!pdu.empty()) writer_.write(t_s, kSource, kGroup, pdu);
  }

  // the PDU that tells the others aircraft i crashed
  void destroyed(std::size_t i, const dyn::Snapshot& aircraft, double t_s) {
    writer_.write(
        t_s, kSource, kGroup,
        announcer_.set_appearance(i, dis::kAppearanceDamageMask, dis::kAppearanceDestroyed,
                                  dis::ecef_truth(aircraft, plane_, t_s)));
  }

  void flush() { writer_.flush(); }

 private:
  static constexpr Ipv4Endpoint kSource{{127, 0, 0, 1}, 3000};
  static constexpr Ipv4Endpoint kGroup{{239, 1, 2, 3}, 3000};

  static config::NetworkSettings with_version(config::NetworkSettings n, std::optional<int> v) {
    if (v) n.dis_version = static_cast<std::uint8_t>(*v);
    return n;
  }

  dyn::TangentPlane plane_;
  dis::Announcer announcer_;
  PcapWriter writer_;
};

// One line on stderr for an aircraft that reached the ground.
void report_ground_contact(int id, const dyn::GroundContact& g) {
  const bool crashed = g.touchdown == dyn::Touchdown::crashed;
  std::fprintf(stderr,
               "aircraft %d %s at t = %.3f s, x_n %.1f m y_e %.1f m: descent %.2f m/s, pitch "
               "%.1f deg, bank %.1f deg; %s\n",
               id, crashed ? "crashed into the ground" : "landed", g.time_s, g.position_ned_m.x(),
               g.position_ned_m.y(), g.descent_rate_mps, g.attitude.theta_rad * kDegPerRad,
               g.attitude.phi_rad * kDegPerRad, crashed ? "frozen where it hit" : "stopped there");
}

// the exercise's warnings on stderr, and the exercise
config::Exercise loaded_with_warnings(const std::filesystem::path& input) {
  config::Exercise exercise = config::load_exercise(input);
  for (const std::string& warning : exercise.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  return exercise;
}

// the options, after checking that they ask for no more than kMaxFlyFrames frames
const FlyOptions& checked_frames(const FlyOptions& options) {
  if (options.duration_s * options.rate_hz > kMaxFlyFrames) {
    throw UsageError("--duration " + config::format_number(options.duration_s) + " s at --rate " +
                     config::format_number(options.rate_hz) + " Hz: expected at most " +
                     config::format_number(kMaxFlyFrames) + " frames");
  }
  return options;
}

}  // namespace

OfflineFlight::OfflineFlight(const FlyOptions& options)
    : options_(options),
      exercise_(loaded_with_warnings(options.input)),
      flight_(exercise_, checked_frames(options).orientation, options.controls,
              {.renormalise_quaternion = options.renormalise}),
      frames_(std::lround(options.duration_s * options.rate_hz)) {
  flight_.set_test_inputs(options.test_inputs);
}

std::size_t OfflineFlight::rows() const {
  return static_cast<std::size_t>(frames_ + 1) * flight_.fleet().size();
}

std::vector<std::string> OfflineFlight::run(const FlightRowSink& row) {
  dyn::Fleet& fleet = flight_.fleet();
  const double dt_s = 1.0 / options_.rate_hz;
  Progress progress(options_.duration_s);
  std::optional<PduRecorder> pdus;
  if (options_.pdus) pdus.emplace(exercise_, flight_, *options_.pdus, options_.dis_version);

  // one row per aircraft per frame, the initial state first
  flight_.apply_controls(0.0);
  for (long frame = 0;; ++frame) {
    const double t_s = static_cast<double>(frame) * dt_s;
    for (const std::size_t i : flight_.new_ground_contacts()) {
      report_ground_contact(flight_.setup(i).initial.id, fleet.ground_contact(i));
      if (pdus && fleet.ground_contact(i).touchdown == dyn::Touchdown::crashed) {
        pdus->destroyed(i, fleet.snapshot(i), t_s);
      }
    }
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      const dyn::Snapshot s = fleet.snapshot(i);
      row(t_s, s);
      if (pdus) pdus->record(i, s, t_s);
      const std::string outside = flight_.check_envelope(i, s);
      if (!outside.empty()) {
        std::fprintf(stderr,
                     "warning: aircraft %d at t = %.3f s left the model's envelope: %s (further "
                     "results are extrapolated; docs/model.md)\n",
                     s.id, t_s, outside.c_str());
      }
    }
    progress.update(t_s);
    if (frame == frames_) break;
    flight_.next_frame(dt_s, static_cast<double>(frame + 1) * dt_s);
  }
  if (pdus) pdus->flush();

  // frozen aircraft are reported, never propagated (aircraft on the ground were reported when
  // they reached it)
  std::vector<std::string> frozen;
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    if (const char* reason = fleet.freeze_reason(i)) {
      frozen.push_back("aircraft " + std::to_string(flight_.setup(i).initial.id) +
                       " frozen: " + reason);
    }
  }
  return frozen;
}

int fly(const FlyOptions& options) {
  OfflineFlight flight(options);

  // with --plot and no --out file, the CSV goes beside the plots
  const std::filesystem::path out =
      options.plot && options.out == "-" ? *options.plot / "run.csv" : options.out;
  if (options.plot) std::filesystem::create_directories(*options.plot);
  CsvWriter csv(out, state_csv_header());
  const std::vector<std::string> frozen = flight.run([&csv](double t_s, const dyn::Snapshot& s) {
    csv.field(t_s);
    write_state_fields(csv, s);
    csv.end_row();
  });
  csv.flush();
  for (const std::string& line : frozen) std::fprintf(stderr, "%s\n", line.c_str());

  if (options.plot) {
    PlotOptions p;
    p.run = out;
    p.out = *options.plot;
    p.linear = options.plot_linear;
    p.exercise = options.input;
    plot(p);
  }
  return frozen.empty() ? 0 : 1;
}

}  // namespace disnode::node
