// Tests render/renderer.hpp on whole frames: sky and ground, an aircraft ahead in its force
// colour where a pinhole camera puts it, trails and map labels where they belong, determinism,
// bad input, and small golden images of each view.

#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "render/error.hpp"
#include "render/font.hpp"
#include "render/hud.hpp"
#include "render/map.hpp"
#include "render/mesh.hpp"
#include "render/scene.hpp"
#include "tests/render/fixtures.hpp"

namespace disnode::render {
namespace {

using Eigen::Vector3d;
using test::error_of;

using test::kCx;
using test::kCy;
using test::kHeight;
using test::kWidth;
constexpr double kChromaTol = 0.04;      // normalised colour of a shaded, barely fogged face
constexpr double kGoldenBudget = 0.005;  // golden images: share of pixels allowed to differ
constexpr int kGoldenLsb = 2;            // and by how much before a pixel counts
constexpr int kGoldenWidth = 128, kGoldenHeight = 96;

Eigen::Vector3d rgb(const Rgba8& p) {
  return {double(p.r), double(p.g), double(p.b)};
}

// the pixels of a frame lighter in all than in the same frame without some text (over a pale
// sky the text is not much brighter in every channel; its shadow only darkens)
struct Lighter {
  const Image& with;
  const Image& without;
  int width = with.width, height = with.height;
  bool inked(int x, int y) const {
    const Rgba8 a = with.at(x, y), b = without.at(x, y);
    return (a.r + a.g + a.b) - (b.r + b.g + b.b) > 40;
  }
};

// the fabricated exercise of the golden images and the README pictures (below)
WorldSnapshot golden_world(View view);

// the pixels of a frame brighter in every channel than in the same frame without some text:
// that text (its shadow only darkens)
struct Brighter {
  const Image& with;
  const Image& without;
  int width = with.width, height = with.height;
  bool inked(int x, int y) const {
    const Rgba8 a = with.at(x, y), b = without.at(x, y);
    return std::min({a.r - b.r, a.g - b.g, a.b - b.b}) > 40;
  }
};

TEST(Renderer, SkyAboveTheHorizonAndGroundBelowInLevelFlight) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, false);
  const Image& level = renderer.render(test::piloted_snapshot(0, 0, 0, 300));
  for (const int x : {40, kCx, 600}) {
    const Eigen::Vector3d sky = rgb(level.at(x, kCy - 60));
    const Eigen::Vector3d ground = rgb(level.at(x, kCy + 60));
    EXPECT_GT(sky.z(), sky.x() + 30) << x;  // blue
    EXPECT_GT(sky.z(), sky.y()) << x;
    EXPECT_GT(ground.y(), ground.z()) << x;  // green-brown
    EXPECT_GT(ground.y(), ground.x()) << x;
  }

  // upside down, the sky is below
  const Image& inverted = renderer.render(test::piloted_snapshot(0, 0, 180 * kRadPerDeg, 300));
  const Eigen::Vector3d below = rgb(inverted.at(kCx, kCy + 60));
  const Eigen::Vector3d above = rgb(inverted.at(kCx, kCy - 60));
  EXPECT_GT(below.z(), below.x() + 30);
  EXPECT_GT(above.y(), above.z());
}

TEST(Renderer, AircraftAheadAppearsAtTheCentreInItsForceColour) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, false);
  constexpr double kAhead_m = 60;
  const double focal_px = 0.5 * kHeight / std::tan(30 * kRadPerDeg);
  for (const Shape shape : {Shape::small_jet, Shape::light_propeller, Shape::large_jet}) {
    for (const std::uint8_t force : {force_friendly, force_opposing, force_neutral}) {
      // a crossing aircraft (heading east) on the line of sight, seen side on
      WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 500);
      const CameraPose eye = camera_pose(world, 4.0 / 3.0, {});
      EntitySnapshot other;
      other.id = 8;
      other.shape = shape;
      other.force_id = force;
      other.position_ned_m = eye.position_ned_m + Vector3d(kAhead_m, 0, 0);
      other.attitude_body_to_ned = test::euler_attitude(90 * kRadPerDeg, 0, 0);
      world.entities.push_back(other);
      const Image& frame = renderer.render(world);

      // the centre pixel has the paint's hue (shading scales all channels alike)
      const Eigen::Vector3d centre = rgb(frame.at(kCx, kCy)).normalized();
      const Eigen::Vector3d paint = force_colour(force).cast<double>().normalized();
      EXPECT_LT((centre - paint).norm(), kChromaTol)
          << "shape " << int(shape) << " force " << int(force) << ": " << centre.transpose();

      // along the centre row the paint spans about the aircraft's length at that distance
      int first = -1, last = -1;
      for (int x = 0; x < kWidth; ++x) {
        if ((rgb(frame.at(x, kCy)).normalized() - paint).norm() < 2 * kChromaTol) {
          if (first < 0) first = x;
          last = x;
        }
      }
      const double expected_px = focal_px * shape_dimensions(shape).length_m / kAhead_m;
      EXPECT_LT(first, kCx);
      EXPECT_GT(last, kCx);
      EXPECT_NEAR(last - first + 1, expected_px, 0.2 * expected_px) << int(shape);
    }
  }
}

TEST(Renderer, FarMeshKeepsTheAircraftsColourAndPlace) {
  // the same airliner 40 m ahead, drawn with the far mesh forced: same hue at the centre
  RenderSettings settings;
  settings.width = 128;
  settings.height = 96;
  settings.hud = false;
  settings.far_detail_below_px = 1e9;
  Renderer far(settings);
  Renderer& near = test::shared_renderer(128, 96, false);
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 500);
  EntitySnapshot other;
  other.id = 8;
  other.shape = Shape::large_jet;
  other.force_id = force_opposing;
  other.position_ned_m = camera_pose(world, 4.0 / 3.0, {}).position_ned_m + Vector3d(40, 0, 0);
  other.attitude_body_to_ned = test::euler_attitude(90 * kRadPerDeg, 0, 0);
  world.entities.push_back(other);
  const Eigen::Vector3d paint = force_colour(force_opposing).cast<double>().normalized();
  const Image& full_frame = near.render(world);
  EXPECT_LT((rgb(full_frame.at(64, 48)).normalized() - paint).norm(), kChromaTol);
  const Image& far_frame = far.render(world);
  EXPECT_LT((rgb(far_frame.at(64, 48)).normalized() - paint).norm(), kChromaTol);
  EXPECT_NE(far_frame.rgba, full_frame.rgba);  // it is another mesh
}

TEST(Renderer, TrailAndMapLabelAppearWhereTheyBelong) {
  // two aircraft 600 m either side of the runway's centreline: the map centres on the runway
  // and spans its minimum height, so pixels follow from the settings alone
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const double metres_per_px = 2 * CameraSettings{}.map_min_half_height_m / kHeight;
  const auto column = [&](double east_m) {
    return kCx + static_cast<int>(std::lround(east_m / metres_per_px));
  };
  WorldSnapshot world;
  world.camera.view = View::map;
  for (const double east_m : {-600.0, 600.0}) {
    EntitySnapshot e;
    e.id = world.entities.size() + 1;
    e.position_ned_m = Vector3d(0, east_m, -500);
    e.attitude_body_to_ned = test::euler_attitude(90 * kRadPerDeg, 0, 0);
    world.entities.push_back(e);
  }
  const Image bare = renderer.render(world);

  // a trail from 300 m west of the centreline: drawn halfway along, nothing north of it
  world.entities[1].trail_ned_m = {Vector3d(0, -300, -500), Vector3d(0, 0, -500)};
  const Image trail = renderer.render(world);
  EXPECT_GT(test::channel_difference(trail.at(column(-150), kCy), bare.at(column(-150), kCy)), 20);
  EXPECT_GT(test::channel_difference(trail.at(column(300), kCy), bare.at(column(300), kCy)), 20);
  EXPECT_EQ(trail.at(column(-150), kCy - 40), bare.at(column(-150), kCy - 40));

  // the label sits right of its symbol, on its row
  world.entities[1].trail_ned_m.clear();
  world.entities[1].label = "ALPHA";
  const Image labelled = renderer.render(world);
  int changed = 0, misplaced = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (test::channel_difference(labelled.at(x, y), bare.at(x, y)) == 0) continue;
      ++changed;
      misplaced += x < column(600) + 10 || std::abs(y - kCy) > 24;  // two lines
    }
  }
  EXPECT_GT(changed, 50);
  EXPECT_EQ(misplaced, 0);

  // the call sign, and under it the altitude and heading
  const GlyphAtlas atlas(kHudFont, renderer.hud_scale().font_px);
  const Brighter label{labelled, bare};
  const int x0 = column(600) + 10, x1 = column(600) + 40;
  EXPECT_LT(
      test::find_text(label, test::TextMask(atlas, "ALPHA"), x0, x1, kCy - 12, kCy + 4).mismatch,
      test::kGoodMatch);
  EXPECT_LT(
      test::find_text(label, test::TextMask(atlas, "500 m hdg 090"), x0, x1, kCy + 6, kCy + 22)
          .mismatch,
      test::kGoodMatch);
}

TEST(Renderer, MapLabelsKeepOffTheTimeStamp) {
  // two aircraft in opposite corners, the map's margin narrowed so that one sits just under the
  // time stamp, where a label on its row would cover the stamp's lower half
  RenderSettings settings;
  settings.camera.map_margin = 1.05;
  Renderer renderer(settings);
  WorldSnapshot world;
  world.camera.view = View::map;
  world.time_s = 20;
  for (const double sign : {1.0, -1.0}) {
    EntitySnapshot e;
    e.id = world.entities.size() + 1;
    e.position_ned_m = Vector3d(sign * 1960, sign * -2700, -500);
    e.force_id = force_friendly;  // blue: not white like the stamp
    world.entities.push_back(e);
  }
  const Image bare = renderer.render(world);
  world.entities[0].label = "ALPHA";
  const Image labelled = renderer.render(world);

  // the stamp: the white pixels of the unlabelled frame's top-left corner
  const test::WhitePixels white{bare};
  Eigen::AlignedBox2i stamp;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 200; ++x) {
      if (white.inked(x, y)) stamp.extend(Eigen::Vector2i(x, y));
    }
  }
  ASSERT_FALSE(stamp.isEmpty());
  const Brighter label{labelled, bare};
  int changed = 0, on_stamp = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!label.inked(x, y)) continue;
      ++changed;
      on_stamp += stamp.contains(Eigen::Vector2i(x, y));
    }
  }
  EXPECT_GT(changed, 50);
  EXPECT_EQ(on_stamp, 0) << "stamp " << stamp.min().transpose() << " .. "
                         << stamp.max().transpose();
}

// the map's scale bar, read from the pixels: the longest run of white along a row of the
// bottom-left corner
struct ScaleBarPixels {
  int row = -1, first = 0, last = -1;
};
ScaleBarPixels find_scale_bar(const Image& map) {
  const test::WhitePixels white{map};
  ScaleBarPixels best;
  for (int y = map.height / 2; y < map.height; ++y) {
    for (int x = 0; x < map.width / 2; ++x) {
      if (!white.inked(x, y) || (x > 0 && white.inked(x - 1, y))) continue;
      int end = x;
      while (end + 1 < map.width && white.inked(end + 1, y)) ++end;
      if (end - x > best.last - best.first) best = {y, x, end};
    }
  }
  return best;
}

TEST(Renderer, MapScaleBarIsOneTwoOrFiveAndInsideTheFrameAtEverySize) {
  // the runway alone: the map spans its minimum height, so a pixel is known in metres
  WorldSnapshot world;
  world.camera.view = View::map;
  for (const auto& [w, h] :
       {std::pair{64, 48}, std::pair{100, 75}, std::pair{128, 96}, std::pair{64, 200},
        std::pair{400, 64}, std::pair{640, 480}, std::pair{1280, 800}}) {
    Renderer& renderer = test::shared_renderer(w, h, true);
    const Image& map = renderer.render(world);
    const double metres_per_px = 2 * CameraSettings{}.map_min_half_height_m / h;
    const ScaleBarPixels bar = find_scale_bar(map);
    ASSERT_GE(bar.row, 0) << w << "x" << h;

    // inside the frame: the bar off the left edge and the bottom
    EXPECT_GT(bar.first, 0) << w << "x" << h;
    EXPECT_LT(bar.row, h - 1) << w << "x" << h;

    // its length, less the line's square ends (half its width each), is the 1-2-5 length
    // nearest to it, within a quarter of the width
    const double line_px = std::max(1.0, std::round(2 * renderer.hud_scale().unit_px));
    const double bar_px = bar.last - bar.first + 1 - line_px;
    double length_m = 0;
    for (double decade = 0.01; decade < 1e7; decade *= 10) {
      for (const double step : {1.0, 2.0, 5.0}) {
        const double candidate = step * decade;
        if (length_m == 0 || std::abs(std::log(candidate / metres_per_px / bar_px)) <
                                 std::abs(std::log(length_m / metres_per_px / bar_px))) {
          length_m = candidate;
        }
      }
    }
    EXPECT_NEAR(length_m / metres_per_px, bar_px, 1.5) << w << "x" << h;
    EXPECT_LE(length_m / metres_per_px, 0.25 * w) << w << "x" << h;

    // its label right of it, whole: found, and all of it in the frame
    const GlyphAtlas atlas(kHudFont, renderer.hud_scale().font_px);
    const test::TextMask text(atlas, scale_bar_label(length_m));
    const test::Match m =
        test::find_text(test::WhitePixels{map}, text, bar.last, std::min(w - 1, bar.last + 20),
                        bar.row - 3, std::min(h - 1, bar.row + 3));
    EXPECT_LT(m.mismatch, 0.25) << w << "x" << h << " " << scale_bar_label(length_m);
    EXPECT_LE(m.pen_x + atlas.text_width(scale_bar_label(length_m)), w) << w << "x" << h;
    EXPECT_LT(m.baseline, h) << w << "x" << h;
  }
}

TEST(Renderer, TowerZoomsUntilItsSubjectIsFortyPixelsAcrossFromEverySide) {
  // each shape 2.5 km and 25 km away, nose towards the tower, side on and in between: the pixels
  // that change when only its paint changes span 40 px or more, around the centre
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  for (const Shape shape : {Shape::small_jet, Shape::light_propeller, Shape::large_jet}) {
    for (const double range_m : {2500.0, 25000.0}) {
      for (const double heading_deg : {90.0, 135.0, 180.0}) {
        WorldSnapshot world;
        world.camera.view = View::tower;
        EntitySnapshot e;
        e.id = 3;
        e.shape = shape;
        e.position_ned_m = kDefaultTowerNed_m + Vector3d(0, -range_m, -0.1 * range_m);
        e.attitude_body_to_ned = test::euler_attitude(heading_deg * kRadPerDeg, 0, 0);
        e.force_id = force_friendly;
        world.entities.push_back(e);
        const Image blue = renderer.render(world);
        world.entities[0].force_id = force_opposing;
        const Image& red = renderer.render(world);
        Eigen::AlignedBox2i box;
        for (int y = 0; y < kHeight; ++y) {
          for (int x = 0; x < kWidth; ++x) {
            if (!(blue.at(x, y) == red.at(x, y))) box.extend(Eigen::Vector2i(x, y));
          }
        }
        ASSERT_FALSE(box.isEmpty()) << int(shape) << " " << range_m << " " << heading_deg;
        EXPECT_GE(box.sizes().maxCoeff() + 1, 40)
            << int(shape) << " " << range_m << " " << heading_deg;
        EXPECT_TRUE(box.contains(Eigen::Vector2i(kCx, kCy)) ||
                    box.exteriorDistance(Eigen::Vector2i(kCx, kCy)) < 10)
            << int(shape) << " " << range_m << " " << heading_deg;
      }
    }
  }
}

TEST(Renderer, ChaseAndCockpitFramesCarryTheCallSignAndTimeBottomLeft) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const GlyphAtlas atlas(kHudFont, renderer.hud_scale().font_px);
  for (const View view : {View::chase, View::cockpit}) {
    WorldSnapshot world = golden_world(view);
    world.time_s = 20.04;
    const Image& frame = renderer.render(world);
    const test::WhitePixels white{frame};
    // in the corner: 12 px from the left, the baseline 12 px plus the descent from the bottom
    const test::Match found = test::find_text(white, test::TextMask(atlas, "VIPER1  t 20.0 s"), 4,
                                              24, kHeight - 24, kHeight - 8);
    EXPECT_LT(found.mismatch, test::kGoodMatch) << view_name(view);
    EXPECT_GT(test::find_text(white, test::TextMask(atlas, "BEAR  t 21.5 s"), 4, 24, kHeight - 24,
                              kHeight - 8)
                  .mismatch,
              test::kGoodMatch)
        << view_name(view);
  }
}

TEST(Renderer, AFrozenExerciseSaysSoBesideTheTimeInEveryView) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const GlyphAtlas atlas(kHudFont, renderer.hud_scale().font_px);
  const test::TextMask frozen_mask(atlas, "FROZEN");
  for (const View view : {View::chase, View::cockpit, View::map, View::tower}) {
    WorldSnapshot world = golden_world(view);
    world.time_s = 20.04;
    const Image running = renderer.render(world);
    world.frozen = true;
    const Image& frozen = renderer.render(world);
    // what the frozen frame has and the running one has not: the word, after the time, in the
    // bottom corner (chase, cockpit) or the top one (map, tower)
    const bool bottom = view == View::chase || view == View::cockpit;
    const Lighter added{frozen, running};
    const test::Match found = test::find_text(added, frozen_mask, 4, kWidth / 2,
                                              bottom ? kHeight - 24 : 0, bottom ? kHeight - 8 : 40);
    // (over the tower view's pale sky the word's anti-aliased rim matches the mask less well:
    // 0.15 of its pixels, against under 0.1 over the ground; nothing at all matches 1.0)
    EXPECT_LT(found.mismatch, 2 * test::kGoodMatch) << view_name(view);
    const Lighter none{running, running};
    EXPECT_EQ(test::find_text(none, frozen_mask, 4, kWidth / 2, 0, kHeight - 8).mismatch, 1.0)
        << view_name(view);
  }
}

TEST(Renderer, MapLabelAtTheFramesEdgeGoesLeftOfItsSymbol) {
  // one aircraft 20 km east: the map centres 10 km east and fits that in the width with its
  // margin, which puts the symbol 10 km / (2 h / 480) right of the centre
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const CameraSettings settings;
  const double half_height_m = 0.5 * settings.map_margin * 20000 / (4.0 / 3.0);
  const int symbol_x = kCx + static_cast<int>(10000 / (2 * half_height_m / kHeight));
  WorldSnapshot world;
  world.camera.view = View::map;
  EntitySnapshot e;
  e.id = 1;
  e.position_ned_m = Vector3d(0, 20000, -500);
  world.entities.push_back(e);
  const Image bare = renderer.render(world);
  world.entities[0].label = "ALPHA";
  const Image labelled = renderer.render(world);
  int changed = 0, right_of_symbol = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (test::channel_difference(labelled.at(x, y), bare.at(x, y)) == 0) continue;
      ++changed;
      right_of_symbol += x >= symbol_x;
    }
  }
  EXPECT_GT(changed, 50);
  EXPECT_EQ(right_of_symbol, 0);
}

TEST(Renderer, MapShowsTheRunwayNorthSouthAtTheCentre) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world;
  world.camera.view = View::map;
  const Image& map = renderer.render(world);
  const Eigen::Vector3d asphalt = 255.0 * runway_colour().cast<double>();
  const double metres_per_px = 2 * CameraSettings{}.map_min_half_height_m / kHeight;
  const int half_length_px = static_cast<int>(0.5 * kRunwayLength_m / metres_per_px);
  // on the centre column, runway from end to end (asphalt or paint, never grass)
  for (const int dy : {-half_length_px + 20, -100, 60, half_length_px - 20}) {
    const Eigen::Vector3d p = rgb(map.at(kCx, kCy + dy));
    EXPECT_TRUE((p - asphalt).norm() < 30 || p.minCoeff() > 180) << dy << ": " << p.transpose();
  }
  // grass beside it, and beyond its ends
  for (const auto& [x, y] : {std::pair{kCx - 40, kCy}, std::pair{kCx, kCy - half_length_px - 20}}) {
    const Eigen::Vector3d p = rgb(map.at(x, y));
    EXPECT_GT((p - asphalt).norm(), 30);
    EXPECT_GT(p.y(), p.z());
  }
}

TEST(Renderer, SameSnapshotSameBytes) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world =
      test::piloted_snapshot(10 * kRadPerDeg, 3 * kRadPerDeg, 20 * kRadPerDeg, 800);
  const Image first = renderer.render(world);
  const Image second = renderer.render(world);
  EXPECT_EQ(first.rgba, second.rgba);
  world.hud.heading_rad += kRadPerDeg;
  EXPECT_NE(renderer.render(world).rgba, first.rgba);
}

TEST(Renderer, ViewsThatNeedAnAircraftSayWhenThereIsNone) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world;
  world.camera.view = View::cockpit;
  EXPECT_NE(error_of([&] { renderer.render(world); }).find("needs a piloted aircraft"),
            std::string::npos);
  world.camera.view = View::chase;
  EXPECT_NE(error_of([&] { renderer.render(world); }).find("chase view needs an aircraft"),
            std::string::npos);
  // tower and map draw an empty world
  for (const View v : {View::tower, View::map}) {
    world.camera.view = v;
    EXPECT_EQ(error_of([&] { renderer.render(world); }), "");
  }
}

TEST(Renderer, BadSizesAndMissingFontsAreErrors) {
  EXPECT_NE(error_of([] { Renderer r({.width = 0, .height = 480}); }).find("0x480"),
            std::string::npos);
  EXPECT_NE(error_of([] { Renderer r({.width = 640, .height = 100000}); }).find("maximum"),
            std::string::npos);
  RenderSettings settings{.width = 32, .height = 32};
  settings.hud_font = "/nonexistent/font.ttf";
  EXPECT_NE(error_of([&] { Renderer r(settings); }).find("/nonexistent/font.ttf"),
            std::string::npos);
  // a context of another size than the settings
  EXPECT_NE(error_of([] {
              Renderer r({.width = 32, .height = 32}, std::make_unique<OsMesaContext>(16, 16));
            }).find("16x16"),
            std::string::npos);
}

// the fabricated exercise of the golden images and the README pictures: a pair of jets
// diving towards runway 36, an airliner crossing, a light aircraft on short final, one
// unknown, one airliner parked on the apron
WorldSnapshot golden_world(View view) {
  WorldSnapshot world;
  world.time_s = 20;
  const auto add = [&](std::uint64_t id, const char* label, Shape shape, std::uint8_t force,
                       const Vector3d& position, double heading_deg, double pitch_deg,
                       double roll_deg, const Vector3d& velocity_mps) {
    EntitySnapshot e;
    e.id = id;
    e.label = label;
    e.shape = shape;
    e.force_id = force;
    e.position_ned_m = position;
    e.attitude_body_to_ned = test::euler_attitude(heading_deg * kRadPerDeg, pitch_deg * kRadPerDeg,
                                                  roll_deg * kRadPerDeg);
    for (int k = 8; k >= 1 && velocity_mps.norm() > 0; --k) {
      e.trail_ned_m.push_back(position - 2.0 * k * velocity_mps);
    }
    world.entities.push_back(e);
  };
  add(1, "VIPER1", Shape::small_jet, force_friendly, {-2600, 0, -600}, 0, -20, 0, {140, 0, 50});
  add(2, "VIPER2", Shape::small_jet, force_friendly, {-2540, 60, -585}, 0, -20, 4, {140, 0, 50});
  add(3, "BEAR", Shape::large_jet, force_opposing, {-300, 900, -900}, 270, 0, -20, {0, -120, 0});
  add(4, "CUB", Shape::light_propeller, force_neutral, {-1800, 5, -40}, 2, 2, -3, {35, 0, 2});
  add(5, "GHOST", Shape::generic, force_other, {400, 300, -450}, 200, 0, 25, {-90, -30, 0});
  add(6, "HEAVY", Shape::large_jet, force_friendly, {-40, 245, -4.2}, 180, 0, 0, {0, 0, 0});
  world.camera.view = view;
  world.camera.piloted_id = 1;
  if (view == View::tower) world.camera.tower_target_id = 4;  // the tower watches the landing
  world.hud = {0, -20 * kRadPerDeg, 0, 150, 600, 1.0};
  return world;
}

class Golden : public ::testing::TestWithParam<View> {};

TEST_P(Golden, MatchesTheStoredImageWithinTheBudget) {
  const std::string name(view_name(GetParam()));
  const std::filesystem::path golden =
      std::filesystem::path(DISNODE_SOURCE_DIR) / "tests/render/golden" / ("view_" + name + ".png");
  const Image& actual =
      test::shared_renderer(kGoldenWidth, kGoldenHeight, true).render(golden_world(GetParam()));

  // DISNODE_UPDATE_GOLDEN=1 rewrites the stored image instead
  if (const char* update = std::getenv("DISNODE_UPDATE_GOLDEN"); update && update[0] == '1') {
    write_png(golden, actual);
    std::cout << "rewrote " << golden << "\n";
    return;
  }
  const Image expected = read_png(golden);
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);

  // count the pixels off by more than the tolerance; keep a diff image
  Image diff = Image::filled(actual.width, actual.height, {0, 0, 0, 255});
  int off = 0;
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const int d = test::channel_difference(actual.at(x, y), expected.at(x, y));
      if (d > kGoldenLsb) {
        ++off;
        diff.set(x, y, {255, static_cast<std::uint8_t>(std::min(255, 4 * d)), 0, 255});
      }
    }
  }
  const int budget = static_cast<int>(kGoldenBudget * actual.width * actual.height);
  if (off > budget) {
    const std::filesystem::path dir = test::output_dir();
    write_png(dir / ("view_" + name + "_actual.png"), actual);
    write_png(dir / ("view_" + name + "_diff.png"), diff);
    ADD_FAILURE() << off << " pixels differ by more than " << kGoldenLsb << " LSB (budget "
                  << budget << ") from " << golden
                  << "\n  actual: " << (dir / ("view_" + name + "_actual.png")).string()
                  << "\n  diff:   " << (dir / ("view_" + name + "_diff.png")).string();
  }
}

INSTANTIATE_TEST_SUITE_P(Views, Golden,
                         ::testing::Values(View::cockpit, View::chase, View::tower, View::map),
                         [](const auto& param_info) {
                           return std::string(view_name(param_info.param));
                         });

// DISNODE_VIEWS_DIR=dir writes the README pictures (640x480) of the fabricated exercise there
TEST(ReadmePictures, WrittenWhenAsked) {
  const char* dir = std::getenv("DISNODE_VIEWS_DIR");
  if (dir == nullptr) GTEST_SKIP() << "set DISNODE_VIEWS_DIR to write view_<name>.png there";
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  for (const View v : {View::cockpit, View::chase, View::tower, View::map}) {
    const std::filesystem::path path =
        std::filesystem::path(dir) / ("view_" + std::string(view_name(v)) + ".png");
    const Image& frame = renderer.render(golden_world(v));
    write_png(path, frame);
    EXPECT_EQ(read_png(path).rgba, frame.rgba) << path;
  }
}

}  // namespace
}  // namespace disnode::render
