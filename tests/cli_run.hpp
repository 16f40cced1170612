#pragma once
// Running the kinvis program from tests: a command's exit code and everything it printed, and a
// fresh scratch directory per test under KINVIS_TEST_TMP.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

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

/// An empty directory KINVIS_TEST_TMP/name (the system temp directory without it).
inline std::filesystem::path freshDir(const std::string& name) {
  const char* base = std::getenv("KINVIS_TEST_TMP");
  const std::filesystem::path dir =
      std::filesystem::path(base ? base : std::filesystem::temp_directory_path().string()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Parses a JSON file.
inline nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace kinvis::test
