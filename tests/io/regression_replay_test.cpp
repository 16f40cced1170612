// Every file in tests/io/regressions/ (inputs that once crashed, hung or printed library warnings,
// issue 18) replayed through the kinvis program: exit code 2, exactly one line on stderr naming the
// file, nothing on stdout, and no output file left. A new finding is added by dropping a file
// there.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

/// Exit code, stdout and stderr of one shell command, each captured apart; killed after 60 s.
struct Outcome {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Outcome runKinvis(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "timeout -s KILL 60 '" KINVIS_EXE "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(out);
  o.err = slurp(err);
  return o;
}

std::vector<fs::path> regressionFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(KINVIS_SOURCE_DIR) / "tests/io/regressions"))
    if (e.is_regular_file() && e.path().extension() != ".md") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

void expectOneLineError(const Outcome& o, const fs::path& file, const std::string& command) {
  SCOPED_TRACE(command + " " + file.filename().string());
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_NE(o.err.find(file.filename().string()), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("WARNING"), std::string::npos) << o.err;
}

TEST(RegressionReplay, EveryFileIsOneLineAndExitCodeTwo) {
  const std::vector<fs::path> files = regressionFiles();
  ASSERT_GE(files.size(), 10u);
  const fs::path dir = kinvis::test::freshDir("regression_replay");
  for (const fs::path& file : files) {
    // Copied first, so the message names a file without shell-special characters in its path.
    const fs::path input = dir / file.filename();
    fs::copy_file(file, input, fs::copy_options::overwrite_existing);
    const Outcome info = runKinvis("info '" + input.string() + "'", dir);
    expectOneLineError(info, file, "info");
    EXPECT_TRUE(info.out.empty()) << info.out;
    const fs::path png = dir / "out.png";
    fs::remove(png);
    const Outcome render =
        runKinvis("render '" + input.string() + "' -o '" + png.string() + "'", dir);
    expectOneLineError(render, file, "render");
    EXPECT_FALSE(fs::exists(png)) << file;
  }
}

TEST(RegressionReplay, DirectoryWithoutDicomSeriesIsOneLine) {
  const fs::path dir = kinvis::test::freshDir("regression_no_dicom");
  const fs::path input = dir / "series";
  fs::create_directories(input);
  std::ofstream(input / "notes.txt") << "not a DICOM file\n";
  const Outcome o = runKinvis("info '" + input.string() + "'", dir);
  expectOneLineError(o, input, "info");
}

}  // namespace
