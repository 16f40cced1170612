// `kinvis bake` and `kinvis play` end to end (Sec. V): a surface bake loops without a visible
// seam, density levels nest and blend, a volume bake's particle TF chosen at playback selects
// particles, and damaged bakes are one line with exit code 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "support/user_volumes.hpp"

namespace {

namespace fs = std::filesystem;
using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::readPng;
using ::kinvis::test::redPixels;
using ::kinvis::test::Rgb;
using Result = ::kinvis::test::RunResult;

const std::string kSurfaceBake =
    "bake 'builtin:sphere?n=16' --particles 1500 --loop 16 --levels 3 --atlas-size 256 --warmup 30 --radius 0.6 ";
const std::string kVolumeBake =
    "bake 'builtin:orbital?n=32' --particles 3000 --loop 12 --volume-size 48 --compression 4 --warmup 20 ";

double meanDifference(const Rgb& a, const Rgb& b) {
  double sum = 0;
  for (size_t i = 0; i < a.data.size(); ++i) sum += std::abs(int(a.data[i]) - int(b.data[i]));
  return sum / double(a.data.size());
}

// One surface bake shared by the tests of this process (baking is the slow part); CTest runs each
// test in its own process, in parallel, so the directory is per process.
const fs::path& surfaceBake() {
  static const fs::path dir = [] {
    const fs::path d = ::kinvis::test::freshDir("cli_bake_surface_" + std::to_string(getpid())) / "bake";
    const Result r = kinvis(kSurfaceBake + "-o '" + d.string() + "'");
    EXPECT_EQ(r.code, 0) << r.output;
    return d;
  }();
  return dir;
}

TEST(CliBake, SurfaceBakeIsSelfDescribingAndItsLevelsNest) {
  const fs::path& dir = surfaceBake();
  const auto m = readJson(dir / "manifest.json");
  EXPECT_EQ(m["format"], "kinvis-bake");
  EXPECT_EQ(m["version"], 1);
  EXPECT_EQ(m["kind"], "surface");
  EXPECT_EQ(m["loop"]["frames"], 16);
  for (const char* f : {"tracks.bin", "atlas-mesh.bin", "surface-frames.bin"}) {
    ASSERT_TRUE(m["files"].contains(f)) << f;
    EXPECT_EQ(m["files"][f].get<uint64_t>(), fs::file_size(dir / f)) << f;
  }
  EXPECT_EQ(fs::file_size(dir / "surface-frames.bin"), 32u + 256u * 256u * 16u * 3u);
  // Each level keeps half the particles of the one before: coverage falls by about half.
  const auto& levels = m["surface"]["levels"];
  ASSERT_EQ(levels.size(), 3u);
  for (int l = 1; l < 3; ++l) {
    const double ratio = levels[l]["mean_coverage"].get<double>() / levels[l - 1]["mean_coverage"].get<double>();
    EXPECT_GT(ratio, 0.35) << l;
    EXPECT_LT(ratio, 0.65) << l;
  }
  // The atlas-space seam: the last frame differs from the first like any two consecutive frames.
  EXPECT_LT(m["seam"]["ratio"].get<double>(), 1.3);
  EXPECT_GT(m["seam"]["consecutive_difference_median"].get<double>(), 0.0);
  for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
    EXPECT_EQ(entry.path().filename(), "bake");  // no partial directory left behind
  }
}

TEST(CliBake, PlayedLoopHasNoSeamInTheImage) {
  const fs::path out = ::kinvis::test::freshDir("cli_bake_seam");
  const Result r = kinvis("play '" + surfaceBake().string() + "' --particle-color 1,0,0 --size 160x120 --frames 17 -o '" +
                          (out / "%02d.png").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  std::vector<Rgb> frames;
  for (int f = 0; f <= 16; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%02d.png", f);
    frames.push_back(readPng(out / name, 160, 120));
    ASSERT_EQ(frames.back().width, 160) << name;
  }
  EXPECT_EQ(frames[16].data, frames[0].data);  // frame 16 is loop frame 0 again
  std::vector<double> steps;
  for (int f = 0; f + 1 < 16; ++f) steps.push_back(meanDifference(frames[f], frames[f + 1]));
  std::sort(steps.begin(), steps.end());
  const double seam = meanDifference(frames[15], frames[16]);
  EXPECT_GT(steps[7], 0.0);
  EXPECT_LT(seam, 1.3 * steps[7]) << "seam " << seam << " vs median " << steps[7];
  EXPECT_GT(redPixels(frames[0]), 40);
}

TEST(CliBake, DensitySliderBlendsBetweenLevels) {
  const fs::path out = ::kinvis::test::freshDir("cli_bake_density");
  std::vector<int> red;
  for (const char* d : {"1", "0.75", "0.5", "0.25"}) {
    const fs::path png = out / (std::string(d) + ".png");
    const Result r = kinvis("play '" + surfaceBake().string() + "' --particle-color 1,0,0 --size 320x240 --density " + d +
                            " -o '" + png.string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    red.push_back(redPixels(readPng(png, 320, 240)));
  }
  EXPECT_GT(red[0], red[1]);  // 0.75 lies strictly between levels 1 and 1/2
  EXPECT_GT(red[1], red[2]);
  EXPECT_GT(red[2], red[3]);
  EXPECT_NEAR(double(red[2]) / red[0], 0.5, 0.15);
}

TEST(CliBake, TracksPlayAsParticles) {
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_tracks");
  auto shot = [&](const std::string& name, const std::string& options) {
    const fs::path png = dir / (name + ".png");
    const Result r = kinvis("play '" + surfaceBake().string() + "' --particle-color 1,0,0 --size 320x240 " + options +
                            " -o '" + png.string() + "'");
    EXPECT_EQ(r.code, 0) << r.output;
    return readPng(png, 320, 240);
  };
  const Rgb tracks = shot("tracks", "--tracks"), quarter = shot("quarter", "--tracks --density 0.25"),
            textures = shot("textures", "");
  EXPECT_GT(redPixels(tracks), 100);
  // Drawn as 4-pixel points from the tracks, not the texture discs; thinned by the same ranks.
  EXPECT_GT(meanDifference(tracks, textures), 1.0);
  EXPECT_LT(redPixels(quarter), 0.45 * redPixels(tracks));
}

TEST(CliBake, DamagedOrNewerBakesAreOneLineAndExitTwo) {
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_damaged") / "bake";
  fs::copy(surfaceBake(), dir);
  const fs::path png = dir.parent_path() / "x.png";
  fs::resize_file(dir / "surface-frames.bin", fs::file_size(dir / "surface-frames.bin") - 100);
  Result r = kinvis("play '" + dir.string() + "' -o '" + png.string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("surface-frames.bin"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(png));

  auto manifest = readJson(surfaceBake() / "manifest.json");
  manifest["version"] = 99;
  fs::copy_file(surfaceBake() / "surface-frames.bin", dir / "surface-frames.bin", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "manifest.json") << manifest.dump();
  r = kinvis("play '" + dir.string() + "' -o '" + png.string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bake format 99"), std::string::npos) << r.output;

  r = kinvis("play '" + dir.parent_path().string() + "' -o '" + png.string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not a bake directory"), std::string::npos) << r.output;

  r = kinvis(kSurfaceBake + "--lifetime 400 -o '" + (dir.parent_path() / "b2").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--lifetime"), std::string::npos) << r.output;
}

TEST(CliBake, FuzzFindingsInBakeFilesPlayAsOneLineAndExitTwo) {
  // The bake-file inputs the fuzz targets found (tests/regressions/fuzz/bake_*), each put in
  // place of its file in a bake that plays, with the manifest's size of it updated so the file
  // reaches its decoder: one line naming the file, exit 2, no image.
  struct Kind {
    std::string prefix, file, options;
    bool volume;
  };
  const std::vector<Kind> kinds = {{"bake_tracks_", "tracks.bin", "--tracks", false},
                                   {"bake_atlas_mesh_", "atlas-mesh.bin", "", false},
                                   {"bake_surface_texture_", "surface-texture.bin", "", false},
                                   {"bake_texture_layers_", "surface-frames.bin", "", false},
                                   {"bake_volume_bin_", "volume.bin", "", true},
                                   {"bake_temporal_codec_", "particles-volume.bin", "", true}};
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_fuzz_" + std::to_string(getpid()));
  fs::path volumeBake;
  auto bakeOf = [&](const Kind& kind) -> const fs::path& {
    if (!kind.volume) return surfaceBake();
    if (volumeBake.empty()) {
      volumeBake = dir / "volume";
      const Result r = kinvis("bake 'builtin:orbital?n=24' --particles 1000 --loop 4 --volume-size 24 --warmup 5 -o '" +
                              volumeBake.string() + "'");
      EXPECT_EQ(r.code, 0) << r.output;
    }
    return volumeBake;
  };
  int replayed = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(KINVIS_SOURCE_DIR) / "tests/regressions/fuzz")) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("bake_", 0) != 0) continue;
    const auto kind = std::find_if(kinds.begin(), kinds.end(), [&](const Kind& k) { return name.rfind(k.prefix, 0) == 0; });
    ASSERT_NE(kind, kinds.end()) << name << ": a bake finding of a kind this test does not place";
    SCOPED_TRACE(name);
    const fs::path& bake = bakeOf(*kind);
    const fs::path copy = dir / name, png = dir / (name + ".png");
    fs::copy(bake, copy);
    // The bake as made plays: what fails below is the finding's file.
    Result r = kinvis("play '" + copy.string() + "' " + kind->options + " --size 64x48 -o '" + png.string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    fs::remove(png);
    fs::copy_file(entry.path(), copy / kind->file, fs::copy_options::overwrite_existing);
    auto manifest = readJson(copy / "manifest.json");
    ASSERT_TRUE(manifest["files"].contains(kind->file));
    manifest["files"][kind->file] = fs::file_size(entry.path());
    std::ofstream(copy / "manifest.json") << manifest.dump();
    r = kinvis("play '" + copy.string() + "' " + kind->options + " --size 64x48 -o '" + png.string() + "'");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(kind->file), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(png));
    ++replayed;
  }
  EXPECT_GE(replayed, 3);  // tracks, atlas mesh and temporal codec findings are in the tree
}

TEST(CliBake, VolumeParticleTfChosenAtPlaybackSelectsParticles) {
  // --iso all: particles on every level set, for play to choose among (Sec. V-B).
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_volume") / "bake";
  Result r = kinvis(kVolumeBake + "--iso all -o '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = readJson(dir / "manifest.json");
  EXPECT_EQ(m["kind"], "volume");
  EXPECT_EQ(m["volume"]["compression"], 4);
  EXPECT_GT(m["volume"]["psnr_mean_db"].get<double>(), 25.0);
  EXPECT_LT(m["volume"]["bytes_per_frame"].get<double>(), 0.3 * m["volume"]["raw_bytes_per_frame"].get<double>());
  EXPECT_LT(m["seam"]["ratio"].get<double>(), 1.3);

  auto shot = [&](const std::string& name, const std::string& options) {
    const fs::path png = dir.parent_path() / (name + ".png");
    const Result p = kinvis("play '" + dir.string() + "' --particle-color 1,0,0 --volume-opacity 0.3 --size 200x200 " +
                            options + " -o '" + png.string() + "'");
    EXPECT_EQ(p.code, 0) << p.output;
    return readPng(png, 200, 200);
  };
  const Rgb all = shot("all", "");
  const int everywhere = redPixels(all);
  EXPECT_GT(everywhere, 200);
  // A particle TF band far above every particle's value hides them all.
  const Rgb high = shot("high", "--iso 1e6");
  EXPECT_LT(redPixels(high), everywhere / 20 + 5);
  const Rgb low = shot("low", "--iso 0.05"), mid = shot("mid", "--iso 0.3");
  EXPECT_GT(redPixels(low), 20);
  EXPECT_GT(meanDifference(low, mid), 0.5);  // different level sets show different particles
}

// Mean contrast |A - B| / |C - B| over the particle pixels (where C differs from B): A the
// particles over the volume rendering, B the volume rendering alone, C the particles alone. 1: the
// particles show as if nothing covered them; 0: they are hidden.
double particleContrast(const Rgb& a, const Rgb& b, const Rgb& c, int* pixels) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i + 2 < c.data.size(); i += 3) {
    double cb = 0, ab = 0;
    for (int k = 0; k < 3; ++k) {
      cb += std::pow((double(c.data[i + k]) - b.data[i + k]) / 255.0, 2);
      ab += std::pow((double(a.data[i + k]) - b.data[i + k]) / 255.0, 2);
    }
    if (std::sqrt(cb) < 0.1) continue;
    sum += std::min(1.5, std::sqrt(ab / cb));
    ++n;
  }
  *pixels = n;
  return n ? sum / n : 0;
}

TEST(CliBake, PlayedVolumeBakeOfAScanShowsItsParticlesAsRenderDoes) {
  // A bake of an MRI-like head at its defaults simulates the level set `render` chooses (Otsu),
  // with room between the splats, and play draws it with render's volume rendering, each splat
  // opaque at its core and the shell it lies on not covering it (the particle layer read ahead by
  // render's tolerance): the particles stand out (contrast 0.53 here, though about half the
  // particle pixels are particles on the far side, behind the shell, as they should be; 0.47
  // without the read-ahead). Before, a default bake spread its particles over every level set and
  // play drew them in a grey fog: faint smears, mostly at the silhouettes (0.21 on the same head).
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_volume_shows");
  ::kinvis::test::UserVolume head = ::kinvis::test::mriHead();
  ::kinvis::test::writeUserVolume(head, dir.string());
  const fs::path bake = dir / "head.bake";
  const Result r = kinvis("bake '" + head.path + "' --loop 12 --warmup 40 -o '" + bake.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto m = readJson(bake / "manifest.json");
  ASSERT_TRUE(m["volume"].contains("ptf"));
  EXPECT_LT(m["volume"]["ptf"]["scalars"].size(), 8u);  // a narrow peak, not every value
  EXPECT_TRUE(m["volume"].contains("rendering_tf"));
  auto shot = [&](const std::string& name, const std::string& options) {
    const fs::path png = dir / (name + ".png");
    const Result p = kinvis("play '" + bake.string() + "' --particle-color 0.1,0.95,0.2 --size 400x300 " + options +
                            " -o '" + png.string() + "'");
    EXPECT_EQ(p.code, 0) << p.output;
    return readPng(png, 400, 300);
  };
  const Rgb a = shot("with", ""), b = shot("volume", "--iso 1e6"), c = shot("particles", "--volume-opacity 0");
  int pixels = 0;
  const double contrast = particleContrast(a, b, c, &pixels);
  EXPECT_GT(pixels, 5000);
  EXPECT_GE(contrast, 0.5) << pixels << " particle pixels";
}

TEST(CliBake, PlayedFramesLoseQualityWithCompression) {
  // The same seed gives the same particles at every compression; PSNR and SSIM of the played
  // frames against the uncompressed bake fall as the ratio grows (the paper's Fig. 14).
  const fs::path dir = ::kinvis::test::freshDir("cli_bake_quality");
  const std::string bake = "bake 'builtin:orbital?n=32' --particles 3000 --loop 16 --volume-size 48 --warmup 20 ";
  for (const char* ratio : {"1", "2", "8"}) {
    const Result r = kinvis(bake + "--compression " + ratio + " -o '" + (dir / ratio).string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  std::vector<double> psnr, ssim;
  for (const char* ratio : {"1", "2", "8"}) {
    const fs::path metrics = dir / (std::string(ratio) + ".json");
    const Result r = kinvis("play '" + (dir / ratio).string() + "' --reference '" + (dir / "1").string() +
                            "' --size 160x160 --frames 4 --volume-opacity 0.3 -o '" + (dir / (std::string(ratio) + ".mp4")).string() +
                            "' --metrics '" + metrics.string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
    const auto m = readJson(metrics);
    psnr.push_back(m["psnr_db_mean"].get<double>());
    ssim.push_back(m["ssim_mean"].get<double>());
  }
  EXPECT_GE(psnr[0], 99.0);  // the reference against itself
  EXPECT_NEAR(ssim[0], 1.0, 1e-9);
  EXPECT_GT(psnr[1], psnr[2] + 1.0);
  EXPECT_GT(ssim[1], ssim[2]);
  EXPECT_GT(psnr[2], 15.0);
}

}  // namespace
