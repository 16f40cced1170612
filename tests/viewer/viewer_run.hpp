#pragma once
// Running `kinvis view` from tests: under its own virtual X server (xvfb-run), with small helpers
// for the scripts it reads.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"

namespace kinvis::test {

/// Whether xvfb-run is installed (the viewer tests skip without it).
inline bool haveXvfb() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

/// `kinvis COMMAND ARGS` under its own virtual X server. Display numbers start at one derived
/// from the process id, so tests run in parallel (ctest -j) do not race for the same free display.
inline RunResult windowed(const std::string& command, const std::string& args) {
  const std::string first = std::to_string(100 + getpid() % 800);
  return run("xvfb-run -a -n " + first + " -s '-screen 0 1024x768x24' '" KINVIS_EXE "' " + command +
             " " + args);
}

/// `kinvis view ARGS` under its own virtual X server.
inline RunResult view(const std::string& args) { return windowed("view", args); }

/// Writes a text file (a script).
inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace kinvis::test

#define REQUIRE_XVFB()             \
  if (!::kinvis::test::haveXvfb()) \
  GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps)"
