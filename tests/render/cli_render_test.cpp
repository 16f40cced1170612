// `kinvis render` end to end: output types, frame count and size, exit codes for bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <utility>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) { return ::kinvis::test::freshDir("cli_render_" + name); }

const std::string kSmall =
    "render builtin:sphere?n=8 --particles 300 --warmup 3 --size 64x48 ";

TEST(CliRender, Mp4HasTheRequestedFramesAndSize) {
  const fs::path out = tempDir("mp4") / "run.mp4";
  const Result r = kinvis(kSmall + "--frames 6 --orbit 30 --shape stroke -o '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  FILE* pipe = popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                      "stream=width,height,nb_read_frames -of csv=p=0 '" + out.string() + "'").c_str(), "r");
  char line[128] = {0};
  ASSERT_TRUE(pipe && std::fgets(line, sizeof line, pipe));
  pclose(pipe);
  EXPECT_STREQ(line, "64,48,6\n");
  for (const auto& entry : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(entry.path().filename(), "run.mp4");  // no temporary left behind
}

TEST(CliRender, PngIsOneFrameOfTheShadedShape) {
  const fs::path out = tempDir("png") / "one.png";
  const Result r = kinvis(kSmall + "--color direction+lighting -o '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const ::kinvis::test::Rgb img = ::kinvis::test::readPng(out, 64, 48);
  ASSERT_EQ(img.width, 64) << "not a 64x48 PNG";
  // The corners are the background, all one colour; the shape is a lit disc about the centre that
  // covers a good part of the frame, with shading (not one flat colour) inside it.
  const unsigned char* bg = img.at(0, 0);
  auto isBackground = [&](const unsigned char* p) {
    return std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) <= 6;
  };
  for (const auto& [x, y] : {std::pair{63, 0}, std::pair{0, 47}, std::pair{63, 47}})
    EXPECT_TRUE(isBackground(img.at(x, y))) << x << "," << y;
  EXPECT_LT(bg[0] + bg[1] + bg[2], 3 * 80) << "a dark background";
  EXPECT_FALSE(isBackground(img.at(32, 24))) << "the shape is in the middle";
  int shape = 0, minSum = 3 * 255, maxSum = 0;
  double cx = 0, cy = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      const unsigned char* p = img.at(x, y);
      if (isBackground(p)) continue;
      ++shape, cx += x, cy += y;
      minSum = std::min(minSum, p[0] + p[1] + p[2]);
      maxSum = std::max(maxSum, p[0] + p[1] + p[2]);
    }
  ASSERT_GT(shape, 0);
  EXPECT_GT(shape, 64 * 48 / 6);
  EXPECT_LT(shape, 64 * 48 * 9 / 10);
  EXPECT_NEAR(cx / shape, 31.5, 4.0);
  EXPECT_NEAR(cy / shape, 23.5, 4.0);
  EXPECT_GT(maxSum - minSum, 60) << "shaded, not flat";
}

TEST(CliRender, BadOutputPathOrExtensionExitsTwo) {
  const fs::path dir = tempDir("bad");
  for (const std::string& out : {(dir / "clip.avi").string(), (dir / "missing" / "clip.mp4").string(),
                                 (dir / "many.png").string() + "' --frames '3"}) {
    const Result r = kinvis(kSmall + "-o '" + out + "'");
    EXPECT_EQ(r.code, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find("kinvis: "), std::string::npos);
  }
  EXPECT_EQ(kinvis(kSmall + "--size 12by4 -o '" + (dir / "a.mp4").string() + "'").code, 2);
  EXPECT_EQ(kinvis(kSmall + "--shape cube -o '" + (dir / "a.mp4").string() + "'").code, 2);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(CliRender, MissingFfmpegExitsTwoSayingWhatToInstall) {
  const fs::path dir = tempDir("noffmpeg");
  const Result r = kinvis(kSmall + "-o '" + (dir / "a.mp4").string() + "'",
                             "KINVIS_FFMPEG=/nonexistent/ffmpeg");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("install ffmpeg"), std::string::npos) << r.output;
}

TEST(CliRender, CtrlCLeavesNoPartialFile) {
  const fs::path dir = tempDir("sigint");
  const std::string out = (dir / "long.mp4").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 2);
    execl(KINVIS_EXE, KINVIS_EXE, "render", "builtin:sphere?n=8", "--particles", "300", "--warmup",
          "0", "--size", "64x48", "--frames", "100000", "-o", out.c_str(), (char*)nullptr);
    _exit(127);
  }
  // Wait until the temporary video exists, i.e. frames are being written.
  for (int k = 0; k < 200 && fs::is_empty(dir); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(fs::is_empty(dir));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
