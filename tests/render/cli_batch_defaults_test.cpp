// `kinvis render` defaults that follow the view (issue 15): the zoom-aware budget is on, so the
// budget is not spent on the hidden side; `--prefer down:K` runs down the screen, while an
// explicit X,Y,Z stays a world vector; a colour mode a mesh cannot show is an error, not a flat
// colour.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using Result = ::kinvis::test::RunResult;

// Runs `render ARGS` to a PNG and returns its metrics JSON (null on failure).
nlohmann::json renderMetrics(const std::string& name, const std::string& args,
                             const std::string& size = "160x120") {
  const fs::path dir = ::kinvis::test::freshDir("cli_batch_defaults_" + name);
  const Result r = kinvis("render " + args + " --size " + size + " --frames 1 --metrics '" +
                          (dir / "m.json").string() + "' -o '" + (dir / "x.png").string() + "'");
  EXPECT_EQ(r.code, 0) << r.output;
  return r.code == 0 ? readJson(dir / "m.json") : nlohmann::json();
}

const std::string kSphere = "builtin:sphere?n=16 --particles 2000 --warmup 200 ";

TEST(CliBatchDefaults, ViewBudgetIsOnAndMovesParticlesOffTheHiddenSide) {
  // Large enough that 4-pixel sprites do not hide each other in the depth the measure reads.
  const nlohmann::json off = renderMetrics("off", kSphere + "--view-budget off", "640x480");
  const nlohmann::json on = renderMetrics("on", kSphere, "640x480");
  ASSERT_TRUE(off.is_object() && on.is_object());
  EXPECT_FALSE(off["view_budget"].get<bool>());
  EXPECT_TRUE(on["view_budget"].get<bool>());
  // Off: a sphere seen from outside shows less than half of itself.
  EXPECT_LT(off["in_view_fraction"].get<double>(), 0.5);
  EXPECT_GT(on["in_view_fraction"].get<double>(), 0.7);
  EXPECT_EQ(on["particles"], off["particles"]);  // the same budget, spent where it is seen
}

// Looking horizontally with +Z up: the screen's down is world -Z.
const std::string kPrefer =
    "builtin:sphere?n=16 --particles 1000 --warmup 120 --rules prefer --camera up=0,0,1,el=0 ";

TEST(CliBatchDefaults, PreferDownRunsDownTheScreen) {
  const nlohmann::json down = renderMetrics("down", kPrefer + "--prefer down:0.3");
  ASSERT_TRUE(down.is_object());
  EXPECT_GT(down["screen_down_flow"].get<double>(), 0.4);
}

TEST(CliBatchDefaults, ExplicitPreferVectorStaysAWorldVector) {
  // World -Y is horizontal in this view: no flow down the screen, however strong.
  const nlohmann::json world = renderMetrics("world", kPrefer + "--prefer 0,-1,0:0.3");
  ASSERT_TRUE(world.is_object());
  EXPECT_NEAR(world["screen_down_flow"].get<double>(), 0.0, 0.1);
}

TEST(CliBatchDefaults, PreferDownWithoutAWeightKeepsTheDefaultWeight) {
  const nlohmann::json down = renderMetrics("down_default", kPrefer + "--prefer down");
  ASSERT_TRUE(down.is_object());
  EXPECT_GT(down["screen_down_flow"].get<double>(), 0.2);
}

TEST(CliBatchDefaults, PreferRulesDefaultDirectionIsDownTheView) {
  // The direction the viewer's "prefer" switch starts with: +Y up here, so world -Z (the old
  // default) would be along the view axis, not down the screen.
  const nlohmann::json m =
      renderMetrics("rule_default",
                    "builtin:sphere?n=16 --particles 1000 --warmup 120 --rules prefer "
                    "--set prefer.k=0.3 --camera el=0");
  ASSERT_TRUE(m.is_object());
  EXPECT_GT(m["screen_down_flow"].get<double>(), 0.4);
}

TEST(CliBatchDefaults, ColourSmoothingIsAnOptionInItsRange) {
  EXPECT_TRUE(renderMetrics("smoothing",
                            "builtin:sphere?n=8 --particles 100 --warmup 2 "
                            "--color lighting --color-smoothing 1")
                  .is_object());
  const Result r = kinvis("render builtin:sphere?n=8 --color-smoothing 0 -o x.png");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--color-smoothing"), std::string::npos) << r.output;
}

TEST(CliBatchDefaults, GradientColourOnAMeshIsAnErrorOfOneLine) {
  const fs::path dir = ::kinvis::test::freshDir("cli_batch_defaults_gradient");
  const Result r = kinvis(
      "render builtin:sphere?n=8 --particles 100 --warmup 0 --size 64x48 "
      "--color lighting+gradient -o '" +
      (dir / "x.png").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--color"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gradient"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(CliBatchDefaults, GradientColourOnAVolumeStillRenders) {
  const nlohmann::json m = renderMetrics(
      "gradient_volume", "builtin:orbital?n=32 --particles 300 --warmup 5 --color gradient");
  EXPECT_TRUE(m.is_object());
}

}  // namespace
