#pragma once
// Running the kinvis program from tests: a command's exit code and everything it printed, and a
// fresh scratch directory per test under KINVIS_TEST_TMP.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace kinvis::test {

/// What a command did: its exit code (-1 when it did not exit normally) and its stdout + stderr.
struct RunResult {
  int code = -1;
  std::string output;
};

/// Runs a shell command, stderr merged into the captured output.
inline RunResult run(const std::string& command) {
  RunResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `kinvis ARGS` (the program under test), with an optional environment prefix.
inline RunResult kinvis(const std::string& args, const std::string& env = "") {
  return run(env + (env.empty() ? "" : " ") + "'" KINVIS_EXE "' " + args);
}

/// An empty directory KINVIS_TEST_TMP/name-PID (the system temp directory without it). CTest runs
/// each test in its own process, several at once: the process id keeps two tests that pick the
/// same name out of each other's files.
inline std::filesystem::path freshDir(const std::string& name) {
  const char* base = std::getenv("KINVIS_TEST_TMP");
  const std::filesystem::path dir =
      std::filesystem::path(base ? base : std::filesystem::temp_directory_path().string()) /
      (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A whole file's bytes (empty when it cannot be read).
inline std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// Parses a JSON file.
inline nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// An 8-bit RGB image, rows top-down.
struct Rgb {
  int width = 0, height = 0;
  std::vector<unsigned char> data;
  /// The pixel at (x, y).
  const unsigned char* at(int x, int y) const { return &data[(size_t(y) * width + x) * 3]; }
};

/// A PNG of known size decoded through ffmpeg (already a dependency), so tests need no image
/// library; an empty image when it cannot be read or has another size.
inline Rgb readPng(const std::filesystem::path& png, int width, int height) {
  Rgb img;
  const std::filesystem::path raw = png.string() + ".rgb";
  const RunResult r = run("ffmpeg -v error -y -i '" + png.string() + "' -f rawvideo -pix_fmt rgb24 '" +
                          raw.string() + "'");
  if (r.code != 0) return img;
  std::ifstream in(raw, std::ios::binary);
  img.data.assign(std::istreambuf_iterator<char>(in), {});
  if (img.data.size() == size_t(width) * height * 3) img.width = width, img.height = height;
  return img;
}

/// Pixels in columns [x0, x1) (x1 < 0: to the right edge) clearly drawn in pure red, lit or not:
/// the particle colour tests ask for, so particles can be counted against a grey shape.
inline int redPixels(const Rgb& img, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = img.width;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = img.at(x, y);
      n += (p[0] > 90 && p[0] > 2 * p[1] + 30 && p[0] > 2 * p[2] + 30) ? 1 : 0;
    }
  return n;
}

}  // namespace kinvis::test
