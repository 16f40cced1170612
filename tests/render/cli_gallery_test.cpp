// `kinvis gallery` end to end at a tiny size: every clip is a valid MP4 and GIF, each checked
// clip's metric differs in the expected direction by a margin, the pages reference every clip,
// and bad options or an unwritable directory exit 2 with one line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using Result = ::kinvis::test::RunResult;

const std::vector<std::string> kClips = {"pcd",  "flocking",   "water", "density", "curvature", "fill",
                                         "size", "comparison", "view",  "volume",  "texture"};
const int kWidth = 320, kHeight = 120, kFrames = 6;

/// The clips with a check: metric, +1 (with must be higher) or -1 (lower), and the margin.
struct Expected {
  std::string clip, metric;
  int sign;
  double margin;
};
const std::vector<Expected> kChecked = {{"pcd", "pcd_alignment", +1, 0.15},
                                        {"flocking", "direction_consistency", +1, 0.2},
                                        {"water", "downward_flow", +1, 0.2},
                                        {"density", "nn_distance_cv", -1, 0.1},
                                        {"curvature", "curvature_density_ratio", +1, 0.3}};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string firstLine(const std::string& command) {
  const Result r = ::kinvis::test::run(command);
  return r.output.substr(0, r.output.find('\n'));
}

/// One gallery run shared by the tests that inspect its outputs.
class CliGallery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each test of this suite in its own process, in parallel.
    dir_ = new fs::path(::kinvis::test::freshDir("cli_gallery_full_" + std::to_string(getpid())));
    result_ =
        new Result(kinvis("gallery -o '" + dir_->string() + "' --size " + std::to_string(kWidth) +
                          "x" + std::to_string(kHeight) + " --frames " + std::to_string(kFrames) +
                          " --particles 1500 --gif-width 160"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete result_;
  }
  static fs::path* dir_;
  static Result* result_;
};
fs::path* CliGallery::dir_ = nullptr;
Result* CliGallery::result_ = nullptr;

TEST_F(CliGallery, EveryClipIsAValidMp4AndGifWithTheRequestedFrames) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  for (const std::string& clip : kClips) {
    const std::string mp4 = readFile(*dir_ / (clip + ".mp4")),
                      gif = readFile(*dir_ / (clip + ".gif"));
    ASSERT_GT(mp4.size(), 2000u) << clip;
    EXPECT_EQ(mp4.substr(4, 4), "ftyp") << clip;  // ISO base media file
    ASSERT_GT(gif.size(), 1000u) << clip;
    EXPECT_EQ(gif.substr(0, 6), "GIF89a") << clip;
    EXPECT_EQ(firstLine("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                        "stream=width,height,nb_read_frames -of csv=p=0 '" +
                        (*dir_ / (clip + ".mp4")).string() + "'"),
              "320,120,6")
        << clip;
  }
  std::set<std::string> names;  // no temporary file left behind
  for (const auto& entry : fs::directory_iterator(*dir_))
    names.insert(entry.path().filename().string());
  EXPECT_EQ(names.size(), 2 * kClips.size() + 3);
}

TEST_F(CliGallery, CheckedClipsDifferInTheExpectedDirectionByAMargin) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const nlohmann::json j = ::kinvis::test::readJson(*dir_ / "metrics.json");
  ASSERT_EQ(j["clips"].size(), kClips.size());
  EXPECT_TRUE(j["all_held"].get<bool>());
  for (const nlohmann::json& c : j["clips"]) {
    const std::string name = c["name"];
    const auto expected = std::find_if(kChecked.begin(), kChecked.end(),
                                       [&](const Expected& e) { return e.clip == name; });
    EXPECT_EQ(c["checked"].get<bool>(), expected != kChecked.end()) << name;
    for (const char* half : {"without", "with"}) {
      if (c[half]["metrics"].is_object()) {
        EXPECT_EQ(c[half]["metrics"]["nan_count"], 0) << name;
      }
    }
    EXPECT_TRUE(c["with"]["metrics"].is_object()) << name;  // the right half always has particles
    if (expected == kChecked.end()) continue;
    EXPECT_EQ(c["metric"], expected->metric);
    const double without = c["without"]["metrics"][expected->metric];
    const double with = c["with"]["metrics"][expected->metric];
    EXPECT_GT(expected->sign * (with - without), expected->margin)
        << name << ": " << expected->metric << " with " << with << ", without " << without;
    EXPECT_TRUE(c["held"].get<bool>()) << name;
  }
  // PCD random motion: alignment near 2/pi; with PCD well above it.
  EXPECT_NEAR(j["clips"][0]["without"]["metrics"]["pcd_alignment"].get<double>(), 0.637, 0.06);
}

TEST_F(CliGallery, PagesReferenceEveryClipIncludingTheTextureClip) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const std::string html = readFile(*dir_ / "index.html"), md = readFile(*dir_ / "gallery.md");
  for (const std::string& clip : kClips) {
    EXPECT_NE(html.find("src=\"" + clip + ".mp4\""), std::string::npos) << clip;
    EXPECT_NE(html.find("href=\"" + clip + ".gif\""), std::string::npos) << clip;
    EXPECT_NE(md.find("(" + clip + ".gif)"), std::string::npos) << clip;
  }
  // Fig. 17's clip names its option and nothing is listed as missing any more.
  EXPECT_NE(html.find("--surface-texture lic:pcd2"), std::string::npos);
  EXPECT_NE(md.find("--surface-texture lic:pcd2"), std::string::npos);
  EXPECT_EQ(html.find("Not yet in the gallery"), std::string::npos);
  EXPECT_TRUE(::kinvis::test::readJson(*dir_ / "metrics.json")["missing"].empty());
}

/// Mean absolute difference of horizontal neighbours in rows [y0, y1) of columns [x0, x1).
double detail(const std::string& raw, int x0, int x1, int y0, int y1) {
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x + 1 < x1; ++x)
      sum += std::abs(int(uint8_t(raw[size_t((y * kWidth + x) * 3 + 1)])) - int(uint8_t(raw[size_t((y * kWidth + x + 1) * 3 + 1)])));
  return sum / double((x1 - x0 - 1) * (y1 - y0));
}

/// The first frame of DIR/clip.mp4 as raw RGB, width x height x 3 bytes.
std::string firstFrame(const fs::path& mp4) {
  return ::kinvis::test::run("ffmpeg -v error -i '" + mp4.string() +
                             "' -frames:v 1 -f rawvideo -pix_fmt rgb24 -")
      .output;
}

/// Pixels in rows [y0, y1) that are clearly green (the colour of a check that held).
int greenPixels(const std::string& raw, int y0, int y1) {
  int green = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const uint8_t* p = reinterpret_cast<const uint8_t*>(&raw[size_t((y * kWidth + x) * 3)]);
      green += p[1] > 120 && p[1] > p[0] + 30 && p[1] > p[2] + 30;
    }
  return green;
}

TEST_F(CliGallery, CaptionAndHeldCheckAreDrawnIntoTheFrame) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  const std::string pcd = firstFrame(*dir_ / "pcd.mp4"), size = firstFrame(*dir_ / "size.mp4");
  ASSERT_EQ(pcd.size(), size_t(kWidth * kHeight * 3));
  ASSERT_EQ(size.size(), pcd.size());
  int bright = 0;
  for (int i = 0; i < kWidth * 13; ++i)  // the caption band (scale 1: 13 rows) holds light text
    bright += uint8_t(pcd[size_t(i) * 3]) > 150 && uint8_t(pcd[size_t(i) * 3 + 1]) > 150;
  EXPECT_GT(bright, 100);
  // Under the halves, the checked metric of pcd is drawn green; the unchecked size clip has none.
  const int bandTop = kHeight - 34;
  EXPECT_GT(greenPixels(pcd, bandTop, kHeight), 15);
  EXPECT_LT(greenPixels(size, bandTop, kHeight), 3);
}

TEST_F(CliGallery, TextureClipShowsTheTextureWhereTheViewClipShowsPlainShading) {
  ASSERT_EQ(result_->code, 0) << result_->output;
  // Both left halves show the same torus from the same camera at frame 0, without particles: the
  // texture clip's has the oriented texture on it (Fig. 17 a), the view clip's plain shading.
  const std::string texture = firstFrame(*dir_ / "texture.mp4"), view = firstFrame(*dir_ / "view.mp4");
  ASSERT_EQ(texture.size(), size_t(kWidth * kHeight * 3));
  ASSERT_EQ(view.size(), texture.size());
  const double withTexture = detail(texture, 8, 152, 16, kHeight - 36), plain = detail(view, 8, 152, 16, kHeight - 36);
  std::printf("left half detail: texture clip %.2f, view clip %.2f\n", withTexture, plain);
  EXPECT_GT(withTexture, 1.4 * plain + 0.2);  // measured 2.29 vs 1.31 at this tiny size (4x minified)
}

TEST(CliGalleryInput, UnknownClipExitsTwoWithOneLine) {
  const fs::path dir = ::kinvis::test::freshDir("cli_gallery_only");
  const Result r = kinvis("gallery -o '" + dir.string() + "' --only pcd,nosuch");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("kinvis: --only: no clip 'nosuch'", 0), 0u) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(CliGalleryInput, UnwritableDirectoryExitsTwoWithOneLine) {
  const fs::path dir = ::kinvis::test::freshDir("cli_gallery_unwritable");
  std::ofstream(dir / "file") << "not a directory";
  const Result r = kinvis("gallery -o '" + (dir / "file" / "gallery").string() + "' --frames 3");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("kinvis: -o: ", 0), 0u) << r.output;
  EXPECT_EQ(r.output.find('\n'), r.output.size() - 1) << r.output;
}

TEST(CliGalleryInput, FrameTooSmallForTheCaptionsExitsTwo) {
  const fs::path dir = ::kinvis::test::freshDir("cli_gallery_small");
  const Result r = kinvis("gallery -o '" + dir.string() + "' --size 64x40");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--size"), std::string::npos) << r.output;
}

}  // namespace
