// The kinvis program on bad mesh input: exit code 2, one line on stderr naming the file, and no
// output file left behind (DESIGN.md, exit codes).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "io/mesh_files.hpp"

namespace kinvis {
namespace {

using namespace testfiles;

struct RunResult {
  int exitCode = -1;
  std::string err;
};

// Runs `kinvis simulate INPUT` with a tiny budget and a metrics file; returns exit code and stderr.
RunResult simulate(const std::string& input, const std::string& metrics) {
  const std::string errPath = (tmpDir() / "cli_stderr.txt").string();
  const std::string cmd = std::string("'") + KINVIS_EXE + "' simulate '" + input +
                          "' --steps 2 --particles 20 --metrics '" + metrics + "' > /dev/null 2> '" +
                          errPath + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(errPath);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

// Expects exit 2 with exactly one stderr line that contains `what`, and no metrics file.
void expectBadInput(const std::string& input, const std::string& what) {
  const std::string metrics = (tmpDir() / "cli_metrics.json").string();
  std::filesystem::remove(metrics);
  const RunResult r = simulate(input, metrics);
  EXPECT_EQ(r.exitCode, 2) << input << "\n" << r.err;
  ASSERT_FALSE(r.err.empty()) << input;
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line expected:\n" << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(metrics)) << "no output on failure";
}

TEST(MeshCli, BadMeshFilesExitTwoWithOneLine) {
  const std::string ply = cubePlyBinary(false);
  const std::string truncated = writeFile("cli_trunc.ply", ply.substr(0, ply.size() - 7));
  expectBadInput(truncated, truncated + ":byte");
  const std::string missing = (tmpDir() / "cli_missing.obj").string();
  expectBadInput(missing, missing + ": file not found");
  const std::string empty = writeFile("cli_empty.stl", "");
  expectBadInput(empty, "is empty");
  const std::string stl = cubeStlBinary();
  expectBadInput(writeFile("cli_trunc.stl", stl.substr(0, 100)), "truncated binary STL");
}

TEST(MeshCli, BuiltinTypoExitsTwoNamingTheKey) {
  expectBadInput("builtin:torus?RR=2", "accepted keys: R, r, n, jitter, seed");
  expectBadInput("builtin:torus?n=abc", "parameter n");
}

}  // namespace
}  // namespace kinvis
