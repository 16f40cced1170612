// Views and defaults end to end (docs/rendering.md "Views", docs/particles.md "Default count and
// size"): an oriented volume is first seen from the anterior with superior up and the patient's
// left on screen right; named views on render, bake and play; bad names are one line, exit 2;
// the default particle count follows the image size.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::readPng;
using ::kinvis::test::redPixels;
using ::kinvis::test::Rgb;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) {
  return ::kinvis::test::freshDir("cli_views_" + name);
}

// 'PATH' followed by a space, for a command line (built by appending: GCC 12 warns, wrongly, on
// "'" + std::string&&).
std::string quoted(const fs::path& path) {
  std::string q(1, '\'');
  q += path.string();
  q += "' ";
  return q;
}

// A 32^3 float NRRD whose level set 0 is two balls: a big one in the superior half (high k) and a
// small one inferior and toward +i (the patient's left in LPS), each within its half of the box
// (the old +Y-up view put both at mid height). `space` adds the LPS frame.
fs::path twoBalls(const fs::path& dir, bool space) {
  const fs::path path = dir / (space ? "oriented.nrrd" : "plain.nrrd");
  std::ofstream out(path, std::ios::binary);
  out << "NRRD0004\ntype: float\ndimension: 3\nsizes: 32 32 32\n"
      << (space ? "space: left-posterior-superior\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                : "spacings: 1 1 1\n")
      << "endian: little\nencoding: raw\n\n";
  std::vector<float> values;
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const float big = 6 - std::hypot(i - 15.5f, j - 15.5f, k - 24.0f);
        const float small = 4 - std::hypot(i - 24.0f, j - 15.5f, k - 6.0f);
        values.push_back(std::max(big, small));
      }
  out.write(reinterpret_cast<const char*>(values.data()),
            std::streamsize(values.size() * sizeof(float)));
  return path;
}

// Particles alone, in red, on the balls' surface (the volume at zero opacity).
const std::string kRedParticles =
    "--iso 0 --particles 3000 --warmup 0 --particle-color 1,0,0 --volume-opacity 0 --size 160x120 ";

Rgb renderPng(const std::string& args, const fs::path& png) {
  const Result r = kinvis("render " + args + " -o " + quoted(png));
  EXPECT_EQ(r.code, 0) << r.output;
  return readPng(png, 160, 120);
}

int redIn(const Rgb& img, int x0, int x1, int y0, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = img.at(x, y);
      n += (p[0] > 90 && p[0] > 2 * p[1] + 30 && p[0] > 2 * p[2] + 30) ? 1 : 0;
    }
  return n;
}

bool oneLine(const std::string& output) {
  return !output.empty() && std::count(output.begin(), output.end(), '\n') == 1;
}

TEST(CliViews, OrientedVolumeIsSeenFromTheAnteriorWithSuperiorUp) {
  const fs::path dir = tempDir("anterior");
  const fs::path volume = twoBalls(dir, true);
  const Rgb img = renderPng(quoted(volume) + kRedParticles, dir / "default.png");
  ASSERT_EQ(img.width, 160);
  const int top = redIn(img, 0, 160, 0, 60), bottom = redIn(img, 0, 160, 60, 120);
  EXPECT_GT(2 * top, 3 * bottom) << "the big superior ball is not in the top half";
  EXPECT_GT(bottom, 50) << "the small inferior ball is not in the bottom half";
  // The small ball is on the patient's left (+X in LPS), which the anterior view puts on the right.
  EXPECT_GT(redIn(img, 80, 160, 60, 120), 10 * redIn(img, 0, 80, 60, 120));
  // --camera anterior is the default; on the same data without a space, front is the same view.
  const Rgb named = renderPng(quoted(volume) + kRedParticles + "--camera anterior", dir / "a.png");
  EXPECT_EQ(named.data, img.data);
  const Rgb front =
      renderPng(quoted(twoBalls(dir, false)) + kRedParticles + "--camera front", dir / "front.png");
  EXPECT_EQ(front.data, img.data);
}

TEST(CliViews, VolumeFilesWithoutOrientationHaveTheSliceAxisUp) {
  const fs::path dir = tempDir("zup");
  const Rgb img = renderPng(quoted(twoBalls(dir, false)) + kRedParticles, dir / "default.png");
  ASSERT_EQ(img.width, 160);
  const int top = redIn(img, 0, 160, 0, 60), bottom = redIn(img, 0, 160, 60, 120);
  EXPECT_GT(2 * top, 3 * bottom);
  EXPECT_GT(bottom, 50);
}

TEST(CliViews, NamedViewOfAMeshIsItsAngles) {
  const fs::path dir = tempDir("mesh");
  const std::string mesh = "'builtin:heightfield?n=32' --particles 200 --warmup 0 --size 160x120 ";
  const Rgb left = renderPng(mesh + "--camera left", dir / "left.png");
  const Rgb angles = renderPng(mesh + "--camera az=-90,el=0", dir / "angles.png");
  const Rgb right = renderPng(mesh + "--camera right", dir / "right.png");
  ASSERT_EQ(left.width, 160);
  EXPECT_EQ(left.data, angles.data);
  EXPECT_NE(left.data, right.data);
}

TEST(CliViews, BadViewNamesAreOneLineAndExitTwo) {
  const fs::path dir = tempDir("bad");
  const std::string out = " -o " + quoted(dir / "x.png");
  for (const std::string& args :
       {std::string("render builtin:sphere?n=8 --camera anterior"),
        std::string("render builtin:sphere?n=8 --camera frnt"),
        "render " + quoted(twoBalls(dir, false)) + "--iso 0 --camera superior,el=10"}) {
    const Result r = kinvis(args + out);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_TRUE(oneLine(r.output)) << r.output;
    EXPECT_NE(r.output.find("--camera"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(CliViews, DefaultCountFollowsTheImageSize) {
  const fs::path dir = tempDir("count");
  size_t counts[2];
  int k = 0;
  for (const char* size : {"480x360", "960x720"}) {
    const fs::path metrics = dir / (std::string(size) + ".json");
    const Result r = kinvis("render builtin:sphere?n=12 --warmup 0 --size " + std::string(size) +
                            " --metrics " + quoted(metrics) + "-o " + quoted(dir / "x.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    counts[k] = readJson(metrics)["particles"].get<size_t>();
    EXPECT_NE(r.output.find(std::to_string(counts[k]) + " particles of "), std::string::npos)
        << r.output;
    ++k;
  }
  // Twice the image size: four times the model's area in pixels, four times the particles.
  EXPECT_GT(counts[0], 1500u);  // above the clamp, so the rule itself is what is measured
  EXPECT_NEAR(double(counts[1]) / double(counts[0]), 4.0, 0.2);
}

TEST(CliViews, BakeRecordsItsViewAndPlayShowsIt) {
  const fs::path dir = tempDir("bake");
  const fs::path bake = dir / "bake";
  Result r = kinvis("bake " + quoted(twoBalls(dir, true)) +
                    "--iso 0 --particles 1500 --loop 8 --volume-size 32 --warmup 5 "
                    "--camera left,el=10 -o " +
                    quoted(bake));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json manifest = readJson(bake / "manifest.json");
  EXPECT_EQ(manifest["view"], "anatomical");
  EXPECT_EQ(manifest["camera"], "left,el=10");
  // play starts from the bake's view; its own --camera replaces it.
  const std::string play = "play " + quoted(bake) + "--size 160x120 --frames 1 ";
  ASSERT_EQ(kinvis(play + "-o " + quoted(dir / "start.png")).code, 0);
  ASSERT_EQ(kinvis(play + "--camera left,el=10 -o " + quoted(dir / "left.png")).code, 0);
  ASSERT_EQ(kinvis(play + "--camera anterior -o " + quoted(dir / "anterior.png")).code, 0);
  const Rgb start = readPng(dir / "start.png", 160, 120);
  ASSERT_EQ(start.width, 160);
  EXPECT_EQ(start.data, readPng(dir / "left.png", 160, 120).data);
  EXPECT_NE(start.data, readPng(dir / "anterior.png", 160, 120).data);
  r = kinvis(play + "--camera leftt -o " + quoted(dir / "bad.png"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(oneLine(r.output)) << r.output;
  // A mesh has no anatomy: the bake stops before any work, with one line.
  r = kinvis("bake builtin:sphere?n=8 --particles 200 --loop 8 --camera anterior -o " +
             quoted(dir / "mesh"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(oneLine(r.output)) << r.output;
  EXPECT_FALSE(fs::exists(dir / "mesh"));
}

}  // namespace
