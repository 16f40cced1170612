// `kinvis play DIR` in a window (under Xvfb): the bake loops on the shape with its panel, and
// without a display it points to `kinvis play -o`.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "viewer/viewer_run.hpp"

namespace {

namespace fs = std::filesystem;
using ::kinvis::test::kinvis;
using ::kinvis::test::readPng;
using ::kinvis::test::redPixels;
using ::kinvis::test::Rgb;
using ::kinvis::test::windowed;
using Result = ::kinvis::test::RunResult;

TEST(PlayWindow, LoopsTheBakeWithItsPanelAndNoDisplayIsOneLine) {
  REQUIRE_XVFB();
  const fs::path dir = ::kinvis::test::freshDir("play_window");
  const std::string bake = (dir / "bake").string();  // named: GCC 12 warns (-Wrestrict) on "'" + a temporary
  Result r = kinvis("bake 'builtin:sphere?n=16' --particles 1500 --loop 8 --levels 2 --atlas-size 256 --warmup 20 "
                    "--radius 0.6 -o '" + bake + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path shot = dir / "shot.png";
  r = windowed("play", "'" + bake + "' --size 640x360 --particle-color 1,0,0 --frames 12 --screenshot '" +
                           shot.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("played 12 frames"), std::string::npos) << r.output;
  const Rgb img = readPng(shot, 640, 360);
  ASSERT_EQ(img.width, 640);
  // The shape in the middle carries the red particle texture...
  EXPECT_GT(redPixels(img, 320, 640), 200);
  // ...and the panel in the top-left corner is drawn (ImGui's dark window over the background).
  int lightText = 0;
  for (int y = 10; y < 120; ++y)
    for (int x = 12; x < 300; ++x) lightText += img.at(x, y)[1] > 180 ? 1 : 0;
  EXPECT_GT(lightText, 100);

  r = kinvis("play '" + bake + "'", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("display"), std::string::npos) << r.output;
}

}  // namespace
