#pragma once
// `disnode plot` (and `disnode fly --plot`): PNG time histories of a run's CSV, one per aircraft,
// drawn by matplotlib through /usr/bin/python3 (node/plot_run.py, built into the program);
// with --linear, the linear model's response to the same controls over them (dashed).

#include <filesystem>
#include <optional>

namespace disnode::node {

struct PlotOptions {
  std::filesystem::path run;                      // the CSV of `disnode fly`
  std::optional<int> id;                          // only this aircraft
  std::filesystem::path out = ".";                // DIR/aircraft_<id>.png
  bool linear = false;                            // overlay the linear model's response
  std::optional<std::filesystem::path> exercise;  // what the run flew, for --linear
  int width = 1000, height = 1400;                // pixels
};

// Writes the plots (and, with linear, DIR/aircraft_<id>_linear.csv); returns the exit status.
// Throws config::ParseError or UsageError on bad input, std::runtime_error when the plotter
// cannot run (matplotlib missing: the message says how to install it).
int plot(const PlotOptions& options);

}  // namespace disnode::node
