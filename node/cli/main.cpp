// disnode: a networked flight-simulation node. Every command is a subcommand; `disnode help
// COMMAND` (or COMMAND --help) documents its options, their units and defaults, and examples.
// Exit status: 0 success, 1 failure at run time, 2 bad input (command line, configuration or
// data files).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "config/text.hpp"
#include "dis/management.hpp"
#include "dynamics/error.hpp"
#include "node/cli/help.hpp"
#include "node/cli/option_checks.hpp"
#include "node/cli/run.hpp"
#include "node/live/snapshot.hpp"
#include "node/net/transport_settings.hpp"
#include "node/sweep/sweep.hpp"
#include "node/tools/crowd.hpp"
#include "node/tools/fly.hpp"
#include "node/tools/inspect.hpp"
#include "node/tools/manage.hpp"
#include "node/tools/plot.hpp"
#include "node/tools/record.hpp"
#include "node/tools/replay.hpp"
#include "node/tools/report.hpp"
#include "node/tools/workbench.hpp"
#include "pdu/entity_state.hpp"

namespace {

using disnode::dyn::OrientationMethod;
using namespace disnode::node;
namespace config = disnode::config;
namespace fs = std::filesystem;

constexpr int kBadInput = 2;
constexpr int kFailure = 1;

// a default as help shows it: the shortest text of the number that reads back as it
std::string shown(double value) {
  return config::format_number(value);
}

// "640x480"
std::string shown_size(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

// a byte count as --log-limit reads it: "1G" for 2^30, else in the largest exact suffix
std::string shown_bytes(std::uint64_t bytes) {
  const char* suffixes[] = {"", "K", "M", "G", "T"};
  std::size_t s = 0;
  while (s + 1 < std::size(suffixes) && bytes != 0 && bytes % 1024 == 0) {
    bytes /= 1024;
    ++s;
  }
  return std::to_string(bytes) + suffixes[s];
}

// The files the command line names for writing (--out, --pdus, --video): their missing parent
// folders are made once the command line has parsed, as --log and --plot make theirs.
class OutputFiles {
 public:
  // The option's file, read when the command runs.
  void add(const CLI::Option* option, std::function<fs::path()> path) {
    files_.push_back({option, std::move(path)});
  }
  void make_parents() const {
    for (const auto& [option, path] : files_) {
      if (option->count() > 0 && path() != "-") make_parent_folders(path(), option->get_name());
    }
  }

 private:
  std::vector<std::pair<const CLI::Option*, std::function<fs::path()>>> files_;
};

// An optional path option (CLI11 2.1 takes a std::filesystem::path for a container).
CLI::Option* add_path_option(CLI::App* app, const std::string& name,
                             std::optional<fs::path>& target, const std::string& description) {
  return app->add_option_function<std::string>(
      name, [&target](const std::string& text) { target = text; }, description);
}

// The file argument of a command; a word that is no file reads as a stray argument.
CLI::Option* add_file_argument(CLI::App* command, const std::string& name, fs::path& target,
                               const std::string& description) {
  return command->add_option(name, target, description)->required()->check(file_argument());
}

void add_fly(CLI::App& app, FlyOptions& o, OutputFiles& outputs) {
  CLI::App* fly = app.add_subcommand("fly");
  describe(fly, "Simulate every aircraft of an exercise offline, as fast as possible, into a CSV",
           "No network and not in real time: one CSV row per aircraft per frame, frame 0 (the "
           "trimmed start) included. Columns, SI units in the NED frame of the exercise origin: "
           "t (s), id, x_n y_e z_d (m), u v w (m/s, body), p q r (rad/s, body), q0..q3 "
           "(body-to-NED quaternion), psi theta phi (rad), alpha beta (rad), vt (m/s), rpm, "
           "thrust (N), elevator aileron rudder (rad, surface deflection), throttle (0..1). Exit "
           "1 when an aircraft's state went non-finite (it is frozen and reported).",
           {"disnode fly config/exercises/a4_solo.toml --duration 30 --out out/a4.csv",
            "disnode fly config/aircraft/a4.dat --input doublet:elevator:0.1:1:0.5 --plot "
            "out/doublet --linear"});
  add_file_argument(fly, "input", o.input, "Exercise file (.toml) or aircraft data file (.dat)");
  fly->add_option("--duration", o.duration_s, "Simulated time, s")
      ->option_text("S")
      ->capture_default_str()
      ->check(duration_check());
  fly->add_option("--rate", o.rate_hz, "Frame rate, Hz")
      ->option_text("HZ")
      ->capture_default_str()
      ->check(number_in(kFlyRateRangeHz, "Hz"));
  add_path_option(fly, "--controls", o.controls,
                  "Controls CSV (t,elevator,aileron,rudder,throttle; stick -1..1, throttle "
                  "0..1, each row held until the next) for every piloted aircraft")
      ->option_text("FILE")
      ->check(CLI::ExistingFile);
  fly->add_option_function<std::string>(
         "--orientation",
         [&o](const std::string& name) {
           o.orientation =
               name == "euler" ? OrientationMethod::euler : OrientationMethod::quaternion;
         },
         "Attitude integration: quaternion (8.12) or euler (6.1-6.3, for comparison)")
      ->option_text("quaternion|euler")
      ->check(CLI::IsMember({"quaternion", "euler"}))
      ->default_str(o.orientation == OrientationMethod::euler ? "euler" : "quaternion");
  fly->add_flag("--renormalise", o.renormalise,
                "Also scale the quaternion back to unit length after each step (the lambda "
                "drift correction of (8.13) is always on)");
  outputs.add(fly->add_option("--out", o.out, "CSV output file; - for standard output")
                  ->option_text("FILE")
                  ->default_str(o.out.string()),
              [&o] { return o.out; });
  const CLI::Option* pdus =
      add_path_option(fly, "--pdus", o.pdus,
                      "Also write the Entity State PDUs the send policy would emit to this pcap "
                      "(UDP 127.0.0.1:3000 -> 239.1.2.3:3000, stamped with simulation time)")
          ->option_text("FILE");
  outputs.add(pdus, [&o] { return *o.pdus; });
  fly->add_option("--dis-version", o.dis_version, "DIS protocol version of those PDUs, 6 or 7")
      ->option_text("6|7")
      ->capture_default_str()
      ->check(CLI::IsMember({6, 7}));
  fly->add_option_function<std::vector<std::string>>(
         "--input",
         [&o](const std::vector<std::string>& specs) {
           for (const std::string& spec : specs) o.test_inputs.push_back(parse_test_input(spec));
         },
         "Test input on top of every piloted aircraft's controls, repeatable: "
         "doublet:SURFACE:AMPLITUDE:START_S:WIDTH_S, pulse:SURFACE:AMPLITUDE:START_S:WIDTH_S or "
         "step:SURFACE:AMPLITUDE:START_S; SURFACE elevator, aileron, rudder or throttle, "
         "AMPLITUDE stick -1..1")
      ->option_text("SPEC")
      ->take_all();
  add_path_option(fly, "--plot", o.plot,
                  "Also plot each aircraft's time history into DIR/aircraft_<id>.png (the CSV "
                  "goes to DIR/run.csv unless --out names a file)")
      ->option_text("DIR");
  fly->add_flag("--linear", o.plot_linear,
                "With --plot, draw the linear model's response to the same controls over it")
      ->needs("--plot");
}

// --view cockpit|chase|tower|map; `fallback` is what help says when it is not given
CLI::Option* add_view_option(CLI::App* app, std::optional<disnode::render::View>& view,
                             const std::string& fallback) {
  return app
      ->add_option_function<std::string>(
          "--view", [&view](const std::string& name) { view = disnode::render::parse_view(name); },
          "Camera: cockpit (the piloted aircraft, with the HUD), chase, tower or map; without "
          "it, " +
              fallback)
      ->option_text("VIEW")
      ->check(CLI::IsMember({"cockpit", "chase", "tower", "map"}));
}

// --size WxH
CLI::Option* add_size_option(CLI::App* app, int& width, int& height) {
  return app
      ->add_option_function<std::string>(
          "--size",
          [&width, &height](const std::string& text) {
            std::tie(width, height) = parse_size(text);
          },
          "Frame size in pixels, WIDTHxHEIGHT")
      ->option_text("WxH")
      ->default_str(shown_size(width, height));
}

// what --view falls back on, in the help of snapshot and run
constexpr const char* kDefaultViewRule =
    "cockpit where a local aircraft is piloted, else chase where there is a local aircraft, "
    "else map";

void add_snapshot(CLI::App& app, SnapshotOptions& o, OutputFiles& outputs) {
  CLI::App* snapshot = app.add_subcommand("snapshot");
  describe(snapshot, "Fly an exercise offline up to a simulated time and write that frame as a PNG",
           "Rendered offscreen (OSMesa) from the --view camera, with a trail behind each "
           "aircraft.",
           {"disnode snapshot config/exercises/mixed.toml --at 20 --view chase --out "
            "out/chase.png",
            "disnode snapshot config/exercises/node_c.toml --at 60 --view map --size 1280x720 "
            "--out out/map.png"});
  add_file_argument(snapshot, "exercise", o.exercise,
                    "Exercise file (.toml) or aircraft data file (.dat)");
  snapshot->add_option("--at", o.at_s, "Simulated time of the frame, s")
      ->option_text("S")
      ->required()
      ->check(number_in(config::within(0, kMaxDurationS), "s"));
  add_view_option(snapshot, o.view, kDefaultViewRule);
  add_size_option(snapshot, o.width, o.height);
  outputs.add(
      snapshot->add_option("--out", o.out, "PNG file to write")->option_text("FILE")->required(),
      [&o] { return o.out; });
  snapshot->add_option("--trail", o.trail_s, "Trail behind each aircraft, s (0: none)")
      ->option_text("S")
      ->capture_default_str()
      ->check(number_in(config::within(0, kMaxTrailS), "s"));
}

// The options of `run` and `crowd` for the node itself: how long, how fast, its logs, its DIS
// identity.
void add_node_options(CLI::App* run, RunOptions& o) {
  run->add_option("--duration", o.duration_s,
                  "Stop after this many seconds; without it, run until SIGINT or SIGTERM")
      ->option_text("S")
      ->check(duration_check());
  run->add_option("--rate", o.node.rate_hz, "Frame rate, Hz")
      ->option_text("HZ")
      ->capture_default_str()
      ->check(number_in(config::within(1, 1000), "Hz"));
  add_path_option(run, "--log", o.node.log_dir,
                  "Write local.csv, remote.csv, events.csv and summary.json into this directory")
      ->option_text("DIR");
  run->add_option("--log-limit", o.node.log_limit_bytes,
                  "Most bytes the three CSV logs may take together (suffixes K, M, G: powers "
                  "of 1024); rows past it are not written and are counted in summary.json")
      ->option_text("BYTES")
      ->transform(CLI::AsSizeValue(false))
      ->check(CLI::Range(std::uint64_t{1} << 16, std::uint64_t{1} << 50))
      ->default_str(shown_bytes(o.node.log_limit_bytes))
      ->needs("--log");
  run->add_option("--site", o.node.site, "DIS site number, replaces [network] site")
      ->option_text("N")
      ->check(CLI::Range(disnode::pdu::kMinIdNumber, disnode::pdu::kMaxIdNumber));
  run->add_option("--application", o.node.application,
                  "DIS application number, replaces [network] application")
      ->option_text("N")
      ->check(CLI::Range(disnode::pdu::kMinIdNumber, disnode::pdu::kMaxIdNumber));
}

void add_run(CLI::App& app, RunOptions& o, OutputFiles& outputs) {
  CLI::App* run = app.add_subcommand("run");
  describe(run, "Join an exercise in real time: fly its local aircraft, see everyone else's",
           "Flies the local aircraft, sends their Entity State PDUs as the send policy says, "
           "receives and dead-reckons everyone else's. SIGINT or SIGTERM deactivates the local "
           "aircraft and exits 0. Without --log, a summary of the run (frames, PDUs, entities) "
           "goes to stderr at the end.",
           {"disnode run config/exercises/node_a.toml --duration 30 --log out/node_a",
            "disnode run config/exercises/node_b.toml --web 8080"});
  add_file_argument(run, "exercise", o.exercise,
                    "Exercise file (.toml) or aircraft data file (.dat)");
  add_node_options(run, o);
  run->add_option_function<std::string>(
         "--render",
         [&o](const std::string& dir) {
           o.render = true;
           o.render_options.dir = dir;
         },
         "Render the shared world offscreen into DIR/frame_000001.png, ... (never slows the "
         "simulation: a frame not drawn in time is skipped and counted)")
      ->option_text("DIR");
  outputs.add(run->add_option_function<std::string>(
                     "--video", [&o](const std::string& file) { o.render_options.video = file; },
                     "With --render, also encode the frames into this MP4 (needs ffmpeg on PATH)")
                  ->option_text("FILE"),
              [&o] { return *o.render_options.video; });
  CLI::Option* web =
      run->add_option_function<std::string>(
             "--web", [&o](const std::string& where) { parse_web_address(where, o.web.emplace()); },
             "Serve the seat in a web browser on [ADDRESS:]PORT (address " + WebOptions{}.address +
                 " unless given; any other needs --web-token): the page, /api/entities, "
                 "/api/map, /api/summary, the WebSocket /ws")
          ->option_text("[ADDRESS:]PORT");
  run->add_option("--web-token", o.web_token,
                  "With --web, a token every request and WebSocket must carry (?token=TOKEN; "
                  "default: DISNODE_WEB_TOKEN when set)")
      ->option_text("TOKEN")
      ->needs(web);
  add_path_option(run, "--web-token-file", o.web_token_file,
                  "With --web, read the token from this file's first line instead (not shown "
                  "by ps)")
      ->option_text("FILE")
      ->needs(web);
  run->add_option("--web-host", o.web_hosts,
                  "With --web, a Host name the seat answers to besides its address and "
                  "localhost (repeat for more)")
      ->option_text("NAME")
      ->allow_extra_args(false)
      ->needs(web);
  run->add_option("--web-origin", o.web_origins,
                  "With --web, an origin (http://NAME:PORT) whose pages may use the seat "
                  "besides its own (repeat for more)")
      ->option_text("ORIGIN")
      ->allow_extra_args(false)
      ->needs(web);
  CLI::Option* view = add_view_option(run, o.view, kDefaultViewRule);
  CLI::Option* size = add_size_option(run, o.render_options.width, o.render_options.height);
  CLI::Option* fps = run->add_option("--fps", o.fps,
                                     "Frames per second: rendered of simulated time with "
                                     "--render (default " +
                                         shown(o.render_options.fps) +
                                         "), sent to the pages with --web (default " +
                                         shown(WebOptions{}.fps) + ")")
                         ->option_text("N")
                         ->check(number_in(config::within(0.1, 120), "frames/s"));
  run->final_callback([&o, view, size, fps] {
    if (!o.render && !o.web && (view->count() + size->count() + fps->count()) > 0) {
      throw CLI::ValidationError("--view, --size and --fps", "need --render or --web");
    }
  });
  run->add_option("--trail", o.render_options.trail_s, "Trail behind each aircraft, s (0: none)")
      ->option_text("S")
      ->capture_default_str()
      ->check(number_in(config::within(0, kMaxTrailS), "s"))
      ->needs("--render");
  run->add_flag("--wait-start", o.node.wait_start,
                "Join frozen (the aircraft still, announced frozen) and fly on the first "
                "Start/Resume (disnode manage EXERCISE start)");
}

void add_crowd(CLI::App& app, RunOptions& o) {
  CLI::App* crowd = app.add_subcommand("crowd");
  describe(crowd, "Put a crowd of scripted aircraft on an exercise: an ordinary node of many",
           "Runs as disnode run does, with the exercise's aircraft replaced by --count scripted "
           "ones of its first specification (level and climbing turns at 120 to 250 m/s, 1,000 "
           "to 6,000 m up) spread at random over a square of --area km on a side around the "
           "origin, marked CROWD 1, CROWD 2, ...; the same --seed gives the same crowd. Several "
           "crowds need an identity each (--site or --application).",
           {"disnode crowd config/exercises/node_a.toml --count 5000 --area 200 --duration 60",
            "disnode crowd config/exercises/node_b.toml --count 2000 --seed 2 --application 7"});
  add_file_argument(crowd, "exercise", o.exercise,
                    "Exercise file (.toml): its [network] and its first specification");
  config::Crowd& c = o.crowd.emplace();
  crowd->add_option("--count", c.count, "Aircraft in the crowd")
      ->option_text("N")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{disnode::pdu::kMaxIdNumber}));
  crowd->add_option("--area", c.area_km, "Side of the square they are spread over, km")
      ->option_text("KM")
      ->capture_default_str()
      ->check(number_in(config::within(0.001, 40000), "km"));
  crowd->add_option("--seed", c.seed, "Seed of the crowd's random draw")
      ->option_text("S")
      ->capture_default_str();
  add_node_options(crowd, o);
}

// --group, --port and --interface of the commands that listen to or send on an exercise's group.
void add_group_options(CLI::App* command, TransportSettings& network) {
  command->add_option("--group", network.group, "Multicast group, an IPv4 address in 224.0.0.0/4")
      ->option_text("ADDRESS")
      ->capture_default_str();
  command->add_option("--port", network.port, "UDP port, 1..65535")
      ->option_text("N")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  command
      ->add_option("--interface", network.interface,
                   "Local interface to join the group on: an IPv4 address or a name")
      ->option_text("ADDRESS|NAME")
      ->capture_default_str();
}

void add_inspect(CLI::App& app, InspectOptions& o) {
  CLI::App* inspect = app.add_subcommand("inspect");
  describe(inspect, "Monitor an exercise live: one line per datagram, rates each second",
           "An Entity State PDU is decoded: site:application:entity, marking, entity type, "
           "protocol version, exercise, WGS-84 latitude and longitude (deg) and height (m), "
           "speed (m/s), dead-reckoning algorithm by name (RVB), timestamp (s past the hour, "
           "absolute or relative), size (bytes); another PDU type by its header; a malformed one "
           "with the reason. A rate summary each second (PDUs/s, bytes/s, entities, malformed, "
           "foreign, dropped by the kernel) and totals at the end. Stops at --duration, SIGINT or "
           "SIGTERM (exit 0).",
           {"disnode inspect --duration 10", "disnode inspect --json --exercise-id 1 | jq ."});
  add_group_options(inspect, o.network);
  inspect->add_flag("--json", o.json,
                    "JSON lines: one object per datagram (kind entity_state, other_pdu or "
                    "malformed), one per summary (kind summary) and the totals (kind total)");
  inspect
      ->add_option("--duration", o.duration_s,
                   "Stop after this many seconds; without it, run until SIGINT or SIGTERM")
      ->option_text("S")
      ->check(duration_check());
  inspect
      ->add_option("--exercise-id", o.exercise_id,
                   "Show only PDUs of this exercise, 0..255; the others are counted as "
                   "foreign (malformed datagrams are always shown)")
      ->option_text("N")
      ->check(CLI::Range(0, 255));
}

void add_record(CLI::App& app, RecordOptions& o, OutputFiles& outputs) {
  CLI::App* record = app.add_subcommand("record");
  describe(record, "Capture every datagram of an exercise's group and port into a pcap file",
           "Raw IPv4/UDP records, stamped with the kernel's receive time in UNIX seconds; source "
           "as received, destination the group and port. Stops at --duration, SIGINT or "
           "SIGTERM, writes everything received and prints the datagrams written and the "
           "kernel's drops.",
           {"disnode record --out out/exercise.pcap --duration 60",
            "disnode record --out capture.pcap --group 239.1.2.4 --port 3001"});
  outputs.add(record->add_option("--out", o.out, "The pcap file to create (or overwrite)")
                  ->option_text("FILE")
                  ->required(),
              [&o] { return o.out; });
  record
      ->add_option("--duration", o.duration_s,
                   "Stop after this many seconds; without it, run until SIGINT or SIGTERM")
      ->option_text("S")
      ->check(duration_check());
  add_group_options(record, o.network);
}

void add_replay(CLI::App& app, ReplayOptions& o) {
  CLI::App* replay = app.add_subcommand("replay");
  describe(replay, "Send the UDP payloads of a capture again, with their recorded spacing",
           "Reads pcap or pcapng; the spacing is relative to the first record, divided by "
           "--speed. Records that are not UDP/IPv4 are skipped. Prints the count at the end; "
           "SIGINT or SIGTERM stops early.",
           {"disnode replay out/exercise.pcap", "disnode replay capture.pcap --speed 2 --ttl 0"});
  add_file_argument(replay, "input", o.input, "The pcap or pcapng file");
  add_group_options(replay, o.network);
  replay
      ->add_option("--ttl", o.network.ttl,
                   "Multicast TTL (hops), 0..255; 0 keeps the datagrams on this host")
      ->option_text("N")
      ->capture_default_str()
      ->check(CLI::Range(0, 255));
  replay->add_option("--speed", o.speed, "Playback speed factor: 2 plays twice as fast")
      ->option_text("X")
      ->capture_default_str()
      ->check(number_in(config::within(1e-3, 1e3), ""));
}

void add_plot(CLI::App& app, PlotOptions& o) {
  CLI::App* plot = app.add_subcommand("plot");
  describe(plot, "Plot a run of disnode fly: one PNG of time histories per aircraft",
           "Each PNG: alpha and beta; p, q, r; psi, theta, phi; altitude and airspeed; the "
           "controls. Drawn by matplotlib through /usr/bin/python3.",
           {"disnode plot out/a4.csv --out out/plots",
            "disnode plot out/doublet/run.csv --linear --exercise config/aircraft/a4.dat --id 1"});
  add_file_argument(plot, "run", o.run, "The CSV of disnode fly");
  plot->add_option("--id", o.id, "Only this aircraft")->option_text("N");
  plot->add_option("--out", o.out, "Directory of the PNGs")
      ->option_text("DIR")
      ->default_str(o.out.string());
  plot->add_flag("--linear", o.linear,
                 "Draw the linear model's response to the same controls over the run (dashed)");
  add_path_option(
      plot, "--exercise", o.exercise,
      "The exercise or aircraft file the run was flown from: names each aircraft in its "
      "plot; --linear needs it")
      ->option_text("FILE")
      ->check(CLI::ExistingFile);
  add_size_option(plot, o.width, o.height);
}

// --type, --airspeed, --altitude and --flight-path-deg of trim and modes
void add_condition_options(CLI::App* command, ConditionOptions& c) {
  command
      ->add_option("--type", c.type,
                   "The specification of this type (a data file holding several), or only "
                   "the aircraft of this type (an exercise)")
      ->option_text("N");
  const std::string fallback =
      "the file's flight record of that type (an aircraft data file) or "
      "each piloted aircraft's start (an exercise)";
  command
      ->add_option(
          "--airspeed", c.airspeed_mps,
          "Airspeed, m/s; without it, " + fallback + ", else " + shown(kDefaultAirspeedMps))
      ->option_text("MPS")
      ->check(number_in(kAirspeedRangeMps, "m/s"));
  command
      ->add_option("--altitude", c.altitude_m,
                   "Altitude, m; without it, " + fallback + ", else " + shown(kDefaultAltitudeM))
      ->option_text("M")
      ->check(number_in(kAltitudeRangeM, "m"));
  command
      ->add_option("--flight-path-deg", c.flight_path_deg, "Flight path angle, deg (> 0 climbing)")
      ->option_text("DEG")
      ->capture_default_str()
      ->check(number_in(kFlightPathRangeDeg, "deg"));
}

void add_trim(CLI::App& app, TrimOptions& o) {
  CLI::App* trim = app.add_subcommand("trim");
  describe(trim, "Trim aircraft for steady straight flight and show the margin to each limit",
           "Each piloted aircraft of an exercise, or a data file's specification, level or at a "
           "flight path angle: alpha, pitch, elevator, throttle, thrust, rpm and the margin to "
           "each limit. Exit 2, naming the limit, where no trim exists.",
           {"disnode trim config/aircraft/navion.dat",
            "disnode trim config/aircraft/a4.dat --airspeed 180 --flight-path-deg 5 --json"});
  add_file_argument(trim, "input", o.input, "Exercise file (.toml) or aircraft data file (.dat)");
  add_condition_options(trim, o.condition);
  trim->add_flag("--json", o.json, "Print one JSON object");
}

void add_modes(CLI::App& app, ModesOptions& o) {
  CLI::App* modes = app.add_subcommand("modes");
  describe(modes, "Linearise each aircraft about its trim and name its modes",
           "Central differences of the full model; the modes named from their eigenvectors: "
           "short period, phugoid, altitude, engine, dutch roll, roll, spiral, heading; "
           "eigenvalue, omega_n, zeta, period, time constant, time to half or double. Several "
           "files: side by side.",
           {"disnode modes config/exercises/workbench.toml",
            "disnode modes config/aircraft/a4.dat config/aircraft/b747.dat --json"});
  modes->add_option("inputs", o.inputs, "Exercise files (.toml) and aircraft data files (.dat)")
      ->required()
      ->check(file_argument());
  add_condition_options(modes, o.condition);
  modes->add_flag("--json", o.json, "Print one JSON object");
  modes->add_flag("--matrices", o.matrices, "Also print A and B");
}

void add_sweep(CLI::App& app, SweepOptions& o) {
  CLI::App* sweep = app.add_subcommand("sweep");
  describe(sweep, "Network-load experiment: a scenario's grid of send policies and networks",
           "Flies a scenario's aircraft (an exercise file with a [sweep] table) under every "
           "configuration of the [sweep] grid in simulated time, through the node's send "
           "policy, encoder, a simulated network (loss, latency, jitter, duplication, "
           "reordering), the decoder and the receiver's dead reckoning; and what each of the "
           "scenario's own aircraft, a receiving node each, would hear, with an area of "
           "interest (aoi_cell_m, aoi_radius_m) or without, among a [sweep.crowd] if there is "
           "one. Writes results.csv, "
           "timeline.csv, receivers.csv, cells.csv, sweep.json and report.md with PNG plots in "
           "plots/ (docs/network-load.md). With --merge, joins the directories of --shard runs "
           "into one.",
           {"disnode sweep config/scenarios/circles.toml",
            "disnode sweep config/scenarios/circles.toml --shard 1/2 --out out/part1"});
  sweep->add_option("scenario", o.scenario, "Scenario file (.toml) with a [sweep] table")
      ->check(file_argument());
  add_path_option(sweep, "--out", o.out, "Output directory; without it, out/sweep/<scenario name>/")
      ->option_text("DIR");
  sweep->add_option("--jobs", o.jobs, "Threads; without it, the number of cores")
      ->option_text("N")
      ->check(CLI::Range(1, 1024));
  sweep
      ->add_option_function<std::string>(
          "--shard", [&o](const std::string& text) { o.shard = parse_shard(text); },
          "Run only part K of N equal parts of the grid (join the parts with --merge)")
      ->option_text("K/N");
  sweep
      ->add_option_function<std::vector<std::string>>(
          "--merge",
          [&o](const std::vector<std::string>& dirs) { o.merge.assign(dirs.begin(), dirs.end()); },
          "Join these directories of --shard runs into --out, as one run would have written it")
      ->option_text("DIR");
  sweep
      ->add_option("--live", o.live_s,
                   "Also run each configuration this many seconds live: `disnode run` on "
                   "loopback multicast (127.0.0.1, TTL 0), PDU rates beside the simulated ones")
      ->option_text("S")
      ->check(number_in(config::within(1, 3600), "s"));
  sweep->add_flag("--quiet", o.quiet, "No progress bar or closing line on stderr");
  sweep->add_flag(
      "--force", o.force,
      "Run a grid of more than " + std::to_string(kMaxConfigurationsUnforced) + " configurations");
}

void add_report(CLI::App& app, ReportOptions& o) {
  CLI::App* report = app.add_subcommand("report");
  describe(
      report, "Who saw whom: a table from the --log folders of nodes run together",
      "From each folder's summary.json: which node held which aircraft, each aircraft's "
      "PDUs per second and the dead-reckoning error its viewers measured (its dead-reckoned "
      "pose against the truth in its next PDU), and each node's frames, PDUs and drops. "
      "Exit 0 when every node saw every other node's aircraft, 1 otherwise.",
      {"disnode report out/demo/node_a out/demo/node_b out/demo/node_c", "disnode report ws1 ws2"});
  report->add_option("logdir", o.log_dirs, "The --log folders of disnode run")->required();
}

namespace dis = disnode::dis;
namespace pdu = disnode::pdu;

// The frozen behaviour of "none" or a list of run_clock, transmit_updates, process_updates.
pdu::FrozenBehavior frozen_behavior(const std::string& list) {
  if (list == "none") return pdu::FrozenBehavior::none;
  pdu::FrozenBehavior behavior = pdu::FrozenBehavior::none;
  for (const std::string_view name : config::split_at(list, ',')) {
    if (name == "run_clock") {
      behavior = behavior | pdu::FrozenBehavior::run_simulation_clock;
    } else if (name == "transmit_updates") {
      behavior = behavior | pdu::FrozenBehavior::transmit_updates;
    } else if (name == "process_updates") {
      behavior = behavior | pdu::FrozenBehavior::process_updates;
    } else {
      throw CLI::ValidationError("--frozen-behavior",
                                 "expected none or a list of run_clock, transmit_updates, "
                                 "process_updates, got " +
                                     config::in_quotes(std::string(name)));
    }
  }
  return behavior;
}

// site:application:0 of "SITE:APPLICATION", or site:application:entity of
// "SITE:APPLICATION:ENTITY", each in 1..65533.
pdu::EntityId manage_address(const std::string& text) {
  const std::vector<std::string_view> parts = config::split_at(text, ':');
  const auto number = [](std::string_view part) -> std::optional<std::uint16_t> {
    if (part.empty() || part.size() > 5 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      return std::nullopt;
    }
    const int n = std::stoi(std::string(part));
    if (n < pdu::kMinIdNumber || n > pdu::kMaxIdNumber) return std::nullopt;
    return static_cast<std::uint16_t>(n);
  };
  if (parts.size() == 2 || parts.size() == 3) {
    const std::optional<std::uint16_t> site = number(parts[0]), application = number(parts[1]);
    const std::optional<std::uint16_t> entity =
        parts.size() == 3 ? number(parts[2]) : std::optional<std::uint16_t>(pdu::kNoIdNumber);
    if (site && application && entity) return {*site, *application, *entity};
  }
  throw CLI::ValidationError("--to", "expected SITE:APP or SITE:APP:ENTITY, each 1..65533, got " +
                                         config::in_quotes(text));
}

void add_manage(CLI::App& app, ManageOptions& o) {
  CLI::App* manage = app.add_subcommand("manage");
  describe(manage,
           "Start, freeze, resume or stop an exercise, add or remove an aircraft: Simulation "
           "Management PDUs, acknowledged",
           "Sends Start/Resume (start, resume) or Stop/Freeze (freeze; stop, whose reason is "
           "termination: each node ends its run) on the exercise's group, from the exercise's "
           "site and --application, to every application or to each --to; or Create Entity "
           "(create: a node's aircraft held in reserve, or removed, joins at its initial state) "
           "or Remove Entity (remove: it leaves the exercise) to each aircraft --to names. Sends "
           "it again each second to whoever has not acknowledged, until all have or --timeout "
           "passes. Without --to, it waits for every application heard (Entity State PDUs) or "
           "answering for at least a heartbeat of the exercise. Prints each application or "
           "aircraft: acknowledged (able or unable to comply, and after how long) or never "
           "answered. Exit 0 when every one complied, 1 otherwise.",
           {"disnode manage config/exercises/node_a.toml freeze",
            "disnode manage config/exercises/node_a.toml resume --to 1:2 --to 1:3 --timeout 5",
            "disnode manage config/exercises/node_a.toml remove --to 1:2:3",
            "disnode manage config/exercises/node_a.toml create --to 1:2:3"});
  add_file_argument(manage, "exercise", o.exercise, "Exercise file (.toml): its [network]");
  manage
      ->add_option_function<std::string>(
          "action",
          [&o](const std::string& name) {
            const std::optional<ManageAction> action = manage_action(name);
            if (!action) {
              throw CLI::ValidationError(
                  "action", "expected start, freeze, resume, stop, create or remove, got " +
                                config::in_quotes(name));
            }
            o.action = *action;
          },
          "start, freeze, resume, stop, create or remove")
      ->option_text("ACTION")
      ->required();
  manage
      ->add_option_function<std::string>(
          "--reason",
          [&o](const std::string& name) {
            const std::optional<pdu::StopFreezeReason> reason = dis::stop_freeze_reason(name);
            if (!reason || *reason == pdu::StopFreezeReason::termination) {
              throw CLI::ValidationError(
                  "--reason", "expected one of " + dis::freeze_reason_names() +
                                  " (termination is manage stop), got " + config::in_quotes(name));
            }
            o.reason = *reason;
          },
          "Why the exercise is frozen (freeze only): " + dis::freeze_reason_names())
      ->option_text("R")
      ->default_str("recess");
  manage
      ->add_option_function<std::string>(
          "--frozen-behavior",
          [&o](const std::string& list) { o.frozen_behavior = frozen_behavior(list); },
          "What a frozen application still does (freeze only): none, or a comma-separated list "
          "of run_clock, transmit_updates, process_updates")
      ->option_text("LIST")
      ->default_str("transmit_updates,process_updates");
  manage
      ->add_option_function<std::vector<std::string>>(
          "--to",
          [&o](const std::vector<std::string>& texts) {
            for (const std::string& text : texts) o.to.push_back(manage_address(text));
          },
          "An application to ask, SITE:APP (1..65533 each), or for create and remove an "
          "aircraft, SITE:APP:ENTITY (create's SITE:APP: that application's first held "
          "aircraft); may be given again. Without it, every application (start, freeze, resume, "
          "stop)")
      ->option_text("SITE:APP[:ENTITY]")
      ->take_all();
  manage
      ->add_option("--timeout", o.timeout_s,
                   "Give up on those that have not answered after "
                   "this many seconds")
      ->option_text("S")
      ->capture_default_str()
      ->check(number_in(config::within(0.5, 3600), "s"));
  manage
      ->add_option("--application", o.application,
                   "This manager's own DIS application number, at the exercise's site")
      ->option_text("N")
      ->capture_default_str()
      ->check(CLI::Range(disnode::pdu::kMinIdNumber, disnode::pdu::kMaxIdNumber));
}

// `disnode help [COMMAND]` (main prints it before the command line is parsed)
void add_help(CLI::App& app) {
  CLI::App* help = app.add_subcommand("help");
  describe(help, "Show the commands, or one command's options, defaults and examples", "",
           {"disnode help", "disnode help fly"});
  help->add_option("command", "A command")->option_text("COMMAND");
}

// the command of this name, or nullptr
const CLI::App* command_named(const CLI::App& app, const std::string& name) {
  for (const CLI::App* command : app.get_subcommands({})) {
    if (command->get_name() == name) return command;
  }
  return nullptr;
}

// "unknown command 'x'; the commands are fly, run, ... (see disnode help)"
std::string unknown_command(const CLI::App& app, const std::string& word) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands({})) names.push_back(command->get_name());
  return "unknown command " + config::in_quotes(word) + "; the commands are " +
         config::join(names, ", ") + " (see disnode help)";
}

// `disnode help [COMMAND]`: the help of the program or of one command; the exit status
int print_help(const CLI::App& app, int argc, char** argv) {
  if (argc == 2) {
    std::printf("%s", app.help().c_str());
    return 0;
  }
  const CLI::App* command = command_named(app, argv[2]);
  if (argc > 3 || command == nullptr) {
    const std::string message = argc > 3
                                    ? "disnode help: stray argument " + config::in_quotes(argv[3]) +
                                          " (disnode help COMMAND)"
                                    : unknown_command(app, argv[2]);
    std::fprintf(stderr, "error: %s\n", message.c_str());
    return kBadInput;
  }
  std::printf("%s", command->help("disnode").c_str());
  return 0;
}

// CLI11's message for a bad command line, said in this program's words: a misspelt option is
// named with the nearest right one, a stray word as a stray argument
std::string usage_message(const CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  const CLI::App* command = argc > 1 ? command_named(app, argv[1]) : nullptr;
  const CLI::App& scope = command ? *command : app;
  const std::string name = command ? "disnode " + command->get_name() : "disnode";
  const std::string see = " (see disnode help" + (command ? " " + command->get_name() : "") + ")";

  // a word that looks like an option and is none of this command's
  for (int i = command ? 2 : 1; i < argc; ++i) {
    const std::string word = std::string(argv[i]).substr(0, std::string(argv[i]).find('='));
    if (word.size() < 3 || word.rfind("--", 0) != 0) continue;
    if (scope.get_option_no_throw(word) != nullptr) continue;
    const std::optional<std::string> near = nearest_option(scope, word);
    return name + " has no option " + config::in_quotes(word) +
           (near ? "; did you mean " + *near + "?" : "") + see;
  }
  if (command == nullptr) return "disnode needs a command: disnode COMMAND [OPTIONS]" + see;

  // words past the arguments the command takes
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
    std::vector<std::string> extras;
    for (const std::string& word : command->remaining()) extras.push_back(config::in_quotes(word));
    return name + ": stray argument" + (extras.size() == 1 ? " " : "s ") +
           config::join(extras, ", ") + see;
  }

  // an argument's check names the command rather than CLI11's name of the argument
  std::string what = e.what();
  for (const CLI::Option* option : command->get_options()) {
    const std::string prefix = option->get_name() + ": ";
    if (option->get_positional() && what.rfind(prefix, 0) == 0) {
      what = name + ": " + what.substr(prefix.size());
    }
  }
  return config::printable(what, 400) + see;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "disnode: a networked flight-simulation node. Flies aircraft with the NPSNET quaternion "
      "aerodynamic model and exchanges IEEE 1278.1 DIS Entity State PDUs.",
      "disnode"};
  app.formatter(std::make_shared<HelpFormatter>());
  app.require_subcommand(1);
  app.set_version_flag("--version", "disnode " DISNODE_VERSION);
  app.footer(
      "Examples:\n  disnode fly config/exercises/a4_solo.toml --out out/a4.csv\n  disnode run "
      "config/exercises/node_a.toml --duration 30\n\nExit status: 0 success, 1 failure at run "
      "time, 2 bad input (the message names the option, file or key).");

  OutputFiles outputs;
  FlyOptions fly_options;
  add_fly(app, fly_options, outputs);
  RunOptions run_options;
  add_run(app, run_options, outputs);
  RunOptions crowd_options;
  add_crowd(app, crowd_options);
  SnapshotOptions snapshot_options;
  add_snapshot(app, snapshot_options, outputs);
  InspectOptions inspect_options;
  add_inspect(app, inspect_options);
  RecordOptions record_options;
  add_record(app, record_options, outputs);
  ReplayOptions replay_options;
  add_replay(app, replay_options);
  TrimOptions trim_options;
  add_trim(app, trim_options);
  ModesOptions modes_options;
  add_modes(app, modes_options);
  PlotOptions plot_options;
  add_plot(app, plot_options);
  SweepOptions sweep_options;
  add_sweep(app, sweep_options);
  ReportOptions report_options;
  add_report(app, report_options);
  ManageOptions manage_options;
  add_manage(app, manage_options);
  add_help(app);

  // a word that names no command gets said so, with the list
  if (argc > 1 && argv[1][0] != '-' && command_named(app, argv[1]) == nullptr) {
    std::fprintf(stderr, "error: %s\n", unknown_command(app, argv[1]).c_str());
    return kBadInput;
  }
  if (argc > 1 && std::string(argv[1]) == "help") return print_help(app, argc, argv);

  try {
    app.parse(argc, argv);
    outputs.make_parents();
    if (app.got_subcommand("fly")) return fly(fly_options);
    if (app.got_subcommand("run")) return run(run_options);
    if (app.got_subcommand("crowd")) return run(crowd_options);
    if (app.got_subcommand("snapshot")) return snapshot(snapshot_options);
    if (app.got_subcommand("inspect")) return inspect(inspect_options);
    if (app.got_subcommand("record")) return record(record_options);
    if (app.got_subcommand("replay")) return replay(replay_options);
    if (app.got_subcommand("trim")) return trim(trim_options);
    if (app.got_subcommand("modes")) return modes(modes_options);
    if (app.got_subcommand("plot")) return plot(plot_options);
    if (app.got_subcommand("sweep")) return sweep(sweep_options);
    if (app.got_subcommand("report")) return report(report_options);
    if (app.got_subcommand("manage")) return manage(manage_options);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // one line, like every other bad input
    std::fprintf(stderr, "error: %s\n", usage_message(app, argc, argv, e).c_str());
    return kBadInput;
  } catch (const disnode::InputError& e) {
    // every library's bad input (a file, an option's value refused while parsing, a setting)
    std::fprintf(stderr, "error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    // a failure while running: disnode::RunError, or one from a library below
    std::fprintf(stderr, "error: %s\n", e.what());
    return kFailure;
  }
  return 0;
}
