#pragma once
// Shared by the render tests: attitudes from Euler angles (an independent path from the
// renderer's quaternion use), snapshots, one renderer per size (shader compilation on llvmpipe
// is the slow part), and image helpers.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "dynamics/units.hpp"
#include "render/error.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"

namespace disnode::render::test {

// the message of the Error that f throws, or "" when it throws none
template <typename F>
inline std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Body-to-NED attitude from 3-2-1 Euler angles: yaw about z, then pitch about the new y, then
// roll about the new x.
inline Eigen::Quaterniond euler_attitude(double heading_rad, double pitch_rad, double roll_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

// One piloted small jet at altitude_m over the origin with the given Euler angles, the HUD
// values matching, cockpit view.
inline WorldSnapshot piloted_snapshot(double heading_rad, double pitch_rad, double roll_rad,
                                      double altitude_m = 300) {
  WorldSnapshot world;
  EntitySnapshot own;
  own.id = 7;
  own.label = "OWN";
  own.shape = Shape::small_jet;
  own.force_id = force_friendly;
  own.position_ned_m = Eigen::Vector3d(0, 0, -altitude_m);
  own.attitude_body_to_ned = euler_attitude(heading_rad, pitch_rad, roll_rad);
  world.entities.push_back(own);
  world.camera.view = View::cockpit;
  world.camera.piloted_id = own.id;
  world.hud = {heading_rad, pitch_rad, roll_rad, 150.0, altitude_m, 1.0};
  return world;
}

// A renderer kept for the whole test program, one per (width, height, hud). Never destroyed:
// Mesa tears its own state down in exit handlers that may run before a static's destructor,
// and a context destroyed after that crashes (docs/rendering.md).
inline Renderer& shared_renderer(int width, int height, bool hud = true) {
  static auto* renderers = new std::map<std::tuple<int, int, bool>, std::unique_ptr<Renderer>>;
  auto& slot = (*renderers)[{width, height, hud}];
  if (!slot) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.hud = hud;
    slot = std::make_unique<Renderer>(settings);
  }
  return *slot;
}

// Where failing tests leave their images.
inline std::filesystem::path output_dir() {
  const std::filesystem::path dir = std::filesystem::path(DISNODE_BIN_DIR) / "render_test_output";
  std::filesystem::create_directories(dir);
  return dir;
}

// The largest channel difference between two pixels.
inline int channel_difference(const Rgba8& a, const Rgba8& b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

}  // namespace disnode::render::test
