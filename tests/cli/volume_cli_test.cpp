// Volume inputs through the kinvis program: `simulate` and `render` on level sets of a scalar
// field (--iso, --ptf, --tf), and one clear line with exit code 2 for bad volume input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::run;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) { return ::kinvis::test::freshDir("volume_cli_" + name); }


// Distances from the origin of every particle in the last frame of a tracks CSV.
std::vector<double> lastFrameRadii(const fs::path& tracks) {
  std::ifstream in(tracks);
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::pair<int, double>> rows;
  while (std::getline(in, line)) {
    int frame = 0;
    long id = 0;
    double x = 0, y = 0, z = 0;
    if (std::sscanf(line.c_str(), "%d,%ld,%lf,%lf,%lf", &frame, &id, &x, &y, &z) == 5)
      rows.emplace_back(frame, std::sqrt(x * x + y * y + z * z));
  }
  std::vector<double> radii;
  if (rows.empty()) return radii;
  const int last = rows.back().first;
  for (const auto& [frame, r] : rows)
    if (frame == last) radii.push_back(r);
  return radii;
}

TEST(VolumeCli, SimulateKeepsParticlesOnTheRequestedLevelSet) {
  const fs::path dir = tempDir("simulate");
  const Result r = kinvis("simulate 'builtin:sphere-field?n=48' --iso 0.5 --particles 1500 --steps 200 "
                          "--metrics '" + (dir / "m.json").string() + "' --tracks '" +
                          (dir / "t.csv").string() + "' --track-every 100");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = readJson(dir / "m.json");
  EXPECT_EQ(m["particles"], 1500);
  EXPECT_EQ(m["nan_count"], 0);
  const double voxel = 2.0 / 47.0;
  EXPECT_LE(m["surface_distance_max"].get<double>(), 0.05 * voxel);
  // Every particle is on the sphere |p| = 0.5, in world coordinates.
  const auto radii = lastFrameRadii(dir / "t.csv");
  ASSERT_EQ(radii.size(), 1500u);
  for (double rad : radii) ASSERT_NEAR(rad, 0.5, 0.01);
}

TEST(VolumeCli, TwoIsovaluesGiveTwoNestedSheetsBothPopulated) {
  // Fig. 9: two PTF peaks, two nested level sets; coarea spawning puts particles on each in
  // proportion to its area (r^2: 0.3^2 : 0.6^2 = 1 : 4).
  const fs::path dir = tempDir("two");
  const Result r = kinvis("simulate 'builtin:sphere-field?n=48' --iso 0.3,0.6 --particles 2000 --steps 60 "
                          "--metrics '" + (dir / "m.json").string() + "' --tracks '" +
                          (dir / "t.csv").string() + "' --track-every 60");
  ASSERT_EQ(r.code, 0) << r.output;
  size_t inner = 0, outer = 0;
  for (double rad : lastFrameRadii(dir / "t.csv")) {
    if (std::abs(rad - 0.3) < 0.01) ++inner;
    else if (std::abs(rad - 0.6) < 0.01) ++outer;
    else ADD_FAILURE() << "particle at radius " << rad << " is on neither level set";
  }
  EXPECT_EQ(inner + outer, 2000u);
  EXPECT_NEAR(double(outer) / double(inner), 4.0, 1.0);
}

TEST(VolumeCli, RawFileLoadsWithDimsAndTypeAndRejectsASizeMismatch) {
  const fs::path dir = tempDir("raw");
  // 24^3 unsigned bytes: a sphere of radius 8 voxels (value 255 - 20 * distance, clamped).
  const int n = 24;
  std::vector<unsigned char> bytes(size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double d = std::sqrt((i - 11.5) * (i - 11.5) + (j - 11.5) * (j - 11.5) + (k - 11.5) * (k - 11.5));
        bytes[(size_t(k) * n + j) * n + i] = (unsigned char)std::clamp(255.0 - 20.0 * d, 0.0, 255.0);
      }
  const fs::path raw = dir / "ball.raw";
  std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));

  const std::string metrics = (dir / "m.json").string();
  Result ok = kinvis("simulate '" + raw.string() + "' --dims 24,24,24 --type u8 --spacing 0.5,0.5,0.5 "
                     "--iso 95 --particles 300 --steps 20 --metrics '" + metrics + "'");
  ASSERT_EQ(ok.code, 0) << ok.output;
  // The ball has radius 8 voxels = 4 world units: particles sit within the spaced grid's box.
  EXPECT_EQ(readJson(metrics)["nan_count"], 0);
  fs::remove(metrics);
  // The type as `kinvis info` prints it (stored type: uint8) is taken too.
  ok = kinvis("simulate '" + raw.string() + "' --dims 24,24,24 --type uint8 --iso 95 --particles 300 --steps 2");
  EXPECT_EQ(ok.code, 0) << ok.output;

  const Result bad = kinvis("simulate '" + raw.string() + "' --dims 24,24,25 --type u8 --iso 95 "
                            "--steps 2 --metrics '" + metrics + "'");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("ball.raw"), std::string::npos) << bad.output;
  EXPECT_EQ(std::count(bad.output.begin(), bad.output.end(), '\n'), 1) << bad.output;
  EXPECT_FALSE(fs::exists(metrics));
}

TEST(VolumeCli, BadVolumeOptionsExitTwoWithOneLine) {
  const fs::path dir = tempDir("bad");
  const std::string out = (dir / "x.png").string();
  std::vector<std::pair<std::string, std::string>> cases{
      {"simulate builtin:sphere --iso 0.3 --steps 2", "volumes only"},
      {"simulate builtin:orbital --iso 7 --steps 2", "value range"},
      {"simulate builtin:orbital --iso 0.3 --ptf /nonexistent.tf --steps 2", "--iso: give isovalues or a PTF file, not both"},
      {"simulate builtin:orbital --max-memory 12Q --steps 2", "--max-memory"},
  };
#ifdef KINVIS_HAVE_RENDER
  cases.push_back({"render builtin:orbital --tf nosuchpreset --size 32x32 -o '" + out + "'", "preset"});
#endif
  for (const auto& [args, what] : cases) {
    const Result r = kinvis(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(what), std::string::npos) << args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << args << ": " << r.output;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// Issue 19: a scan this process could not hold is refused from its header, before a sample is
// read. The 1024^3 u16 data file is sparse (2 GiB that take no disk); its samples need 4 GiB as
// floats, more than the address-space limit below allows, so the refusal must come from the
// header, and a load attempted first would die. (Sanitizer builds reserve terabytes of address
// space, so they cannot run under such a limit.)
TEST(VolumeCli, TooLargeScanIsRefusedFromItsHeaderBeforeTheLoad) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "needs an address-space limit, which sanitizer builds cannot run under";
#endif
  const fs::path dir = tempDir("too_large");
  const fs::path raw = dir / "scan.raw", mhd = dir / "scan.mhd";
  {
    std::ofstream h(mhd);
    h << "ObjectType = Image\nNDims = 3\nDimSize = 1024 1024 1024\nElementSpacing = 1 1 1\n"
         "ElementType = MET_USHORT\nElementDataFile = scan.raw\n";
  }
  { std::ofstream create(raw); }
  fs::resize_file(raw, uintmax_t(2) << 30);
  const std::string limit = "ulimit -v 3000000;";  // KiB: under the 4 GiB of float samples
  const std::string metrics = (dir / "m.json").string();
  const std::string mhdPath = mhd.string(), rawPath = raw.string();  // named: GCC 12 warns (-Wrestrict) on "'" + a temporary
  for (const std::string& input : {"'" + mhdPath + "'", "'" + rawPath + "' --dims 1024,1024,1024 --type u16"}) {
    const Result r = kinvis("simulate " + input + " --iso 100 --steps 2 --metrics '" + metrics + "'", limit);
    EXPECT_EQ(r.code, 2) << input << ": " << r.output;
    EXPECT_NE(r.output.find("its 1024x1024x1024 samples need 4104 MiB as floats, more than the 2930 MiB of memory"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(metrics));
  }
  fs::remove_all(dir);
}

// Issue 19: --max-memory bounds the fields near the chosen level sets; when those do not fit,
// one line says how much they need, and nothing is written.
TEST(VolumeCli, LevelSetFieldsOverTheBudgetGiveOneLine) {
  const fs::path dir = tempDir("band_budget");
  const std::string metrics = (dir / "m.json").string();
  const Result r = kinvis("simulate 'builtin:sphere-field?n=96' --iso 0.5 --max-memory 2M --steps 2 --metrics '" +
                          metrics + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("kinvis: --max-memory: the derived fields of builtin:sphere-field?n=96 (96x96x96) near "
                           "the chosen level sets need ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("more than the budget of 2 MiB"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(metrics));
  // The whole grid's fields need 40 MiB with the Hessian; the level set's bricks take 13 MiB.
  EXPECT_EQ(kinvis("simulate 'builtin:sphere-field?n=96' --iso 0.5 --max-memory 20M --steps 2 --metrics '" +
                   metrics + "'").code, 0);
  fs::remove_all(dir);
}

// Reads a PNG as packed RGB through ffmpeg (the tests already need it for video).
std::vector<unsigned char> readRgb(const fs::path& png, int width, int height) {
  const std::string command = "ffmpeg -v error -i '" + png.string() + "' -f rawvideo -pix_fmt rgb24 -";
  std::vector<unsigned char> rgb(size_t(width) * height * 3);
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {};
  const size_t got = std::fread(rgb.data(), 1, rgb.size(), pipe);
  pclose(pipe);
  return got == rgb.size() ? rgb : std::vector<unsigned char>{};
}

TEST(VolumeCli, RenderShowsParticlesOnTheSphereOverTheVolume) {
  // Green particles on the level set |p| = 0.5 of the sphere field, a faint grey volume: green
  // pixels appear, and only inside the sphere's silhouette (the camera looks at the centre).
#ifndef KINVIS_HAVE_RENDER
  GTEST_SKIP() << "kinvis was built without the renderer";
#endif
  const fs::path dir = tempDir("render");
  const fs::path png = dir / "sphere.png";
  const int w = 120, h = 120;
  const Result r = kinvis("render 'builtin:sphere-field?n=40' --iso 0.5 --particles 1500 --warmup 5 "
                          "--size 120x120 --particle-color 0,1,0 --particle-size 3 --tf grey "
                          "--volume-opacity 0.05 -o '" + png.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rgb = readRgb(png, w, h);
  ASSERT_FALSE(rgb.empty());
  size_t green = 0;
  double maxRadius = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &rgb[(size_t(y) * w + x) * 3];
      if (p[1] > 90 && p[1] > p[0] + 40 && p[1] > p[2] + 40) {
        ++green;
        maxRadius = std::max(maxRadius, std::hypot(x + 0.5 - w / 2.0, y + 0.5 - h / 2.0));
      }
    }
  EXPECT_GT(green, 200u);
  // The fitted camera shows the whole [-1,1]^3 box: the sphere of radius 0.5 covers well under
  // half the image width, so no particle pixel lies near the border.
  EXPECT_LT(maxRadius, 0.42 * w);
}

}  // namespace
