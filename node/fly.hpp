#pragma once
// `disnode fly`: simulate an exercise's aircraft offline, as fast as possible, into a CSV.

#include <filesystem>
#include <optional>

#include <vector>

#include "dynamics/model.hpp"
#include "node/test_input.hpp"

namespace disnode::node {

// The most frames `disnode fly` computes (--duration times --rate).
inline constexpr double kMaxFlyFrames = 1e9;

struct FlyOptions {
  std::filesystem::path input;  // exercise (.toml) or aircraft data file (.dat)
  double duration_s = 60.0;
  double rate_hz = 60.0;
  std::optional<std::filesystem::path> controls;  // replaces every piloted aircraft's schedule
  dyn::OrientationMethod orientation = dyn::OrientationMethod::quaternion;
  bool renormalise = false;  // scale the quaternion to unit length after each step, besides (8.13)
  std::filesystem::path out = "-";            // CSV; "-" is standard output
  std::optional<std::filesystem::path> pdus;  // pcap of the ESPDUs the send policy emits
  int dis_version = 7;
  std::vector<TestInput> test_inputs;         // added to every piloted aircraft's controls
  std::optional<std::filesystem::path> plot;  // PNG time histories into this directory
  bool plot_linear = false;                   // with the linear model's response over them
};

// Runs the offline flight; returns the process exit status. Throws on bad input (see main.cpp).
int fly(const FlyOptions& options);

}  // namespace disnode::node
