// `disnode snapshot` and `disnode run --render`: frames are written, bad render settings are
// clear errors with exit status 2, and the tower shows each demo node's first aircraft.
// (Pixel-level checks of the pictures of fabricated worlds: tests/render/.)

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <algorithm>

#include "config/exercise.hpp"
#include "node/live/snapshot.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "tests/node/command.hpp"

namespace {

namespace fs = std::filesystem;
using disnode::testing::run_disnode;

const std::string kMixed = DISNODE_SOURCE_DIR "/config/exercises/mixed.toml";

class RenderCommands : public disnode::testing::ScratchDirectoryTest {
 protected:
  RenderCommands() : ScratchDirectoryTest("snapshot_test") {}
};

TEST_F(RenderCommands, SnapshotWritesAFrameOfTheAskedSizeForEveryView) {
  for (const char* view : {"cockpit", "chase", "tower", "map"}) {
    const fs::path out = dir_ / (std::string(view) + ".png");
    const auto r = run_disnode("snapshot " + kMixed + " --at 5 --size 160x120 --view " +
                               std::string(view) + " --out " + out.string());
    ASSERT_EQ(r.status, 0) << view << "\n" << r.output;
    const disnode::render::Image image = disnode::render::read_png(out);
    EXPECT_EQ(image.width, 160);
    EXPECT_EQ(image.height, 120);
  }
}

TEST_F(RenderCommands, BadRenderSettingsExitTwoWithAMessage) {
  const fs::path solo_navion = dir_ / "navion_only.toml";
  {
    std::FILE* f = std::fopen(solo_navion.c_str(), "w");
    std::fprintf(f,
                 "[exercise]\naircraft_files = [\"%s/config/aircraft/navion.dat\"]\n"
                 "[[aircraft]]\nid = 2\nstatus = 1\nbank_deg = 20.0\n",
                 DISNODE_SOURCE_DIR);
    std::fclose(f);
  }
  const std::string out = " --out " + (dir_ / "x.png").string();
  const struct {
    std::string args, expected;
  } cases[] = {
      {"snapshot " + kMixed + " --at 1 --size 0x480" + out, "size"},
      {"snapshot " + kMixed + " --at 1 --size 100000x480" + out, "size"},
      {"snapshot " + kMixed + " --at 1 --size wide" + out, "WIDTHxHEIGHT"},
      // a folder that cannot be made: its parent is a file
      {"snapshot " + kMixed + " --at 1 --out " + kMixed + "/x.png", "cannot create the folder"},
      {"snapshot " + solo_navion.string() + " --at 1 --view cockpit" + out, "piloted"},
      {"snapshot " + kMixed + " --at 1 --view sideways" + out, "sideways"},
      {"run " + solo_navion.string() + " --duration 1 --render " + dir_.string() +
           " --view cockpit",
       "piloted"},
      {"run " + kMixed + " --duration 1 --render /proc/forbidden", "/proc/forbidden"},
  };
  for (const auto& c : cases) {
    const auto r = run_disnode(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST_F(RenderCommands, RunWithRenderWritesNumberedFrames) {
  const fs::path frames = dir_ / "frames";
  const auto r = run_disnode("run " + kMixed + " --duration 2 --render " + frames.string() +
                             " --view map --size 160x120 --fps 5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(frames / "frame_000001.png"));
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(frames)) ++count;
  // 10 due in 2 s; a busy machine may skip all but the first, and never draws more than due
  EXPECT_GE(count, 1);
  EXPECT_LE(count, 11);
}

// The tower 20 s into each of the demo's exercises: the pixels that change when only the node's
// first aircraft is repainted (friendly blue to opposing red, no trails) are the aircraft itself;
// they lie around the frame's centre and span at least 40 px.
TEST(TowerView, ShowsTheNodesFirstAircraftAtTwentySecondsInEveryDemoExercise) {
  constexpr int kWidth = 640, kHeight = 480;
  constexpr int kMinAcross_px = 40;  // the aircraft's extent, across or up
  constexpr int kCentreTol_px = 40;  // its pixels' box holds the centre within this
  disnode::render::Renderer renderer({.width = kWidth, .height = kHeight});
  for (const char* name : {"node_a", "node_b", "node_c", "mixed"}) {
    const disnode::config::Exercise exercise = disnode::config::load_exercise(
        std::string(DISNODE_SOURCE_DIR "/config/exercises/") + name + ".toml");
    disnode::render::WorldSnapshot world =
        disnode::node::world_at(exercise, disnode::render::View::tower, 20.0, 0.0, 60.0);
    ASSERT_FALSE(world.entities.empty()) << name;
    ASSERT_EQ(world.entities.front().label, exercise.aircraft.front().marking) << name;
    world.entities.front().force_id = disnode::render::force_friendly;
    const disnode::render::Image blue = renderer.render(world);
    world.entities.front().force_id = disnode::render::force_opposing;
    const disnode::render::Image& red = renderer.render(world);

    int count = 0, left = kWidth, right = -1, top = kHeight, bottom = -1;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        if (blue.at(x, y) == red.at(x, y)) continue;
        ++count;
        left = std::min(left, x);
        right = std::max(right, x);
        top = std::min(top, y);
        bottom = std::max(bottom, y);
      }
    }
    ASSERT_GT(count, 0) << name << ": the aircraft is not in the frame";
    EXPECT_GE(std::max(right - left + 1, bottom - top + 1), kMinAcross_px)
        << name << ": x " << left << ".." << right << ", y " << top << ".." << bottom;
    EXPECT_LE(left, kWidth / 2 + kCentreTol_px) << name;
    EXPECT_GE(right, kWidth / 2 - kCentreTol_px) << name;
    EXPECT_LE(top, kHeight / 2 + kCentreTol_px) << name;
    EXPECT_GE(bottom, kHeight / 2 - kCentreTol_px) << name;
  }
}

}  // namespace
