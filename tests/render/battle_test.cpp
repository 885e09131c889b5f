// Tests render/renderer.hpp on a battle: explosions, tracers and missiles where a pinhole camera
// (or the map's scale) puts them, in every view; an explosion's growth and its end; a missile's
// least length on screen; smoke and fire plumes behind their entity (and along its trail); a
// destroyed aircraft darkened; bad values drawing nothing. Each is found as the pixels of its
// colour that the same frame without it lacks.

#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "render/camera.hpp"
#include "render/mesh.hpp"
#include "tests/render/fixtures.hpp"

namespace disnode::render {
namespace {

using Eigen::Vector3d;

using test::kAspect;
using test::kCx;
using test::kCy;
using test::kHeight;
using test::kWidth;
constexpr double kHueTol = 0.08;  // normalised colour of a force's paint, shaded or a line

// what each drawing is painted in: fire (yellow to orange), tracer yellow, plume grey
bool fire(const Rgba8& p) {
  return p.r >= 200 && p.r - p.b >= 80 && p.g >= p.b;
}
bool tracer_yellow(const Rgba8& p) {
  return p.r >= 200 && p.g >= 180 && p.b <= 140;
}
bool force_hue(const Rgba8& p, std::uint8_t force, double tol = kHueTol) {
  const Eigen::Vector3d c(p.r, p.g, p.b);
  return c.norm() > 30 &&
         (c.normalized() - force_colour(force).cast<double>().normalized()).norm() < tol;
}
// red, whatever the haze: the opposing force's paint far off (nothing else in these scenes is)
bool reddish(const Rgba8& p) {
  return p.r >= p.g + 60 && p.r >= p.b + 60;
}

// the pixels of with that satisfy is and differ from without (the frame without the thing),
// within a box (the whole frame by default)
struct Found {
  int count = 0;
  Eigen::AlignedBox2i box;
};
Found added(const Image& with, const Image& without, const std::function<bool(const Rgba8&)>& is,
            int x0 = 0, int y0 = 0, int x1 = kWidth - 1, int y1 = kHeight - 1) {
  Found found;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (is(with.at(x, y)) && !(with.at(x, y) == without.at(x, y))) {
        ++found.count;
        found.box.extend(Eigen::Vector2i(x, y));
      }
    }
  }
  return found;
}

// the pixels of a frame that satisfy is
Found matching(const Image& frame, const std::function<bool(const Rgba8&)>& is) {
  Found found;
  for (int y = 0; y < frame.height; ++y) {
    for (int x = 0; x < frame.width; ++x) {
      if (!is(frame.at(x, y))) continue;
      ++found.count;
      found.box.extend(Eigen::Vector2i(x, y));
    }
  }
  return found;
}

// one friendly jet flying north at 600 m, west of the runway, with the given view (the tower
// watching it)
WorldSnapshot jet_world(View view) {
  WorldSnapshot world;
  world.time_s = 20;
  EntitySnapshot own;
  own.id = 1;
  own.label = "VIPER1";
  own.shape = Shape::small_jet;
  own.force_id = force_friendly;
  own.position_ned_m = Vector3d(-2600, 0, -600);
  world.entities.push_back(own);
  world.camera.view = view;
  world.camera.piloted_id = 1;
  world.camera.tower_target_id = 1;
  world.hud = {0, 0, 0, 150, 600, 1.0};
  return world;
}

// the focal length of a perspective pose in this test's frames, pixels
double focal_px(const CameraPose& pose) {
  return 0.5 * kHeight / std::tan(0.5 * pose.vfov_rad);
}

// the point d_m along a perspective camera's axis that a pinhole camera images at x_px right of
// and y_px below the frame's centre
Vector3d at_pixel(const CameraPose& pose, double d_m, double x_px, double y_px) {
  const double m_per_px = d_m / focal_px(pose);
  return pose.position_ned_m + d_m * pose.camera_to_ned.col(0) +
         x_px * m_per_px * pose.camera_to_ned.col(1) + y_px * m_per_px * pose.camera_to_ned.col(2);
}

// the chase camera looks at the jet it follows, which fills the frame's centre: things are put
// this many pixels above the centre (up is negative), clear of it
constexpr double kAboveJet_px = -120;

EntitySnapshot missile(std::uint64_t id, std::uint8_t force, const Vector3d& position_ned_m,
                       double heading_deg) {
  EntitySnapshot m;
  m.id = id;
  m.shape = Shape::missile;
  m.force_id = force;
  m.position_ned_m = position_ned_m;
  m.attitude_body_to_ned = test::euler_attitude(heading_deg * kRadPerDeg, 0, 0);
  return m;
}

// the same things near the jet in every view: each adds its colour that the frame without it
// lacks, and an explosion once it has lasted kExplosionLifetime_s adds nothing at all
class EveryView : public ::testing::TestWithParam<View> {};

TEST_P(EveryView, ShowsExplosionsTracersAndMissiles) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(GetParam());
  const Image without = renderer.render(bare);
  const std::string view(view_name(GetParam()));

  // a place in view: above the followed jet (chase), ahead (cockpit), halfway to the watched
  // one (tower, whose view is a few tens of metres wide there), beside it (map)
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const Vector3d jet = bare.entities[0].position_ned_m;
  const double to_jet_m = (jet - pose.position_ned_m).norm();
  Vector3d near_jet = jet + Vector3d(300, 25, 0);
  if (GetParam() == View::chase) near_jet = at_pixel(pose, 300, 0, kAboveJet_px);
  if (GetParam() == View::cockpit) near_jet = at_pixel(pose, 300, 40, -40);
  if (GetParam() == View::tower) near_jet = at_pixel(pose, 0.5 * to_jet_m, 0, -120);

  WorldSnapshot world = bare;
  world.explosions.push_back({near_jet, 0.3, 12});
  EXPECT_GE(added(renderer.render(world), without, fire).count, 10) << view;
  world.explosions[0].age_s = kExplosionLifetime_s;
  EXPECT_EQ(renderer.render(world).rgba, without.rgba) << view;

  world = bare;
  for (int k = 0; k < 5; ++k) {
    const Vector3d head = near_jet + Vector3d(0, 4.0 * k, 0);
    world.tracers.push_back({head, head - Vector3d(0, 3, 0)});  // flying east
  }
  EXPECT_GE(added(renderer.render(world), without, tracer_yellow).count, 5) << view;

  world = bare;
  world.entities.push_back(missile(2, force_opposing, near_jet, 90));
  EXPECT_GE(added(renderer.render(world), without, reddish).count, 3) << view;
  EXPECT_EQ(matching(without, reddish).count, 0) << view;
}

INSTANTIATE_TEST_SUITE_P(Battle, EveryView,
                         ::testing::Values(View::cockpit, View::chase, View::tower, View::map),
                         [](const auto& param_info) {
                           return std::string(view_name(param_info.param));
                         });

TEST(Battle, ExplosionGrowsAndFadesWhereThePinholeCameraPutsIt) {
  // 300 m ahead of the chase camera, imaged 80 px right of the centre and above the jet: a
  // disc there of radius R (1 - 0.7 (1 - t)^2) at age t lifetimes, R = 15 m
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(View::chase);
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const double focal = focal_px(pose);
  const Image without = renderer.render(bare);
  constexpr double kRadius_m = 15, kAhead_m = 300, kRight_px = 80;
  const Vector3d centre = at_pixel(pose, kAhead_m, kRight_px, kAboveJet_px);
  const double centre_x = kCx + kRight_px;
  const int row = kCy + static_cast<int>(kAboveJet_px);
  double last_radius_px = 0;
  for (const double t : {0.1, 0.5, 0.9}) {
    WorldSnapshot world = bare;
    world.explosions.push_back({centre, t * kExplosionLifetime_s, kRadius_m});
    const Image& frame = renderer.render(world);
    const double radius_px = focal * kRadius_m * (1 - 0.7 * (1 - t) * (1 - t)) / kAhead_m;
    const Found changed = added(
        frame, without, [](const Rgba8&) { return true; }, 0, row, kWidth - 1, row);
    ASSERT_GT(changed.count, 0) << t;
    EXPECT_NEAR(0.5 * (changed.box.min().x() + changed.box.max().x() + 1), centre_x, 1.5) << t;
    EXPECT_NEAR(0.5 * (changed.box.max().x() - changed.box.min().x() + 1), radius_px,
                0.1 * radius_px + 1.5)
        << t;
    EXPECT_GT(radius_px, last_radius_px);
    last_radius_px = radius_px;

    // yellow-orange while young, at its centre; dimmer (more of the sky through it) as it fades
    const Rgba8 middle = frame.at(static_cast<int>(centre_x), row);
    if (t < 0.6) {
      EXPECT_TRUE(fire(middle)) << t << ": " << int(middle.r) << " " << int(middle.g) << " "
                                << int(middle.b);
    }
  }

  // gone at its lifetime, and never drawn before it started
  for (const double age_s : {kExplosionLifetime_s, -0.1}) {
    WorldSnapshot world = bare;
    world.explosions.push_back({centre, age_s, kRadius_m});
    EXPECT_EQ(renderer.render(world).rgba, without.rgba) << age_s;
  }
}

TEST(Battle, FarExplosionKeepsItsLeastSize) {
  // 10 km away a 5 m fireball would be half a pixel across; it is drawn a few pixels wide
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(View::chase);
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const Image without = renderer.render(bare);
  WorldSnapshot world = bare;
  world.explosions.push_back({at_pixel(pose, 10000, 0, kAboveJet_px), 0.2, 5});
  const Found changed = added(renderer.render(world), without, [](const Rgba8&) { return true; });
  ASSERT_GT(changed.count, 0);
  EXPECT_GE(changed.box.sizes().minCoeff() + 1, 5);
  EXPECT_LE(changed.box.sizes().maxCoeff() + 1, 12);
  EXPECT_TRUE(changed.box.contains(Eigen::Vector2i(kCx, kCy + static_cast<int>(kAboveJet_px))));
}

TEST(Battle, TracerIsAYellowLineWhereThePinholeCameraPutsIt) {
  // a round crossing 100 m ahead of the chase camera, imaged from 100 px left of the centre to
  // 100 px right of it, above the jet: a yellow line along that row, two pixels wide
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(View::chase);
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const Image without = renderer.render(bare);
  WorldSnapshot world = bare;
  world.tracers.push_back(
      {at_pixel(pose, 100, 100, kAboveJet_px), at_pixel(pose, 100, -100, kAboveJet_px)});
  const Image& frame = renderer.render(world);
  const Found yellow = added(frame, without, tracer_yellow);
  const int row = kCy + static_cast<int>(kAboveJet_px);
  ASSERT_GT(yellow.count, 0);
  EXPECT_NEAR(yellow.box.min().x(), kCx - 100, 2);
  EXPECT_NEAR(yellow.box.max().x(), kCx + 100, 2);
  EXPECT_GE(yellow.box.min().y(), row - 2);
  EXPECT_LE(yellow.box.max().y(), row + 1);
  for (int x = kCx - 90; x <= kCx + 90; x += 10) {
    EXPECT_TRUE(tracer_yellow(frame.at(x, row)) || tracer_yellow(frame.at(x, row - 1))) << x;
  }
}

TEST(Battle, MissileAt200MetresIsDrawnInItsForceColourAtItsPlace) {
  // crossing 200 m ahead of the chase camera, imaged 60 px right of the centre, above the jet
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(View::chase);
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const Eigen::Vector2i at(kCx + 60, kCy + static_cast<int>(kAboveJet_px));
  const Image without = renderer.render(bare);
  for (const std::uint8_t force : {force_friendly, force_opposing, force_neutral}) {
    WorldSnapshot world = bare;
    world.entities.push_back(missile(2, force, at_pixel(pose, 200, 60, kAboveJet_px), 90));
    const Found painted = added(
        renderer.render(world), without, [force](const Rgba8& p) { return force_hue(p, force); },
        at.x() - 12, at.y() - 6, at.x() + 12, at.y() + 6);
    EXPECT_GE(painted.count, 4) << int(force);
    EXPECT_TRUE(painted.box.contains(at) || painted.box.exteriorDistance(at) <= 2) << int(force);
  }
}

TEST(Battle, MissileNearIsAsLongAsThePinholeCameraSaysAndFarAtLeastAFewPixels) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, false);
  const double length_m = shape_dimensions(Shape::missile).length_m;
  for (const double d_m : {40.0, 3000.0}) {
    // (3 km of haze shifts the hue)
    const double tol = d_m < 100 ? kHueTol : 2.5 * kHueTol;
    const auto paint = [tol](const Rgba8& p) { return force_hue(p, force_opposing, tol); };
    // crossing the cockpit's line of sight, seen side on
    const WorldSnapshot bare = test::piloted_snapshot(0, 0, 0, 500);
    const CameraPose pose = camera_pose(bare, kAspect, {});
    const Image without = renderer.render(bare);
    WorldSnapshot world = bare;
    world.entities.push_back(missile(2, force_opposing, at_pixel(pose, d_m, 0, 0), 90));
    const Found painted = added(renderer.render(world), without, paint);
    ASSERT_GT(painted.count, 0) << d_m;
    const double drawn_px = painted.box.sizes().x() + 1;
    const double true_px = focal_px(pose) * length_m / d_m;  // 0.4 px at 3 km
    if (d_m < 100) {
      EXPECT_NEAR(drawn_px, true_px, 0.2 * true_px);
    } else {
      EXPECT_GE(drawn_px, 6);
      EXPECT_LE(drawn_px, 12);
    }
  }
}

TEST(Battle, TowerZoomsOnAMissileItIsTold) {
  // the tower's subject may be a missile: zoomed in on it as on an aircraft, in its colour
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world;
  world.camera.view = View::tower;
  world.entities.push_back(
      missile(5, force_opposing, kDefaultTowerNed_m + Vector3d(2000, 0, -200), 90));
  world.camera.tower_target_id = 5;
  const Found painted = matching(renderer.render(world), reddish);
  ASSERT_GT(painted.count, 0);
  EXPECT_GE(painted.box.sizes().x() + 1, 40);
  EXPECT_TRUE(painted.box.contains(Eigen::Vector2i(kCx, kCy)) ||
              painted.box.exteriorDistance(Eigen::Vector2i(kCx, kCy)) < 10);
}

// the tower watching a jet 2 km north of it and 200 m up, flying east (right as seen from the
// tower): its plume trails to the left of it, or along its trail
struct Plume : ::testing::Test {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world;
  double px_per_m = 0;

  Plume() {
    world.camera.view = View::tower;
    EntitySnapshot jet;
    jet.id = 3;
    jet.shape = Shape::small_jet;
    jet.force_id = force_friendly;
    jet.position_ned_m = kDefaultTowerNed_m + Vector3d(2000, 0, -200);
    jet.attitude_body_to_ned = test::euler_attitude(90 * kRadPerDeg, 0, 0);
    world.entities.push_back(jet);
    const CameraPose pose = camera_pose(world, kAspect, {});
    px_per_m = focal_px(pose) / (jet.position_ned_m - pose.position_ned_m).norm();
  }

  // the pixels greyer than without (less colourful, changed), in a box around a point x_m to
  // the right of the jet and y_m below it, half_m wide each way
  int greyer(const Image& with, const Image& without, double x_m, double y_m, double half_m) const {
    const int x = kCx + static_cast<int>(x_m * px_per_m),
              y = kCy + static_cast<int>(y_m * px_per_m);
    const int half = static_cast<int>(half_m * px_per_m);
    const auto colourful = [](const Rgba8& p) {
      return std::max({p.r, p.g, p.b}) - std::min({p.r, p.g, p.b});
    };
    int n = 0;
    for (int yy = y - half; yy <= y + half; ++yy) {
      for (int xx = x - half; xx <= x + half; ++xx) {
        n += colourful(with.at(xx, yy)) + 8 < colourful(without.at(xx, yy));
      }
    }
    return n;
  }
};

TEST_F(Plume, SmokingJetTrailsGreyBehindItThatACleanOneDoesNot) {
  const double length_m = shape_dimensions(Shape::small_jet).length_m;
  const Image clean = renderer.render(world);
  world.entities[0].smoking = true;
  const Image smoking = renderer.render(world);
  // behind it: one and two lengths left of the jet; nothing ahead of it or above it
  EXPECT_GT(greyer(smoking, clean, -length_m, 0, 0.1 * length_m), 10);
  EXPECT_GT(greyer(smoking, clean, -2 * length_m, 0, 0.1 * length_m), 10);
  EXPECT_EQ(greyer(smoking, clean, 1.5 * length_m, 0, 0.3 * length_m), 0);
  EXPECT_EQ(greyer(smoking, clean, 0, -1.5 * length_m, 0.3 * length_m), 0);
  EXPECT_EQ(matching(smoking, fire).count, 0);  // smoke only

  // on fire: orange just behind it, then the same smoke
  world.entities[0].flaming = true;
  const Image flaming = renderer.render(world);
  EXPECT_GT(added(flaming, smoking, fire).count, 10);
  EXPECT_GT(greyer(flaming, clean, -2 * length_m, 0, 0.1 * length_m), 10);
}

TEST_F(Plume, FollowsTheTrailWhereThereIsOne) {
  // a trail straight down (it climbed vertically here): the plume hangs below the jet, not
  // behind its nose
  const double length_m = shape_dimensions(Shape::small_jet).length_m;
  const Vector3d p = world.entities[0].position_ned_m;
  world.entities[0].trail_ned_m = {p + Vector3d(0, 0, 200), p + Vector3d(0, 0, 100)};
  const Image clean = renderer.render(world);
  world.entities[0].smoking = true;
  const Image smoking = renderer.render(world);
  EXPECT_GT(greyer(smoking, clean, 0, 1.5 * length_m, 0.1 * length_m), 10);
  EXPECT_EQ(greyer(smoking, clean, -1.5 * length_m, 0, 0.3 * length_m), 0);
}

TEST(Battle, DestroyedAircraftIsDarkerInTheSameHue) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, false);
  WorldSnapshot world = test::piloted_snapshot(0, 0, 0, 500);
  EntitySnapshot other;
  other.id = 8;
  other.shape = Shape::large_jet;
  other.force_id = force_opposing;
  other.position_ned_m = at_pixel(camera_pose(world, kAspect, {}), 60, 0, 0);
  other.attitude_body_to_ned = test::euler_attitude(90 * kRadPerDeg, 0, 0);
  world.entities.push_back(other);
  const Rgba8 intact = renderer.render(world).at(kCx, kCy);
  for (const int damage : {1, 2}) {
    world.entities[1].damage = static_cast<std::uint8_t>(damage);
    EXPECT_EQ(renderer.render(world).at(kCx, kCy), intact) << int(damage);
  }
  world.entities[1].damage = 3;
  const Rgba8 destroyed = renderer.render(world).at(kCx, kCy);
  EXPECT_LT(destroyed.r + destroyed.g + destroyed.b, 0.5 * (intact.r + intact.g + intact.b));
  EXPECT_TRUE(force_hue(destroyed, force_opposing));
}

TEST(Battle, MapShowsEachWhereItsScalePutsIt) {
  // two aircraft 600 m either side of the runway: the map centres on the runway at its least
  // height, so that a point (north, east) is at column cx + east / m_per_px, row cy - north /
  // m_per_px
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const double m_per_px = 2 * CameraSettings{}.map_min_half_height_m / kHeight;
  WorldSnapshot bare;
  bare.camera.view = View::map;
  for (const double east_m : {-600.0, 600.0}) {
    EntitySnapshot e;
    e.id = bare.entities.size() + 1;
    e.position_ned_m = Vector3d(0, east_m, -500);
    bare.entities.push_back(e);
  }
  const Image without = renderer.render(bare);
  const auto near = [&](const Found& found, double north_m, double east_m, int within_px) {
    const Eigen::Vector2i at(kCx + static_cast<int>(std::lround(east_m / m_per_px)),
                             kCy - static_cast<int>(std::lround(north_m / m_per_px)));
    return found.count > 0 &&
           (found.box.contains(at) || found.box.exteriorDistance(at) <= within_px);
  };

  WorldSnapshot world = bare;
  world.explosions.push_back({Vector3d(800, -300, -500), 0.2, 10});
  const Found blast = added(renderer.render(world), without, fire);
  EXPECT_GE(blast.count, 9);
  EXPECT_TRUE(near(blast, 800, -300, 1));
  EXPECT_LE(blast.box.sizes().maxCoeff() + 1, 12);  // a symbol, not a blot

  world = bare;
  world.tracers.push_back({Vector3d(-800, 300, -500), Vector3d(-815, 300, -500)});
  const Found round = added(renderer.render(world), without, tracer_yellow);
  EXPECT_GE(round.count, 3);  // 15 m is under 2 px here; stretched to a few
  EXPECT_TRUE(near(round, -800, 300, 2));

  world = bare;
  world.entities.push_back(missile(9, force_opposing, Vector3d(-800, -300, -500), 90));
  const Found dart = added(renderer.render(world), without,
                           [](const Rgba8& p) { return force_hue(p, force_opposing); });
  EXPECT_TRUE(near(dart, -800, -300, 1));
  EXPECT_GE(dart.box.sizes().x() + 1, 10);  // east-west, about half an aircraft symbol
  EXPECT_LE(dart.box.sizes().y() + 1, 8);
}

TEST(Battle, BadValuesDrawNothing) {
  // non-finite positions, a negative or non-finite radius or age: as if absent, no crash
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  const WorldSnapshot bare = jet_world(View::chase);
  const Image without = renderer.render(bare);
  const CameraPose pose = camera_pose(bare, kAspect, {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Vector3d p = at_pixel(pose, 200, 0, kAboveJet_px);
  WorldSnapshot world = bare;
  world.explosions = {{Vector3d(nan, 0, 0), 0.5, 10},
                      {p, nan, 10},
                      {p, 0.5, -3},
                      {p, 0.5, nan},
                      {p, std::numeric_limits<double>::infinity(), 10}};
  world.tracers = {{Vector3d(nan, 0, 0), p}, {p, Vector3d(0, nan, 0)}};
  EXPECT_EQ(renderer.render(world).rgba, without.rgba);

  // a smoking entity with a broken trail still draws, its plume up to the break
  world = bare;
  EntitySnapshot jet = world.entities[0];
  jet.id = 2;
  jet.position_ned_m = p;
  jet.smoking = true;
  jet.trail_ned_m = {Vector3d(nan, nan, nan), p - Vector3d(10, 0, 0)};
  world.entities.push_back(jet);
  EXPECT_NO_THROW(renderer.render(world));
}

TEST(Battle, SameBattleSameBytes) {
  Renderer& renderer = test::shared_renderer(kWidth, kHeight, true);
  WorldSnapshot world = jet_world(View::chase);
  const CameraPose pose = camera_pose(world, kAspect, {});
  world.entities[0].flaming = true;
  for (int k = 0; k < 8; ++k) {
    world.explosions.push_back({at_pixel(pose, 150 + 40 * k, 20 * k - 80, -100), 0.2 * k, 12});
    world.tracers.push_back({at_pixel(pose, 120, 10 * k, -50), at_pixel(pose, 110, 10 * k, -45)});
    world.entities.push_back(
        missile(10 + k, force_opposing, at_pixel(pose, 300 + 200 * k, 30 * k, -80), 45));
    world.entities.back().smoking = k % 2 == 0;
  }
  const Image first = renderer.render(world);
  EXPECT_EQ(renderer.render(world).rgba, first.rgba);
}

}  // namespace
}  // namespace disnode::render
