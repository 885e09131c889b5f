// Tests render/overlay.hpp: canvases, line and text geometry, clipped runs.

#include "render/overlay.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <Eigen/Geometry>

namespace disnode::render {
namespace {

constexpr float kPixelTol = 1e-5f;

class Batch : public ::testing::Test {
 protected:
  GlyphAtlas atlas{kMonoBoldFont, 16};
  OverlayBatch batch{atlas};
  Colour white{1, 1, 1, 1};

  Eigen::AlignedBox2f extent() const {
    Eigen::AlignedBox2f box;
    for (const OverlayVertex& v : batch.vertices()) box.extend(Eigen::Vector2f(v.x, v.y));
    return box;
  }
};

TEST(Canvas, RotatedCounterclockwiseAsSeenOnAYDownScreen) {
  // a quarter turn counterclockwise takes the right-hand direction to straight up (-y)
  const Canvas c = Canvas::rotated({100, 50}, 0.5f * std::numbers::pi_v<float>);
  const Eigen::Vector3f right = c.at(10, 0);
  EXPECT_NEAR(right.x(), 100, kPixelTol);
  EXPECT_NEAR(right.y(), 40, kPixelTol);
  const Eigen::Vector3f down = c.at(0, 10);
  EXPECT_NEAR(down.x(), 110, kPixelTol);
  EXPECT_NEAR(down.y(), 50, kPixelTol);
}

TEST_F(Batch, HorizontalLineCoversItsWidthAndSquareEnds) {
  batch.line(Canvas::screen(), {10, 20}, {30, 20}, 2, white);
  EXPECT_EQ(batch.vertices().size(), 6u);
  const Eigen::AlignedBox2f box = extent();
  EXPECT_NEAR(box.min().x(), 9, kPixelTol);
  EXPECT_NEAR(box.max().x(), 31, kPixelTol);
  EXPECT_NEAR(box.min().y(), 19, kPixelTol);
  EXPECT_NEAR(box.max().y(), 21, kPixelTol);
}

TEST_F(Batch, CentredTextStraddlesThePenOnWholePixels) {
  batch.text(Canvas::screen(), "000", 100.3f, 50.6f, Align::centre, white);
  ASSERT_EQ(batch.vertices().size(), 18u);  // three glyph quads
  const float advance = static_cast<float>(atlas.glyph('0').advance);
  const float pen = std::round(100.3f - 1.5f * advance);
  const Glyph& g = atlas.glyph('0');
  // the first glyph's top-left corner: pen + bearing, baseline - bearing, whole pixels
  const OverlayVertex& first = batch.vertices().front();
  EXPECT_FLOAT_EQ(first.x, pen + static_cast<float>(g.bearing_x));
  EXPECT_FLOAT_EQ(first.y, 51.0f - static_cast<float>(g.bearing_y));
  EXPECT_FLOAT_EQ(first.u, static_cast<float>(g.atlas_x) / static_cast<float>(atlas.width()));
  // the last glyph starts two advances on
  const OverlayVertex& last = batch.vertices()[12];
  EXPECT_FLOAT_EQ(last.x, pen + 2 * advance + static_cast<float>(g.bearing_x));
}

TEST_F(Batch, RightAlignedTextEndsAtThePen) {
  batch.text(Canvas::screen(), "12", 200, 10, Align::right, white);
  const float width = static_cast<float>(atlas.text_width("12"));
  EXPECT_LE(extent().max().x(), 200.0f);
  EXPECT_GE(extent().min().x(), 200.0f - width);
}

TEST_F(Batch, SpacesAdvanceWithoutGeometry) {
  batch.text(Canvas::screen(), "   ", 0, 0, Align::left, white);
  EXPECT_TRUE(batch.vertices().empty());
}

TEST_F(Batch, RangesCoverEveryVertexWithClippedRunsKept) {
  batch.rect(Canvas::screen(), 0, 0, 1, 1, white);  // 6 vertices
  batch.begin_clip({1, 2, 3, 4});
  batch.rect(Canvas::screen(), 0, 0, 1, 1, white);
  batch.triangle(Canvas::screen(), {0, 0}, {1, 0}, {0, 1}, white);  // 9 clipped in all
  batch.end_clip();
  batch.line(Canvas::screen(), {0, 0}, {5, 5}, 1, white);  // 6 more
  const std::vector<OverlayRange> ranges = batch.ranges();
  ASSERT_EQ(ranges.size(), 3u);
  EXPECT_EQ(ranges[0].first, 0u);
  EXPECT_EQ(ranges[0].count, 6u);
  EXPECT_FALSE(ranges[0].clip);
  EXPECT_EQ(ranges[1].first, 6u);
  EXPECT_EQ(ranges[1].count, 9u);
  ASSERT_TRUE(ranges[1].clip);
  EXPECT_EQ(ranges[1].clip->height, 4);
  EXPECT_EQ(ranges[2].first, 15u);
  EXPECT_EQ(ranges[2].count, 6u);
}

TEST_F(Batch, SolidShapesSampleTheFullyCoveredTexel) {
  batch.rect(Canvas::screen(), 0, 0, 4, 4, white);
  for (const OverlayVertex& v : batch.vertices()) {
    EXPECT_FLOAT_EQ(v.u * static_cast<float>(atlas.width()),
                    static_cast<float>(atlas.solid_x()) + 0.5f);
    EXPECT_FLOAT_EQ(v.v * static_cast<float>(atlas.height()),
                    static_cast<float>(atlas.solid_y()) + 0.5f);
  }
}

}  // namespace
}  // namespace disnode::render
