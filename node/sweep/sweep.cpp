#include "node/sweep/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "config/exercise.hpp"
#include "config/text.hpp"
#include "dynamics/error.hpp"
#include "dynamics/units.hpp"
#include "node/io/child_process.hpp"
#include "node/io/csv_writer.hpp"
#include "node/io/usage_error.hpp"
#include "node/live/local_flight.hpp"
#include "node/sweep/sweep_engine.hpp"
#include "node/sweep/sweep_files.hpp"
#include "node/sweep/sweep_live.hpp"
#include "node/sweep/sweep_merge.hpp"
#include "node/sweep/sweep_report.py.hpp"  // generated from node/sweep_report.py
#include "node/tools/crowd.hpp"
#include "node/tools/fly.hpp"

namespace disnode::node {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kTruthBudgetBytes = std::size_t{256} << 20;  // truth held at once
// The most aircraft-frames of a whole grid (configurations x aircraft x frames): about nine
// hours of one core (docs/network-load.md, Speed).
constexpr double kMaxGridAircraftFrames = 1e12;
// What one aircraft of a configuration holds while the grid runs (its send scheduler and PDU,
// its simulated link and its generator, the receiver's entity), bytes, over-estimated.
constexpr std::size_t kBytesPerAircraftRun = 8192;

// What a finished configuration keeps for the outputs.
struct ConfigurationResult {
  Configuration configuration;
  std::vector<AircraftLoad> loads;
  std::vector<BusiestSecond> busiest;  // of each aircraft, then of all together
  std::uint64_t frames = 0;            // frames run
  std::vector<SendEvent> timeline;
  std::vector<ListenerLoad> listeners;                                 // each receiving node's
  std::map<std::pair<std::int64_t, std::int64_t>, CellTraffic> cells;  // area of interest
  std::optional<CellGroups> cell_groups;
};

// The progress bar on stderr: configurations done, aircraft-seconds per second, time left.
class ProgressBar {
 public:
  ProgressBar(bool quiet, std::size_t total_units, double aircraft_s_per_unit)
      : enabled_(!quiet && isatty(STDERR_FILENO) != 0),
        total_(total_units),
        aircraft_s_per_unit_(aircraft_s_per_unit),
        start_(Clock::now()) {}
  ~ProgressBar() {
    if (enabled_ && shown_) std::fputc('\n', stderr);
  }
  bool enabled() const { return enabled_; }

  // done of total units (configuration-blocks), of which `configurations` are configurations
  void show(std::size_t done, std::size_t configurations_done, std::size_t configurations) {
    if (!enabled_) return;
    shown_ = true;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate =
        elapsed_s > 0 ? static_cast<double>(done) * aircraft_s_per_unit_ / elapsed_s : 0.0;
    const double left_s =
        done > 0 ? elapsed_s * static_cast<double>(total_ - done) / static_cast<double>(done) : 0;
    constexpr int kWidth = 30;
    const int filled = total_ ? static_cast<int>(kWidth * done / total_) : kWidth;
    std::fprintf(stderr,
                 "\rsweep [%.*s%*s] %zu/%zu configurations, %.3g aircraft-s/s, %.0f s left ",
                 filled, "##############################", kWidth - filled, "", configurations_done,
                 configurations, rate, left_s);
  }

 private:
  bool enabled_;
  bool shown_ = false;
  std::size_t total_;
  double aircraft_s_per_unit_;
  Clock::time_point start_;
};

// the scenario and its [sweep] table; ParseError for a grid too large or too long
struct Scenario {
  config::Exercise exercise;  // the file's aircraft, then its crowd's
  config::SweepAxes axes;
  std::size_t grid = 0;
  std::string hash;           // scenario_hash of the file
  std::size_t listeners = 0;  // the file's own aircraft: the receiving nodes
};

// The bounds of `disnode fly` on each configuration (kMaxDurationS, kMaxFlyFrames) and a bound
// on the whole grid's aircraft-frames, before anything runs.
void check_frames(const SweepOptions& options, const Scenario& s) {
  const config::SweepAxes& a = s.axes;
  const config::SourceLocation where{options.scenario, a.duration_line};
  const std::string asked =
      config::format_number(a.duration_s) + " s at " + config::format_number(a.rate_hz) + " Hz";
  if (a.duration_s > kMaxDurationS) {
    throw config::ParseError(where, "sweep.duration_s: expected a number in (0, " +
                                        config::format_number(kMaxDurationS) +
                                        "] (the longest of any command), got " +
                                        config::format_number(a.duration_s));
  }
  const double frames = a.duration_s * a.rate_hz;
  if (frames > kMaxFlyFrames) {
    throw config::ParseError(
        where, "sweep.duration_s: expected at most " + config::format_number(kMaxFlyFrames) +
                   " frames a configuration (duration_s * rate_hz), got " + asked);
  }
  const double grid_frames =
      static_cast<double>(s.grid) * static_cast<double>(s.exercise.aircraft.size()) * (frames + 1);
  if (grid_frames > kMaxGridAircraftFrames) {
    throw config::ParseError(
        where, "sweep.duration_s: expected at most " +
                   config::format_number(kMaxGridAircraftFrames) +
                   " aircraft-frames over the grid (configurations x aircraft x frames), got " +
                   std::to_string(s.grid) + " x " + std::to_string(s.exercise.aircraft.size()) +
                   " x " + config::format_number(frames + 1) + " (" + asked + ")");
  }
}

// What the configurations of this run hold at once must fit in the machine's memory.
void check_memory(const Scenario& s, IndexRange range) {
  const double count = static_cast<double>(range.end - range.begin);
  const double bytes =
      count *
      (static_cast<double>(sizeof(std::optional<ConfigurationRun>) + sizeof(ConfigurationResult)) +
       static_cast<double>(s.exercise.aircraft.size() * kBytesPerAircraftRun));
  const double memory =
      static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > memory) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "sweep: the %.0f configurations of %zu aircraft hold about %.3g GB at once, more "
                  "than this machine's %.3g GB; run the grid in parts with --shard K/N",
                  count, s.exercise.aircraft.size(), bytes / 1e9, memory / 1e9);
    throw UsageError(text);
  }
}

Scenario load_scenario(const SweepOptions& options) {
  Scenario s{config::load_exercise(options.scenario),
             {},
             0,
             scenario_hash(config::read_text_file(options.scenario))};
  for (const std::string& warning : s.exercise.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  if (!s.exercise.sweep) {
    throw config::ParseError({options.scenario, 0},
                             "expected a [sweep] table (a scenario file is an exercise file with "
                             "one; see docs/network-load.md)");
  }
  s.axes = *s.exercise.sweep;
  if (s.exercise.aircraft.empty()) {
    throw config::ParseError({options.scenario, 0}, "expected at least one aircraft");
  }
  s.listeners = s.exercise.aircraft.size();
  if (s.axes.crowd) {
    append_crowd(s.exercise, *s.axes.crowd);
    // past 65533 aircraft, the crowd's go on in the next applications (aircraft_entity_id)
    const pdu::EntityId last =
        aircraft_entity_id(s.exercise.network, s.exercise.aircraft.back().initial.id);
    if (last.application < s.exercise.network.application || last.application > pdu::kMaxIdNumber) {
      throw config::ParseError({options.scenario, s.axes.line},
                               "sweep.crowd.count: the aircraft need applications " +
                                   std::to_string(s.exercise.network.application) +
                                   " and on, past 65533; a lower [network] application");
    }
  }
  s.grid = grid_size(s.axes);
  if (s.grid > kMaxConfigurationsUnforced && !options.force) {
    throw config::ParseError(
        {options.scenario, s.axes.line},
        "sweep: the grid has " + std::to_string(s.grid) + " configurations, more than " +
            std::to_string(kMaxConfigurationsUnforced) + "; shrink the lists or pass --force");
  }
  check_frames(options, s);
  return s;
}

// Runs the configurations [range) on `jobs` threads; the results in grid order.
std::vector<ConfigurationResult> run_grid(const Scenario& s, IndexRange range, std::size_t jobs,
                                          bool quiet) {
  TruthFlight truth(s.exercise, s.axes.rate_hz);
  const std::size_t aircraft = truth.flight().fleet().size();
  const std::size_t frames =
      static_cast<std::size_t>(std::lround(s.axes.duration_s * s.axes.rate_hz)) + 1;
  const std::size_t block_frames = std::clamp<std::size_t>(
      kTruthBudgetBytes / (aircraft * TruthBlock::kBytesPerAircraftFrame), 1, frames);
  const std::size_t blocks = (frames + block_frames - 1) / block_frames;
  const std::size_t count = range.end - range.begin;
  ProgressBar progress(
      quiet, count * blocks,
      static_cast<double>(aircraft) * static_cast<double>(block_frames) / s.axes.rate_hz);

  std::vector<std::optional<ConfigurationRun>> runs(count);
  std::vector<ConfigurationResult> results(count);
  std::atomic<std::size_t> units_done{0}, configurations_done{0};
  TruthBlock block;
  for (std::size_t b = 0; b < blocks; ++b) {
    truth.fly(std::min(block_frames, frames - b * block_frames), block);
    const bool last = b + 1 == blocks;

    // each configuration takes this block, on whichever thread is free
    std::atomic<std::size_t> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&] {
      for (std::size_t j; (j = next.fetch_add(1)) < count;) {
        try {
          if (!runs[j]) {
            runs[j].emplace(truth, s.exercise.network, configuration_at(s.axes, range.begin + j),
                            s.axes.seed, s.axes.heartbeat_stagger, s.listeners);
          }
          runs[j]->run(block);
          if (last) {
            runs[j]->finish();
            const std::span<const AircraftLoad> loads = runs[j]->loads();
            const ListenerLoads& heard = runs[j]->listeners();
            results[j] = {runs[j]->configuration(),   {loads.begin(), loads.end()},
                          runs[j]->busiest_seconds(), runs[j]->frames(),
                          runs[j]->timeline(),        {heard.loads().begin(), heard.loads().end()},
                          heard.cells_traffic(),      heard.cells()};
            runs[j].reset();
            ++configurations_done;
          }
        } catch (...) {
          const std::lock_guard lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
        ++units_done;
      }
    };
    {
      std::vector<std::jthread> workers;
      for (std::size_t t = 0; t < std::max<std::size_t>(jobs, 1); ++t) workers.emplace_back(work);
      while (progress.enabled() && units_done < (b + 1) * count) {
        progress.show(units_done, configurations_done, count);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    if (failure) std::rethrow_exception(failure);
    progress.show(units_done, configurations_done, count);
  }

  // frozen aircraft are reported, never propagated
  for (std::size_t i = 0; i < aircraft; ++i) {
    if (const char* reason = truth.flight().fleet().freeze_reason(i)) {
      throw RunError("aircraft " + std::to_string(truth.flight().setup(i).initial.id) +
                     " frozen: " + reason);
    }
  }
  return results;
}

// the columns of a configuration, before `entity`
void configuration_fields(CsvWriter& csv, const Configuration& c, const char* algorithm) {
  csv.field(static_cast<long long>(c.index));
  csv.field(algorithm);
  csv.field(c.policy.position_threshold_m);
  csv.field(c.policy.orientation_threshold_deg);
  csv.field(c.policy.rate_change_threshold_dps);
  csv.field(c.policy.heartbeat_s);
  csv.field(c.policy.fixed_rate_hz);
  csv.field(c.network.loss);
  csv.field(c.latency_ms);
  csv.field(c.jitter_ms);
  csv.field(c.network.duplicate);
  csv.field(c.network.reorder);
  csv.field(c.aoi_cell_m);
  csv.field(c.aoi_radius_m);
}

// What a row reports from `pdus` on: sends, their busiest second, and the receiver's error over
// the aircraft-frames it held (held of frames in all).
struct RowLoad {
  std::uint64_t pdus = 0, bytes = 0, peak_pdus = 0, peak_bytes = 0;
  dis::DrErrorStats error;
  double frames = 0;  // aircraft-frames of the row
};

// the columns from `pdus` on; the error's cells empty where nothing was measured
void load_fields(CsvWriter& csv, const RowLoad& r, double duration_s) {
  csv.field(static_cast<long long>(r.pdus));
  csv.field(static_cast<double>(r.pdus) / duration_s);
  csv.field(static_cast<double>(r.bytes) / duration_s);
  csv.field(static_cast<long long>(r.peak_pdus));
  csv.field(static_cast<long long>(r.peak_bytes));
  csv.field(static_cast<double>(r.error.samples) / r.frames);
  if (r.error.samples == 0) {
    for (int k = 0; k < 4; ++k) csv.field("");
    return;
  }
  csv.field(r.error.rms_position_m());
  csv.field(r.error.max_position_m);
  csv.field(r.error.rms_orientation_rad() * kDegPerRad);
  csv.field(r.error.max_orientation_rad * kDegPerRad);
}

void write_results(PartialFiles& files, const Scenario& s,
                   const std::vector<ConfigurationResult>& results) {
  CsvWriter csv(files.path("results.csv"), kResultsHeader);
  CsvWriter timeline(files.path("timeline.csv"), kTimelineHeader);
  CsvWriter receivers(files.path("receivers.csv"), kReceiversHeader);
  CsvWriter cells(files.path("cells.csv"), kCellsHeader);
  const double duration_s = s.axes.duration_s;
  for (const ConfigurationResult& r : results) {
    // what each receiving node hears, and each cell carries
    for (std::size_t n = 0; n < r.listeners.size(); ++n) {
      const ListenerLoad& heard = r.listeners[n];
      receivers.field(static_cast<long long>(r.configuration.index));
      receivers.field(s.exercise.aircraft[n].initial.id);
      receivers.field_text(s.exercise.aircraft[n].marking);
      receivers.field(static_cast<double>(heard.pdus) / duration_s);
      receivers.field(static_cast<double>(heard.frame_bytes) / duration_s);
      if (heard.others_pdus > 0) {
        receivers.field(static_cast<double>(heard.pdus) / static_cast<double>(heard.others_pdus));
      } else {
        receivers.field("");
      }
      receivers.field(heard.periods > 0 ? static_cast<double>(heard.groups_sum) /
                                              static_cast<double>(heard.periods)
                                        : 0.0);
      receivers.field(static_cast<long long>(heard.groups_max));
      receivers.end_row();
    }
    for (const auto& [cell, traffic] : r.cells) {
      cells.field(static_cast<long long>(r.configuration.index));
      cells.field(static_cast<long long>(cell.first));
      cells.field(static_cast<long long>(cell.second));
      cells.field(group_text(r.cell_groups->group_of({cell.first, cell.second})));
      cells.field(static_cast<double>(traffic.pdus) / duration_s);
      cells.field(static_cast<double>(traffic.frame_bytes) / duration_s);
      cells.end_row();
    }

    // one row per aircraft
    const auto frames = static_cast<double>(r.frames);
    RowLoad all;
    all.frames = frames * static_cast<double>(r.loads.size());
    for (std::size_t i = 0; i < r.loads.size(); ++i) {
      const AircraftLoad& load = r.loads[i];
      const config::AircraftSetup& setup = s.exercise.aircraft[i];
      configuration_fields(csv, r.configuration, dyn::to_string(load.algorithm));
      csv.field(setup.initial.id);
      csv.field_text(setup.marking);
      load_fields(
          csv,
          {load.pdus, load.frame_bytes, r.busiest[i].pdus, r.busiest[i].bytes, load.error, frames},
          s.axes.duration_s);
      csv.end_row();
      all.pdus += load.pdus;
      all.bytes += load.frame_bytes;
      all.error.samples += load.error.samples;
      all.error.sum_sq_position_m2 += load.error.sum_sq_position_m2;
      all.error.sum_sq_orientation_rad2 += load.error.sum_sq_orientation_rad2;
      all.error.max_position_m = std::max(all.error.max_position_m, load.error.max_position_m);
      all.error.max_orientation_rad =
          std::max(all.error.max_orientation_rad, load.error.max_orientation_rad);
    }

    // then the configuration as a whole
    const auto& algorithm = r.configuration.algorithm;
    configuration_fields(csv, r.configuration, algorithm ? dyn::to_string(*algorithm) : "own");
    csv.field("all");
    csv.field("");
    all.peak_pdus = r.busiest.back().pdus;
    all.peak_bytes = r.busiest.back().bytes;
    load_fields(csv, all, s.axes.duration_s);
    csv.end_row();

    for (const SendEvent& e : r.timeline) {
      timeline.field(static_cast<long long>(r.configuration.index));
      timeline.field(e.t_s);
      timeline.field(s.exercise.aircraft[e.aircraft].initial.id);
      timeline.field(dyn::to_string(e.reason));
      timeline.end_row();
    }
  }
  csv.flush();
  timeline.flush();
  receivers.flush();
  cells.flush();
}

// sweep.json: what the directory holds, for the report and for --merge
nlohmann::ordered_json manifest(const SweepOptions& options, const Scenario& s, IndexRange range) {
  const config::SweepAxes& a = s.axes;
  nlohmann::ordered_json axes;
  axes["dr_algorithm"] = nlohmann::ordered_json::array();
  for (const dyn::DrAlgorithm algorithm : a.dr_algorithm) {
    axes["dr_algorithm"].push_back(dyn::to_string(algorithm));
  }
  axes["position_threshold_m"] = a.position_threshold_m;
  axes["orientation_threshold_deg"] = a.orientation_threshold_deg;
  axes["rate_change_threshold_dps"] = a.rate_change_threshold_dps;
  axes["heartbeat_s"] = a.heartbeat_s;
  axes["fixed_rate_hz"] = a.fixed_rate_hz;
  axes["loss"] = a.loss;
  axes["latency_ms"] = a.latency_ms;
  axes["jitter_ms"] = a.jitter_ms;
  axes["duplicate"] = a.duplicate;
  axes["reorder"] = a.reorder;
  axes["aoi_cell_m"] = a.aoi_cell_m;
  axes["aoi_radius_m"] = a.aoi_radius_m;

  nlohmann::ordered_json m;
  m["scenario"] = options.scenario.string();
  m["name"] = options.scenario.stem().string();
  m["scenario_hash"] = s.hash;
  m["duration_s"] = a.duration_s;
  m["rate_hz"] = a.rate_hz;
  m["seed"] = a.seed;
  m["heartbeat_stagger"] = a.heartbeat_stagger;
  m["aircraft"] = s.exercise.aircraft.size();
  m["listeners"] = s.listeners;
  m["crowd"] = a.crowd ? nlohmann::ordered_json{{"count", a.crowd->count},
                                                {"area_km", a.crowd->area_km},
                                                {"seed", a.crowd->seed}}
                       : nlohmann::ordered_json(nullptr);
  m["configurations"] = s.grid;
  m["axes"] = axes;
  m["first"] = range.begin;
  m["end"] = range.end;
  m["live_s"] = options.live_s ? nlohmann::ordered_json(*options.live_s) : nullptr;
  return m;
}

void prepare_directory(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (!std::filesystem::is_directory(dir)) {
    throw UsageError("--out: cannot create directory " + dir.string() +
                     (error ? ": " + error.message() : ""));
  }
}

// report.md and plots/ from the directory's files, by node/sweep_report.py
void make_report(const std::filesystem::path& dir) {
  run_python_script("the report (node/sweep_report.py)", kSweepReportScript, {dir.string()});
}

// --merge DIR... --out DIR: the parts' files checked and joined, as one run would have written
// them, then the report
int merge(const SweepOptions& options) {
  if (!options.out) throw UsageError("--merge: expected --out DIR");
  merge_parts(options.merge, *options.out);
  make_report(*options.out);
  if (!options.quiet) std::fprintf(stderr, "sweep: merged into %s\n", options.out->c_str());
  return 0;
}

}  // namespace

int sweep(const SweepOptions& options) {
  if (!options.merge.empty()) {
    if (!options.scenario.empty()) throw UsageError("--merge: expected no SCENARIO with --merge");
    return merge(options);
  }
  if (options.scenario.empty()) {
    throw UsageError("sweep: expected a SCENARIO.toml, or --merge DIR... --out DIR");
  }

  const Scenario s = load_scenario(options);
  const IndexRange range = shard_range(options.shard, s.grid);
  check_memory(s, range);
  const std::filesystem::path dir =
      options.out.value_or(std::filesystem::path("out") / "sweep" / options.scenario.stem());
  prepare_directory(dir);
  const std::size_t jobs =
      options.jobs ? options.jobs : std::max(1u, std::thread::hardware_concurrency());

  std::vector<ConfigurationResult> results;
  try {
    results = run_grid(s, range, jobs, options.quiet);
  } catch (const std::bad_alloc&) {
    throw RunError("sweep: out of memory running " + std::to_string(range.end - range.begin) +
                   " configurations of " + std::to_string(s.exercise.aircraft.size()) +
                   " aircraft at once; run the grid in parts with --shard K/N");
  }
  {
    PartialFiles files(dir);
    write_results(files, s, results);
    write_text(files.path("sweep.json"), manifest(options, s, range).dump(2) + "\n");
    files.commit();
  }
  if (options.live_s) {
    std::vector<LiveConfiguration> live;
    for (const ConfigurationResult& r : results) {
      LiveConfiguration& l = live.emplace_back();
      l.configuration = r.configuration;
      l.simulated_pdus.assign(r.loads.size(), 0);
      for (const SendEvent& e : r.timeline) {
        if (e.t_s <= *options.live_s + 1e-9) ++l.simulated_pdus[e.aircraft];
      }
    }
    run_live(options.scenario, s.exercise, *options.live_s, live, dir, options.quiet);
  }

  // the report covers the whole grid: a shard's waits for --merge
  if (range.begin == 0 && range.end == s.grid) make_report(dir);
  if (!options.quiet) {
    std::fprintf(stderr, "sweep: %zu configurations of %zu aircraft into %s\n", results.size(),
                 s.exercise.aircraft.size(), dir.c_str());
  }
  return 0;
}

}  // namespace disnode::node
