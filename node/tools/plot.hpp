#pragma once
// `disnode plot` (and `disnode fly --plot`): PNG time histories of a run's CSV, one per aircraft,
// drawn by matplotlib through /usr/bin/python3 (node/plot_run.py, built into the program);
// with --linear, the linear model's response to the same controls over them (dashed).

#include <cstddef>
#include <filesystem>
#include <optional>

namespace disnode::node {

// The smallest --size a plot is drawn at, pixels.
inline constexpr int kMinPlotWidth = 400, kMinPlotHeight = 400;
// The most aircraft one plot draws (one PNG each) unless --id picks one.
inline constexpr std::size_t kMaxPlottedAircraft = 20;

struct PlotOptions {
  std::filesystem::path run;                      // the CSV of `disnode fly`
  std::optional<int> id;                          // only this aircraft
  std::filesystem::path out = ".";                // DIR/aircraft_<id>.png
  bool linear = false;                            // overlay the linear model's response
  std::optional<std::filesystem::path> exercise;  // what the run flew: names the aircraft
  int width = 1000, height = 1400;                // pixels
};

// Writes the plots, DIR/aircraft_<id>.png and .json (what each figure holds), and with linear
// DIR/aircraft_<id>_linear.csv; returns the exit status. Throws config::ParseError or UsageError
// on bad input, RunError when the plotter cannot run (run_python_script's messages).
int plot(const PlotOptions& options);

}  // namespace disnode::node
