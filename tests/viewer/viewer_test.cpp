// `kinvis view` end to end under Xvfb: the window shows the shape and the particles, the panel is
// drawn, scripted actions change what the simulation does (metrics), the zoom-aware budget moves
// particles into the view, and a preset saved by the viewer reproduces its settings in batch mode.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "viewer/viewer_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::run;
using ::kinvis::test::view;
using ::kinvis::test::writeText;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) { return ::kinvis::test::freshDir("viewer_" + name); }

using ::kinvis::test::readPng;
using ::kinvis::test::Rgb;

// Mean absolute difference of two images over a rectangle, in 0..255.
double meanDifference(const Rgb& a, const Rgb& b, int x0, int y0, int x1, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
  return sum / (3.0 * (x1 - x0) * (y1 - y0));
}

const std::string kSphere = "'builtin:sphere?n=16' --particles 1500 --size 640x360 --lock-step ";


TEST(Viewer, NoDisplayExitsTwoPointingToBatchRendering) {
  const Result r =
      run("env -u DISPLAY -u WAYLAND_DISPLAY '" KINVIS_EXE "' view builtin:sphere --frames 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("kinvis render"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
}

TEST(Viewer, BadScriptExitsTwoWithTheLine) {
  const fs::path dir = tempDir("bad_script");
  writeText(dir / "s.txt", "# comment\n0 zoom 2\n3 rule pcd sideways\n");
  Result r = run("env -u DISPLAY '" KINVIS_EXE "' view builtin:sphere --script '" +
                 (dir / "s.txt").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("s.txt:line 3"), std::string::npos) << r.output;
  writeText(dir / "t.txt", "0 set flock.weight 0.3\n");
  r = run("env -u DISPLAY '" KINVIS_EXE "' view builtin:sphere --script '" +
          (dir / "t.txt").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no parameter 'weight'"), std::string::npos) << r.output;
}

TEST(Viewer, WindowShowsTheShapeAndTheParticles) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("shape");
  const Result r =
      view(kSphere + "--frames 4 --hide-panel --screenshot '" + (dir / "shot.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const Rgb img = readPng(dir / "shot.png", 640, 360);
  ASSERT_EQ(img.width, 640);
  // Corners: the background (0.10, 0.11, 0.13). Centre: the grey surface, not the background.
  const unsigned char* corner = img.at(2, 2);
  EXPECT_NEAR(corner[0], 26, 3);
  EXPECT_NEAR(corner[2], 33, 3);
  int surface = 0, orange = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const unsigned char* p = img.at(x, y);
      if (p[0] > p[1] + 60 && p[1] > p[2] + 30)
        ++orange;  // the default particle orange
      else if (std::abs(int(p[0]) - 26) + std::abs(int(p[2]) - 33) > 30)
        ++surface;  // not background
    }
  EXPECT_GT(surface + orange, 640 * 360 / 10) << "the sphere covers a good part of the image";
  const unsigned char* centre = img.at(320, 180);
  EXPECT_GT(centre[0], 80) << "the lit surface is in the middle";
  EXPECT_GT(orange, 300) << "particles are drawn";
}

TEST(Viewer, PanelIsDrawnOverTheLeftOfTheView) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("panel");
  const std::string common = kSphere + "--frames 4 --view-budget off --screenshot ";
  ASSERT_EQ(view(common + "'" + (dir / "with.png").string() + "'").code, 0);
  ASSERT_EQ(view(common + "'" + (dir / "without.png").string() + "' --hide-panel").code, 0);
  const Rgb with = readPng(dir / "with.png", 640, 360),
            without = readPng(dir / "without.png", 640, 360);
  ASSERT_EQ(with.width, 640);
  ASSERT_EQ(without.width, 640);
  // The panel sits at x 8..348; lock step makes the two runs' scenes identical elsewhere.
  EXPECT_GT(meanDifference(with, without, 10, 10, 340, 340), 8.0);
  EXPECT_LT(meanDifference(with, without, 360, 0, 640, 360), 1.0);
}

TEST(Viewer, RecordsTheViewWithoutThePanelToMp4) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("record");
  const fs::path video = dir / "view.mp4";
  writeText(dir / "s.txt", "2 record " + video.string() + "\n8 stop-record\n");
  const Result r = view(
      "'builtin:sphere?n=16' --particles 800 --size 321x240 --lock-step --frames 10 --script '" +
      (dir / "s.txt").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const Result probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=width,height,nb_read_frames -of csv=p=0 '" +
          video.string() + "'");
  EXPECT_EQ(probe.output, "320,240,6\n") << "frames 2..7, cropped to an even width";
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "view.mp4" || entry.path().filename() == "s.txt")
        << entry.path();
}

TEST(Viewer, ScriptedRuleToggleChangesTheMetrics) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("toggle");
  writeText(dir / "pcd_on.txt", "0 rule pcd on\n");
  const std::string common =
      "'builtin:torus' --particles 2000 --size 320x240 --lock-step --frames 100 "
      "--rules none --view-budget off --hide-panel ";
  ASSERT_EQ(view(common + "--metrics '" + (dir / "off.json").string() + "'").code, 0);
  const Result r = view(common + "--script '" + (dir / "pcd_on.txt").string() + "' --metrics '" +
                        (dir / "on.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json off = readJson(dir / "off.json"), on = readJson(dir / "on.json");
  EXPECT_EQ(off["steps"], 100);
  EXPECT_EQ(on["steps"], 100);
  EXPECT_NEAR(off["pcd_alignment"].get<double>(), 2 / M_PI, 0.05);  // random directions
  EXPECT_GT(on["pcd_alignment"].get<double>(), 0.9);
  EXPECT_EQ(on["rules"]["enabled"], nlohmann::json::array({"pcd"}));
}

TEST(Viewer, ScriptedZoomMovesParticlesIntoTheView) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("zoom");
  writeText(dir / "zoom.txt", "0 zoom 3\n");
  const std::string common =
      kSphere + "--frames 120 --hide-panel --script '" + (dir / "zoom.txt").string() + "' ";
  ASSERT_EQ(view(common + "--view-budget off --metrics '" + (dir / "off.json").string() + "'").code,
            0);
  ASSERT_EQ(view(common + "--view-budget on --metrics '" + (dir / "on.json").string() + "'").code,
            0);
  const double off = readJson(dir / "off.json")["in_view_fraction"],
               on = readJson(dir / "on.json")["in_view_fraction"];
  EXPECT_LT(off, 0.35);
  EXPECT_GT(on, off + 0.25) << "the budget follows the view";
  EXPECT_GT(on, 2 * off);
}

TEST(Viewer, EditedVolumeTfIsSavedBesideThePresetAndRendered) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("tf");
  const fs::path preset = dir / "vol.toml";
  writeText(dir / "s.txt", "0 tf-point 0.3 1\n1 save-preset " + preset.string() + "\n");
  const std::string common =
      "'builtin:orbital?n=32' --particles 500 --size 200x150 --lock-step --hide-panel ";
  Result r = view(common + "--frames 2 --script '" + (dir / "s.txt").string() + "' --screenshot '" +
                  (dir / "edited.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_EQ(view(common + "--frames 2 --screenshot '" + (dir / "plain.png").string() + "'").code,
            0);
  std::ifstream in(preset);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("tf = \"" + (dir / "vol.tf").string() + "\""), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(dir / "vol.tf"));
  const Rgb edited = readPng(dir / "edited.png", 200, 150),
            plain = readPng(dir / "plain.png", 200, 150);
  ASSERT_EQ(edited.width, 200);
  ASSERT_EQ(plain.width, 200);
  int changed = 0;
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x)
      changed += std::abs(int(edited.at(x, y)[0]) - int(plain.at(x, y)[0])) +
                     std::abs(int(edited.at(x, y)[2]) - int(plain.at(x, y)[2])) >
                 24;
  EXPECT_GT(changed, 200) << "the new opaque point shows";
  r = kinvis("render --preset '" + preset.string() + "' --warmup 0 -o '" +
             (dir / "batch.png").string() + "'");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Viewer, SavedPresetGivesTheSameSettingsInBatchMode) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("preset");
  const fs::path preset = dir / "saved.toml";
  writeText(dir / "s.txt",
            "0 set flock.k 0.3\n0 rule repel off\n0 speed 0.0125\n0 lifetime 250\n"
            "0 set density.curvature 1.5\n0 orbit 40 10\n0 zoom 1.5\n2 save-preset " +
                preset.string() + "\n");
  const Result r = view(kSphere + "--frames 3 --seed 7 --script '" + (dir / "s.txt").string() +
                        "' --metrics '" + (dir / "view.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(preset)) << r.output;
  // simulate and render read the same preset; no INPUT on the command line: it is in the preset.
  const Result s = kinvis("simulate --preset '" + preset.string() + "' --steps 0 --metrics '" +
                          (dir / "sim.json").string() + "'");
  ASSERT_EQ(s.code, 0) << s.output;
  const nlohmann::json v = readJson(dir / "view.json"), m = readJson(dir / "sim.json");
  for (const char* key :
       {"particles", "seed", "speed", "lifetime", "flock_radius", "repel_radius", "rules"})
    EXPECT_EQ(v[key], m[key]) << key;
  EXPECT_FLOAT_EQ(m["rules"]["parameters"]["flock"]["k"].get<float>(), 0.3f);
  EXPECT_FLOAT_EQ(m["speed"].get<float>(), 0.0125f);
  const Result b =
      kinvis("render --preset '" + preset.string() + "' --warmup 0 -o '" +
             (dir / "batch.png").string() + "' --metrics '" + (dir / "render.json").string() + "'");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(readPng(dir / "batch.png", 640, 360).width, 640)
      << "the window size came with the preset";
  const nlohmann::json rendered = readJson(dir / "render.json");
  for (const char* key :
       {"particles", "seed", "speed", "lifetime", "flock_radius", "repel_radius", "rules"})
    EXPECT_EQ(v[key], rendered[key]) << key;
}

// The panel's and the script's "load preset" sets the preset's values through the library's
// setter: the running viewer ends with the settings `simulate --preset` reads from the file
// (the key of `simulate` in it is skipped, not an error).
TEST(Viewer, LoadedPresetGivesTheSettingsSimulateReadsFromIt) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("load_preset");
  const fs::path preset = dir / "load.toml";
  writeText(preset,
            "input = \"builtin:sphere?n=16\"\n[simulation]\nparticles = 700\nseed = 9\nspeed = 0.01\n"
            "lifetime = 90\nrepel-radius = 2\n[rules]\nenabled = [\"pcd\", \"flock\"]\n[rules.flock]\nk = 0.35\n"
            "[options]\nsteps = 5\n");
  writeText(dir / "s.txt", "0 load-preset " + preset.string() + "\n");
  const Result r = view(kSphere + "--frames 3 --seed 2 --script '" + (dir / "s.txt").string() + "' --metrics '" +
                        (dir / "view.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const Result s = kinvis("simulate --preset '" + preset.string() + "' --steps 0 --metrics '" +
                          (dir / "sim.json").string() + "'");
  ASSERT_EQ(s.code, 0) << s.output;
  const nlohmann::json v = readJson(dir / "view.json"), m = readJson(dir / "sim.json");
  for (const char* key : {"particles", "seed", "speed", "lifetime", "flock_radius", "repel_radius", "rules"})
    EXPECT_EQ(v[key], m[key]) << key;
  EXPECT_EQ(v["particles"], 700) << "the preset's budget, not the command line's";
  EXPECT_EQ(v["seed"], 9);
  EXPECT_EQ(v["rules"]["enabled"], nlohmann::json::array({"pcd", "flock"}));
}

}  // namespace

namespace {

// Mean absolute difference of horizontal neighbours over lit pixels (fine detail), grey levels.
double surfaceDetail(const Rgb& img) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x + 1 < img.width; ++x)
      if (img.at(x, y)[1] > 60 && img.at(x + 1, y)[1] > 60) sum += std::abs(int(img.at(x, y)[1]) - int(img.at(x + 1, y)[1])), ++n;
  return n ? sum / n : 0;
}

TEST(Viewer, ScriptedSurfaceTextureShowsAndIsSavedInThePreset) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("texture");
  const fs::path preset = dir / "tex.toml";
  writeText(dir / "s.txt", "0 texture lic:pcd1\n1 texture hatch:pcd2\n2 texture lic:pcd1\n3 save-preset " +
                               preset.string() + "\n");
  const std::string common =
      "'builtin:torus?n=48' --particles 1 --size 240x180 --lock-step --hide-panel --texture-size 512 "
      "--camera up=0,0,1,el=40 --frames 4 ";
  Result r = view(common + "--script '" + (dir / "s.txt").string() + "' --screenshot '" + (dir / "tex.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_EQ(view(common + "--screenshot '" + (dir / "plain.png").string() + "'").code, 0);
  const Rgb tex = readPng(dir / "tex.png", 240, 180), plain = readPng(dir / "plain.png", 240, 180);
  ASSERT_EQ(tex.width, 240);
  ASSERT_EQ(plain.width, 240);
  std::printf("viewer detail: plain %.1f, lic:pcd1 %.1f\n", surfaceDetail(plain), surfaceDetail(tex));
  EXPECT_GT(surfaceDetail(tex), 2 * surfaceDetail(plain) + 2);
  std::ifstream in(preset);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("surface-texture = \"lic:pcd1\""), std::string::npos) << text;
  // A bad texture name in a script is one line naming the script line, exit 2.
  writeText(dir / "bad.txt", "0 texture lic:pcd7\n");
  r = view(common + "--script '" + (dir / "bad.txt").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("texture: expected none"), std::string::npos) << r.output;
}

}  // namespace
