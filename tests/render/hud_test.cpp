// Tests render/hud.hpp on rendered frames: the HUD's pixels are found by comparing a frame with
// the HUD against the same frame without it, and located against predictions from the stated
// scales and a pinhole camera (independent of the HUD code), and against the scene's own
// horizon. Text is found by matching FreeType's own glyphs.

#include "render/hud.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <optional>
#include <string>

#include "render/font.hpp"
#include "render/scene.hpp"
#include "tests/render/fixtures.hpp"

namespace disnode::render {
namespace {

constexpr int kScreenWidth = 640, kScreenHeight = 480;
constexpr double kScreenCx = 320, kScreenCy = 240;  // the screen centre, pixels
constexpr double kLineTol_px = 0.75;                // a line's measured centre vs prediction
constexpr double kHorizonTol_px = 1.0;              // the scene's sky/ground boundary vs prediction
constexpr double kHudCoverage = 0.5;  // a pixel is HUD where it is this far to HUD green
constexpr double kAltitude_m = 100;   // low: the ground's far edge is 0.1 deg down
constexpr int kWindow_px = 40;        // lines are searched this far from the prediction

// how much of each pixel of a HUD frame is HUD green (0..1), given the HUD-less frame: the
// pixel is modelled as HUD green over the background, or over the background darkened by the
// HUD's shadow, whichever fits better
struct HudCoverage {
  int width = 0, height = 0;
  std::vector<double> alpha;

  HudCoverage(const Image& with, const Image& without) : width(with.width), height(with.height) {
    const Colour hud = hud_colour(), shadow = hud_shadow_colour();
    const Eigen::Vector3d green = 255.0 * Eigen::Vector3d(hud[0], hud[1], hud[2]);
    const Eigen::Vector3d black = 255.0 * Eigen::Vector3d(shadow[0], shadow[1], shadow[2]);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const Rgba8 p = with.at(x, y), b = without.at(x, y);
        const Eigen::Vector3d pixel(p.r, p.g, p.b), plain(b.r, b.g, b.b);
        double best_alpha = 0, best_residual = 1e300;
        const Eigen::Vector3d shadowed = plain + shadow[3] * (black - plain);
        for (const Eigen::Vector3d& under : {plain, shadowed}) {
          const Eigen::Vector3d to_green = green - under;
          const double a =
              std::clamp((pixel - under).dot(to_green) / to_green.squaredNorm(), 0.0, 1.0);
          const double residual = (pixel - (under + a * to_green)).norm();
          if (residual < best_residual) {
            best_residual = residual;
            best_alpha = a;
          }
        }
        alpha.push_back(best_alpha);
      }
    }
  }
  double at(int x, int y) const { return alpha[static_cast<std::size_t>(y * width + x)]; }
  bool hud(int x, int y) const { return at(x, y) > kHudCoverage; }
  bool inked(int x, int y) const { return hud(x, y); }  // for test::find_text
};

// the coverage-weighted centre, in pixel coordinates, of the one run of HUD pixels along a
// column (rows from..to) or a row (columns from..to); nothing when there is none or several
std::optional<double> line_centre(const HudCoverage& c, bool along_column, int fixed, int from,
                                  int to) {
  const auto alpha = [&](int i) { return along_column ? c.at(fixed, i) : c.at(i, fixed); };

  // the runs of pixels that are mostly HUD
  std::vector<std::pair<int, int>> runs;
  for (int i = from; i <= to; ++i) {
    if (alpha(i) <= kHudCoverage) continue;
    if (!runs.empty() && runs.back().second == i - 1) {
      runs.back().second = i;
    } else {
      runs.push_back({i, i});
    }
  }
  if (runs.size() != 1) return std::nullopt;

  // the centre, counting the antialiased pixels either side
  double sum = 0, weight = 0;
  for (int i = std::max(from, runs[0].first - 2); i <= std::min(to, runs[0].second + 2); ++i) {
    sum += alpha(i) * (i + 0.5);
    weight += alpha(i);
  }
  return sum / weight;
}

// the first row from the top, in column x, that is not sky: sky pixels are blue-dominant, the
// ground (hazed or not) green-dominant; the scene's own horizon
int scene_horizon_row(const Image& frame, int x) {
  for (int y = 0; y < frame.height; ++y) {
    const Rgba8 p = frame.at(x, y);
    if (p.g >= p.b) return y;
  }
  return frame.height;
}

class Hud : public ::testing::Test {
 protected:
  Renderer& with_hud = test::shared_renderer(kScreenWidth, kScreenHeight, true);
  Renderer& without_hud = test::shared_renderer(kScreenWidth, kScreenHeight, false);
  const HudScale& scale = with_hud.hud_scale();
  // the pinhole camera's focal length from the field of view alone
  double focal_px = 0.5 * kScreenHeight / std::tan(0.5 * 60 * kRadPerDeg);

  // the HUD's coverage and the HUD-less frame for a snapshot
  std::pair<HudCoverage, Image> render(const WorldSnapshot& world) {
    Image plain = without_hud.render(world);
    return {HudCoverage(with_hud.render(world), plain), plain};
  }
};

TEST_F(Hud, ScaleIsTheStatedOne) {
  EXPECT_DOUBLE_EQ(scale.unit_px, 1.0);
  EXPECT_NEAR(scale.focal_px, focal_px, 1e-9);
  EXPECT_NEAR(scale.ladder_offset_px(10 * kRadPerDeg, 0), 73.30, 0.01);  // the header's figure
  EXPECT_NEAR(scale.focal_px * kRadPerDeg, 7.255, 0.001);
  EXPECT_NEAR(scale.heading_offset_px(355 * kRadPerDeg, 0), 5 * kHeadingPxPerDeg, 1e-9);
  EXPECT_NEAR(scale.heading_offset_px(5 * kRadPerDeg, 350 * kRadPerDeg), -15 * kHeadingPxPerDeg,
              1e-9);
  // every length scales with the frame height
  EXPECT_DOUBLE_EQ(hud_scale(128, 96, 60).unit_px, 0.2);
  EXPECT_EQ(hud_scale(128, 96, 60).font_px, kHudMinFontPx);
  EXPECT_EQ(hud_scale(1280, 960, 60).font_px, 2 * kHudFontPxAt480);
}

TEST_F(Hud, LevelFlightPutsTheHorizonOnTheCentreRowAndOnTheScenesHorizon) {
  const auto [hud, plain] = render(test::piloted_snapshot(0, 0, 0, kAltitude_m));
  for (const int x : {170, 470}) {
    const std::optional<double> row = line_centre(hud, true, x, 80, 400);
    ASSERT_TRUE(row) << "no single horizon line in column " << x;  // the whole ladder field
    EXPECT_NEAR(*row, kScreenCy, kLineTol_px);
    EXPECT_NEAR(scene_horizon_row(plain, x), kScreenCy, kHorizonTol_px);
  }
}

TEST_F(Hud, PitchUpTenDegreesMovesTheHorizonDownByTheStatedPixels) {
  const double expected = kScreenCy + focal_px * std::tan(10 * kRadPerDeg);  // 73.3 px down
  const auto [up, plain_up] = render(test::piloted_snapshot(0, 10 * kRadPerDeg, 0, kAltitude_m));
  const auto [down, plain_down] =
      render(test::piloted_snapshot(0, -10 * kRadPerDeg, 0, kAltitude_m));
  for (const int x : {170, 470}) {
    const std::optional<double> row_up = line_centre(up, true, x, 80, 400);
    const std::optional<double> row_down = line_centre(down, true, x, 80, 400);
    ASSERT_TRUE(row_up && row_down);
    EXPECT_NEAR(*row_up, expected, kLineTol_px);
    EXPECT_NEAR(*row_down, 2 * kScreenCy - expected, kLineTol_px);
    // conformal: the HUD horizon lies on the scene's horizon
    EXPECT_NEAR(scene_horizon_row(plain_up, x), expected, kHorizonTol_px);
    EXPECT_NEAR(scene_horizon_row(plain_down, x), 2 * kScreenCy - expected, kHorizonTol_px);
  }
}

TEST_F(Hud, PitchScaleIsConformalNotLinear) {
  // at 20 deg the tangent and a linear scale differ by 6 px
  const double expected = kScreenCy + focal_px * std::tan(20 * kRadPerDeg);
  const auto [hud, plain] = render(test::piloted_snapshot(0, 20 * kRadPerDeg, 0, kAltitude_m));
  const std::optional<double> row =
      line_centre(hud, true, 170, static_cast<int>(expected) - kWindow_px, 404);
  ASSERT_TRUE(row);
  EXPECT_NEAR(*row, expected, kLineTol_px);
  EXPECT_NEAR(scene_horizon_row(plain, 170), expected, kHorizonTol_px);
}

TEST_F(Hud, RollNinetyStandsTheHorizonVertical) {
  const auto [hud, plain] = render(test::piloted_snapshot(0, 0, 90 * kRadPerDeg, kAltitude_m));
  for (const int y : {90, 95, 385, 390}) {
    const std::optional<double> column = line_centre(hud, false, y, 170, 470);
    ASSERT_TRUE(column) << "no single horizon line in row " << y;
    EXPECT_NEAR(*column, kScreenCx, kLineTol_px) << "row " << y;
  }
  // nothing horizontal left where the level horizon was
  int level = 0;
  for (int x = 170; x <= 470; ++x) level += std::abs(x - kScreenCx) > 110 && hud.hud(x, 240);
  EXPECT_EQ(level, 0);
}

TEST_F(Hud, RollRightLiftsTheHorizonsRightEndAsTheSceneDoes) {
  const auto [hud, plain] = render(test::piloted_snapshot(0, 0, 30 * kRadPerDeg, kAltitude_m));
  const double rise = 150 * std::tan(30 * kRadPerDeg);
  // near the predicted rows: further along the columns the rolled ladder labels cross them
  const int up = static_cast<int>(kScreenCy - rise), down = static_cast<int>(kScreenCy + rise);
  const std::optional<double> right = line_centre(hud, true, 470, up - kWindow_px, up + kWindow_px);
  const std::optional<double> left =
      line_centre(hud, true, 170, down - kWindow_px, down + kWindow_px);
  ASSERT_TRUE(right && left);
  // measured along a column, a line of slope 30 deg is 2/sqrt(3) thicker, same centre
  EXPECT_NEAR(*right, kScreenCy - rise, kLineTol_px);
  EXPECT_NEAR(*left, kScreenCy + rise, kLineTol_px);
  EXPECT_NEAR(scene_horizon_row(plain, 470), kScreenCy - rise, kHorizonTol_px + 0.5);
  EXPECT_NEAR(scene_horizon_row(plain, 170), kScreenCy + rise, kHorizonTol_px + 0.5);
}

TEST_F(Hud, Heading355Puts000RightOfThePointer) {
  const GlyphAtlas font(kHudFont, scale.font_px);
  const test::TextMask zeros(font, "000");
  const int baseline = static_cast<int>(scale.heading_label_baseline_px);
  const double label_width = font.text_width("000");

  // the whole tape row is searched; 000 must be found 5 deg right of the pointer at 355, and
  // 5 deg left of it at 005
  for (const auto& [heading_deg, offset_deg] : {std::pair{355.0, 5.0}, std::pair{5.0, -5.0}}) {
    const auto [hud, plain] = render(test::piloted_snapshot(heading_deg * kRadPerDeg, 0, 0));
    const test::Match m = test::find_text(hud, zeros, 100, 500, baseline - 1, baseline + 1);
    const double centre = m.pen_x + 0.5 * label_width;
    EXPECT_LT(m.mismatch, test::kGoodMatch) << "heading " << heading_deg;
    EXPECT_NEAR(centre, kScreenCx + offset_deg * kHeadingPxPerDeg, 1.0)
        << "heading " << heading_deg;
    EXPECT_EQ(m.baseline, baseline);
  }

  // and at 355 the label left of the pointer is not 000 (it is 350)
  const auto [hud, plain] = render(test::piloted_snapshot(355 * kRadPerDeg, 0, 0));
  const int left_pen =
      static_cast<int>(std::lround(kScreenCx - 5 * kHeadingPxPerDeg - 0.5 * label_width));
  EXPECT_GT(test::find_text(hud, zeros, left_pen - 1, left_pen + 1, baseline, baseline).mismatch,
            0.3);
  EXPECT_LT(test::find_text(hud, test::TextMask(font, "350"), left_pen - 1, left_pen + 1, baseline,
                            baseline)
                .mismatch,
            test::kGoodMatch);
}

TEST_F(Hud, AbsurdValuesStillDraw) {
  // NaN and huge values from a bad snapshot draw something, and never a crash
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 100);
  world.hud = {std::nan(""), 1e300,  -std::numeric_limits<double>::infinity(),
               1e300,        -1e300, std::nan("")};
  const auto [hud, plain] = render(world);
  int drawn = 0;
  for (const double a : hud.alpha) drawn += a > kHudCoverage;
  EXPECT_GT(drawn, 1000);
}

TEST_F(Hud, BoxedReadoutsShowKnotsFeetAndG) {
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 1000);
  world.hud.airspeed_mps = 128.61;  // 250.0 kt
  world.hud.load_factor_g = 2.46;
  const auto [hud, plain] = render(world);
  const GlyphAtlas font(kHudFont, scale.font_px);
  const int mid = static_cast<int>(kScreenCy) + font.digit_height() / 2;
  // airspeed left of the left tape, altitude right of the right tape, both on the centre row
  EXPECT_LT(test::find_text(hud, test::TextMask(font, "250"), 40, 110, mid - 2, mid + 2).mismatch,
            test::kGoodMatch);
  EXPECT_LT(test::find_text(hud, test::TextMask(font, "3281"), 530, 600, mid - 2, mid + 2).mismatch,
            test::kGoodMatch);
  // the load factor, one decimal, under the airspeed tape
  EXPECT_LT(test::find_text(hud, test::TextMask(font, "G 2.5"), 60, 150, 385, 400).mismatch,
            test::kGoodMatch);
  EXPECT_GT(test::find_text(hud, test::TextMask(font, "G 1.0"), 60, 150, 385, 400).mismatch,
            test::kGoodMatch);
}

TEST_F(Hud, WeaponsAndDamageReadUnderTheAltitudeTape) {
  // centred under the altitude tape (210 units right of the centre), under the pitch ladder's
  // field (the first baseline 185 units below the centre), the damage one line (font size + 4
  // units) under it
  const GlyphAtlas font(kHudFont, scale.font_px);
  const int baseline = static_cast<int>(kScreenCy) + 185;
  const int next_line = baseline + font.pixel_size() + 4;
  const auto centre_pen = [&](const std::string& text) {
    return static_cast<int>(std::lround(kScreenCx + 210 - 0.5 * font.text_width(text)));
  };
  const auto found = [&](const HudCoverage& hud, const std::string& text, int line) {
    const int pen = centre_pen(text);
    return test::find_text(hud, test::TextMask(font, text), pen - 2, pen + 2, line - 1, line + 1)
        .mismatch;
  };

  // none carried, no damage: no HUD there at all
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 1000);
  {
    const auto [hud, plain] = render(world);
    int drawn = 0;
    for (int y = baseline - 20; y <= next_line + 8; ++y) {
      for (int x = 400; x < kScreenWidth; ++x) drawn += hud.hud(x, y);
    }
    EXPECT_EQ(drawn, 0);
  }

  world.hud.gun_rounds = 200;
  world.hud.missiles = 2;
  world.hud.damage = 2;
  {
    const auto [hud, plain] = render(world);
    EXPECT_LT(found(hud, "GUN 200  MSL 2", baseline), test::kGoodMatch);
    EXPECT_LT(found(hud, "DAMAGE MODERATE", next_line), test::kGoodMatch);
  }

  // only what is carried; destroyed; no gun and no damage leaves the missiles alone
  world.hud.missiles.reset();
  world.hud.damage = 3;
  {
    const auto [hud, plain] = render(world);
    EXPECT_LT(found(hud, "GUN 200", baseline), test::kGoodMatch);
    EXPECT_GT(found(hud, "GUN 200  MSL 2", baseline), test::kGoodMatch);
    EXPECT_LT(found(hud, "DAMAGE DESTROYED", next_line), test::kGoodMatch);
  }
  world.hud.gun_rounds.reset();
  world.hud.missiles = 0;
  world.hud.damage = 0;
  {
    const auto [hud, plain] = render(world);
    EXPECT_LT(found(hud, "MSL 0", baseline), test::kGoodMatch);
    int below = 0;
    for (int y = baseline + 6; y <= next_line + 8; ++y) {
      for (int x = 400; x < kScreenWidth; ++x) below += hud.hud(x, y);
    }
    EXPECT_EQ(below, 0);
  }
}

TEST(HudStores, StayInsideANarrowFrame) {
  // 400x480: centred under the tape the weapons line would run 40 px past the right edge; its
  // glyphs (everything right of the centre below the ladder's field) end 12 units inside it
  const HudScale narrow = hud_scale(400, 480, 60);
  const GlyphAtlas font(kHudFont, narrow.font_px);
  OverlayBatch batch(font);
  HudValues values;
  values.gun_rounds = 511;
  values.missiles = 4;
  build_hud(values, narrow, batch);
  float right = 0;
  for (const OverlayVertex& v : batch.vertices()) {
    if (v.x > 200 && v.y > 240 + 165) right = std::max(right, v.x);
  }
  EXPECT_LE(right, 400 - 12);
  EXPECT_GE(right, 400 - 12 - 2);  // the last glyph's ink ends at most its bearing short
}

}  // namespace
}  // namespace disnode::render
