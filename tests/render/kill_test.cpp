// kill -9 of `render`, `bake` and `gallery` at random moments (issue 18): whatever was there at
// the moment of the kill, the output path holds either nothing or a complete, valid output.
// Each job is first run to the end once, which both checks the complete output and times the
// job; then it is started again and killed at moments spread over that time (a fixed
// seed, so a failure can be rerun).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.hpp"
#include "kinvis/core/rng.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Starts `kinvis ARGS...` with its output sent to /dev/null.
pid_t start(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    std::vector<char*> argv{const_cast<char*>(KINVIS_EXE)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(KINVIS_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

/// Runs the job to the end: its exit code and how long it took.
std::pair<int, double> runToEnd(const std::vector<std::string>& args) {
  const auto t0 = Clock::now();
  const pid_t pid = start(args);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, std::chrono::duration<double>(Clock::now() - t0).count()};
}

/// Starts the job and kills it with SIGKILL after `seconds` (or lets it be, when it ended).
void killAfter(const std::vector<std::string>& args, double seconds) {
  const pid_t pid = start(args);
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
}

/// Moments to kill at: spread over (0, duration), jittered by a fixed seed.
std::vector<double> moments(double duration, int count, uint64_t seed) {
  kinvis::Rng rng(seed);
  std::vector<double> out;
  for (int i = 0; i < count; ++i) out.push_back(duration * (i + rng.uniformDouble()) / count);
  return out;
}

std::string probe(const fs::path& video) {
  return kinvis::test::run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                           "stream=width,height,nb_read_frames -of csv=p=0 '" + video.string() + "'")
      .output;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(KillNine, RenderLeavesNoIncompleteVideo) {
  const fs::path dir = kinvis::test::freshDir("kill_render");
  const fs::path out = dir / "clip.mp4";
  const std::vector<std::string> args = {"render", "builtin:sphere?n=8", "--particles", "300", "--warmup", "0",
                                         "--size", "64x48", "--frames", "20", "-o", out.string()};
  const auto [code, seconds] = runToEnd(args);
  ASSERT_EQ(code, 0);
  const std::string complete = probe(out);
  ASSERT_EQ(complete, "64,48,20\n");
  for (double t : moments(seconds, 2, 11)) {
    SCOPED_TRACE("killed after " + std::to_string(t) + " s");
    fs::remove(out);
    killAfter(args, t);
    if (fs::exists(out)) {
      EXPECT_EQ(probe(out), complete);
    }
    // An earlier complete video stays whole while a new run is killed.
    fs::remove(out);
    ASSERT_EQ(runToEnd(args).first, 0);
    killAfter(args, t);
    EXPECT_EQ(probe(out), complete);
  }
}

TEST(KillNine, RenderPngIsWholeOrAbsent) {
  const fs::path dir = kinvis::test::freshDir("kill_png");
  const fs::path out = dir / "frame.png";
  const std::vector<std::string> args = {"render", "builtin:sphere?n=8", "--particles", "300", "--warmup", "40",
                                         "--size", "320x240", "-o", out.string()};
  const auto [code, seconds] = runToEnd(args);
  ASSERT_EQ(code, 0);
  const std::string complete = readFile(out);
  for (double t : moments(seconds, 3, 12)) {
    SCOPED_TRACE("killed after " + std::to_string(t) + " s");
    fs::remove(out);
    killAfter(args, t);
    if (fs::exists(out)) {
      EXPECT_EQ(readFile(out), complete);  // deterministic: the same bytes
    }
  }
}

TEST(KillNine, BakeLeavesNoIncompleteBake) {
  const fs::path dir = kinvis::test::freshDir("kill_bake");
  const fs::path out = dir / "bake";
  const std::vector<std::string> args = {"bake", "builtin:sphere?n=12", "--particles", "600", "--loop", "8",
                                         "--levels", "2", "--atlas-size", "128", "--warmup", "10", "-o", out.string()};
  const auto [code, seconds] = runToEnd(args);
  ASSERT_EQ(code, 0);
  auto playable = [&] {
    const fs::path png = dir / "played.png";
    fs::remove(png);
    const auto r = kinvis::test::kinvis("play '" + out.string() + "' --size 64x48 -o '" + png.string() + "'");
    return r.code == 0 && fs::exists(png);
  };
  ASSERT_TRUE(playable());
  for (double t : moments(seconds, 2, 13)) {
    SCOPED_TRACE("killed after " + std::to_string(t) + " s");
    fs::remove_all(out);
    killAfter(args, t);
    if (fs::exists(out)) {
      EXPECT_TRUE(playable());
    }
    // A killed re-bake leaves the earlier bake playable.
    ASSERT_EQ(runToEnd(args).first, 0);
    killAfter(args, t);
    EXPECT_TRUE(playable());
  }
}

TEST(KillNine, GalleryLeavesOnlyCompleteFiles) {
  const fs::path dir = kinvis::test::freshDir("kill_gallery");
  const fs::path out = dir / "gallery";
  const std::vector<std::string> args = {"gallery", "-o", out.string(), "--only", "pcd", "--size", "128x80",
                                         "--frames", "12", "--particles", "400", "--gif-width", "64"};
  const auto [code, seconds] = runToEnd(args);
  ASSERT_EQ(code, 0);
  for (double t : moments(seconds, 3, 14)) {
    SCOPED_TRACE("killed after " + std::to_string(t) + " s");
    fs::remove_all(out);
    killAfter(args, t);
    if (!fs::exists(out)) continue;
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      if (!e.is_regular_file()) continue;
      const std::string name = e.path().filename().string();
      if (name[0] == '.') continue;  // a temporary (hidden) name, never an output
      const std::string ext = e.path().extension().string();
      if (ext == ".mp4") {
        const std::string p = probe(e.path());
        EXPECT_NE(p.find(",12\n"), std::string::npos) << e.path() << ": " << p;
      } else if (ext == ".gif") {
        const auto r = kinvis::test::run("ffmpeg -v error -i '" + e.path().string() + "' -f null -");
        EXPECT_EQ(r.code, 0) << e.path() << ": " << r.output;
        EXPECT_TRUE(r.output.empty()) << e.path() << ": " << r.output;
      } else if (ext == ".html") {
        EXPECT_NE(readFile(e.path()).find("</html>"), std::string::npos) << e.path();
      } else {
        EXPECT_GT(fs::file_size(e.path()), 0u) << e.path();
      }
    }
  }
}

}  // namespace
