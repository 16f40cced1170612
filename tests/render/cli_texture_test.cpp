// --surface-texture end to end (Sec. VIII, Fig. 17): `render` draws it, bad values and volume
// inputs are one line with exit code 2 on every command, and a bake made with it carries it to
// `kinvis play` while the baked particles still show.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::readPng;
using ::kinvis::test::redPixels;
using ::kinvis::test::Rgb;
using Result = ::kinvis::test::RunResult;

bool oneLine(const Result& r) {
  return !r.output.empty() && r.output.find('\n') == r.output.size() - 1;
}

// Mean absolute difference of horizontally neighbouring pixels where both are lit surface (the
// texture's fine detail; shading alone varies slowly), grey levels 0..255.
double detail(const Rgb& img) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x + 1 < img.width; ++x) {
      const unsigned char *a = img.at(x, y), *b = img.at(x + 1, y);
      if (a[1] < 60 || b[1] < 60) continue;  // background (dark) and red particles (low green)
      sum += std::abs(int(a[1]) - int(b[1]));
      ++n;
    }
  return n > 0 ? sum / n : 0;
}

TEST(CliTexture, BadValuesAndVolumeInputsExitTwoWithOneLine) {
  const fs::path dir = ::kinvis::test::freshDir("cli_texture_bad");
  const std::string png = "-o '" + (dir / "a.png").string() + "'";
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"render builtin:torus?n=16 --surface-texture lic:pcd3 " + png,
       "kinvis: --surface-texture: 'lic:pcd3'"},
      {"render builtin:torus?n=16 --surface-texture hatch " + png,
       "kinvis: --surface-texture: 'hatch'"},
      {"render builtin:torus?n=16 --surface-texture lic:pcd1 --texture-length 0 " + png,
       "kinvis: --texture-length"},
      {"render builtin:torus?n=16 --surface-texture lic:pcd1 --texture-density 1.5 " + png,
       "kinvis: --texture-density"},
      {"render builtin:torus?n=16 --surface-texture lic:pcd1 --texture-size 8 " + png,
       "kinvis: --texture-size"},
      {"render builtin:orbital?n=16 --surface-texture lic:pcd2 " + png,
       "kinvis: --surface-texture: needs a surface"},
      {"view builtin:torus?n=16 --surface-texture stripes --frames 1",
       "kinvis: --surface-texture: 'stripes'"},
      {"bake builtin:torus?n=16 --surface-texture lic:pcd9 -o '" + (dir / "b").string() + "'",
       "kinvis: --surface-texture: 'lic:pcd9'"},
      {"bake builtin:orbital?n=16 --loop 4 --warmup 0 --surface-texture lic:pcd1 -o '" +
           (dir / "c").string() + "'",
       "kinvis: --surface-texture: needs a surface"},
  };
  for (const Case& c : cases) {
    const Result r = kinvis(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_EQ(r.output.rfind(c.expect, 0), 0u) << c.args << ": " << r.output;
    EXPECT_TRUE(oneLine(r)) << c.args << ": " << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(CliTexture, RenderDrawsTheTextureOverTheShading) {
  const fs::path dir = ::kinvis::test::freshDir("cli_texture_render");
  const std::string base =
      "render builtin:torus?n=48 --particles 1 --warmup 0 --size 200x150 --camera up=0,0,1,el=40 ";
  Rgb images[3];
  const std::string specs[3] = {"none", "lic:pcd2", "hatch:pcd1"};
  for (int k = 0; k < 3; ++k) {
    const fs::path png = dir / (std::to_string(k) + ".png");
    const Result r = kinvis(base + "--surface-texture " + specs[k] + " --texture-size 512 -o '" +
                            png.string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    images[k] = readPng(png, 200, 150);
    ASSERT_EQ(images[k].width, 200);
  }
  std::printf("detail (mean neighbour difference): none %.1f, lic:pcd2 %.1f, hatch:pcd1 %.1f\n",
              detail(images[0]), detail(images[1]), detail(images[2]));
  EXPECT_GT(detail(images[1]), 2.0 * detail(images[0]) + 2);
  EXPECT_GT(detail(images[2]), 2.0 * detail(images[0]) + 2);
}

TEST(CliTexture, BakedTextureShowsInPlaybackAndParticlesStillShow) {
  const fs::path dir = ::kinvis::test::freshDir("cli_texture_bake");
  const std::string bake =
      "bake 'builtin:torus?n=48' --particles 400 --loop 8 --levels 1 --atlas-size 512 --warmup 20 "
      "--radius 0.6 ";
  Rgb played[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path out = dir / (k ? "with" : "without");
    const Result b =
        kinvis(bake + (k ? "--surface-texture lic:pcd2 " : "") + "-o '" + out.string() + "'");
    ASSERT_EQ(b.code, 0) << b.output;
    const auto m = readJson(out / "manifest.json");
    EXPECT_EQ(m["files"].contains("surface-texture.bin"), k == 1);
    if (k == 1) {
      EXPECT_EQ(m["files"]["surface-texture.bin"].get<uint64_t>(),
                fs::file_size(out / "surface-texture.bin"));
      EXPECT_GT(fs::file_size(out / "surface-texture.bin"), 512u * 512u);
      EXPECT_EQ(m["surface_texture"]["spec"], "lic:pcd2");
    }
    const fs::path png = dir / (std::to_string(k) + ".png");
    const Result p = kinvis("play '" + out.string() +
                            "' --particle-color 1,0,0 --size 240x180 -o '" + png.string() + "'");
    ASSERT_EQ(p.code, 0) << p.output;
    played[k] = readPng(png, 240, 180);
    ASSERT_EQ(played[k].width, 240);
  }
  std::printf("play: detail without %.1f, with texture %.1f; particle pixels %d, %d\n",
              detail(played[0]), detail(played[1]), redPixels(played[0]), redPixels(played[1]));
  // Same particles in both (same seed): away from them the texture changes the surface.
  double changed = 0;
  int surface = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 240; ++x) {
      const unsigned char *a = played[0].at(x, y), *b = played[1].at(x, y);
      if (a[1] < 60 || b[1] < 60) continue;
      changed += std::abs(int(a[1]) - int(b[1]));
      ++surface;
    }
  changed /= std::max(1, surface);
  std::printf("play: mean change of the surface pixels %.1f grey levels (%d pixels)\n", changed,
              surface);
  EXPECT_GT(changed, 5.0);
  EXPECT_GT(detail(played[1]), 1.3 * detail(played[0]) + 1);
  EXPECT_GT(redPixels(played[0]), 40);
  EXPECT_GT(redPixels(played[1]), 0.6 * redPixels(played[0]));  // the texture hides no particles
}

}  // namespace
