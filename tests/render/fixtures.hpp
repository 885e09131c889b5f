#pragma once
// Shared by the render tests: attitudes from Euler angles (an independent path from the
// renderer's quaternion use), snapshots, one renderer per size (shader compilation on llvmpipe
// is the slow part), and image helpers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "dynamics/units.hpp"
#include "render/error.hpp"
#include "render/font.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"

namespace disnode::render::test {

// The frame most tests draw: 640 x 480, its centre, its aspect ratio.
inline constexpr int kWidth = 640, kHeight = 480;
inline constexpr int kCx = 320, kCy = 240;
inline constexpr double kAspect = 4.0 / 3.0;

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

// Text found: at most this many mismatched pixels per inked pixel.
inline constexpr double kGoodMatch = 0.10;

// The text's mask as FreeType draws it with atlas's font, pen at (0, baseline).
struct TextMask {
  int width = 0, height = 0, top = 0;  // top: rows above the baseline
  std::vector<bool> inked;
  int ink = 0;

  TextMask(const GlyphAtlas& atlas, const std::string& text) {
    width = atlas.text_width(text) + 2;
    top = atlas.pixel_size();
    height = top + 1;  // digits, capitals and most small letters: nothing below the baseline
    inked.assign(static_cast<std::size_t>(width * height), false);
    int pen = 0;
    for (const char ch : text) {
      const Glyph& g = atlas.glyph(ch);
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          const int tx = pen + g.bearing_x + x, ty = top - g.bearing_y + y;
          const bool on = atlas.coverage()[static_cast<std::size_t>(
                              (g.atlas_y + y) * atlas.width() + g.atlas_x + x)] > 127;
          if (on && tx >= 0 && tx < width && ty >= 0 && ty < height) {
            inked[static_cast<std::size_t>(ty * width + tx)] = true;
            ++ink;
          }
        }
      }
      pen += g.advance;
    }
  }
};

// Where a text was found and how well it matched.
struct Match {
  int pen_x = 0, baseline = 0;
  double mismatch = 1;  // mismatched pixels per inked pixel
};

// The pen position in the search box (pens x0..x1, baselines base0..base1) where the frame's
// text pixels best match the text; frame has width, height and inked(x, y).
template <typename Frame>
Match find_text(const Frame& frame, const TextMask& t, int x0, int x1, int base0, int base1) {
  Match best;
  for (int base = base0; base <= base1; ++base) {
    for (int pen = x0; pen <= x1; ++pen) {
      int wrong = 0;
      for (int ty = 0; ty < t.height; ++ty) {
        for (int tx = 0; tx < t.width; ++tx) {
          const int x = pen + tx, y = base - t.top + ty;
          const bool on =
              x >= 0 && x < frame.width && y >= 0 && y < frame.height && frame.inked(x, y);
          wrong += on != t.inked[static_cast<std::size_t>(ty * t.width + tx)];
        }
      }
      const double score = static_cast<double>(wrong) / t.ink;
      if (score < best.mismatch) best = {pen, base, score};
    }
  }
  return best;
}

// The pixels of a frame at least half covered by white (captions, the map's bar and arrow) over
// the ground: every channel at least kWhiteLevel.
inline constexpr int kWhiteLevel = 150;
struct WhitePixels {
  const Image& image;
  int width = image.width, height = image.height;
  bool inked(int x, int y) const {
    const Rgba8 p = image.at(x, y);
    return std::min({p.r, p.g, p.b}) >= kWhiteLevel;
  }
};

}  // namespace disnode::render::test
