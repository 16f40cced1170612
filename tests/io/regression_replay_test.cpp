// Every file in tests/io/regressions/ (inputs that once crashed, hung or printed library warnings,
// issue 18) replayed through the kinvis program: exit code 2, exactly one line on stderr naming the
// file, nothing on stdout, and no output file left. A new finding is added by dropping a file
// there.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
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

Outcome runKinvis(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = "timeout -s KILL 60 '" KINVIS_EXE "' " + args + " > '" + out.string() +
                          "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = ::kinvis::test::readBytes(out);
  o.err = ::kinvis::test::readBytes(err);
  return o;
}

// Whether the program has `render` (a build without the renderer has not): its help lists it.
bool hasRender(const fs::path& dir) {
  const std::string help = runKinvis("--help", dir).out;
  return help.find("\n  render ") != std::string::npos;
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
  const bool render = hasRender(dir);
  for (const fs::path& file : files) {
    // Copied first, so the message names a file without shell-special characters in its path.
    const fs::path input = dir / file.filename();
    fs::copy_file(file, input, fs::copy_options::overwrite_existing);
    const Outcome info = runKinvis("info '" + input.string() + "'", dir);
    expectOneLineError(info, file, "info");
    EXPECT_TRUE(info.out.empty()) << info.out;
    if (!render) continue;
    const fs::path png = dir / "out.png";
    fs::remove(png);
    const Outcome rendered =
        runKinvis("render '" + input.string() + "' -o '" + png.string() + "'", dir);
    expectOneLineError(rendered, file, "render");
    EXPECT_FALSE(fs::exists(png)) << file;
  }
}

// Directories there are DICOM series (a fuzz finding is the series' one file).
TEST(RegressionReplay, EverySeriesDirectoryIsOneLine) {
  const fs::path dir = kinvis::test::freshDir("regression_series");
  const bool render = hasRender(dir);
  int series = 0;
  for (const auto& e : fs::directory_iterator(fs::path(KINVIS_SOURCE_DIR) / "tests/io/regressions")) {
    if (!e.is_directory()) continue;
    ++series;
    const fs::path input = dir / e.path().filename();
    fs::copy(e.path(), input, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const Outcome info = runKinvis("info '" + input.string() + "'", dir);
    expectOneLineError(info, e.path(), "info");
    if (!render) continue;
    const fs::path png = dir / "out.png";
    const Outcome rendered = runKinvis("render '" + input.string() + "' -o '" + png.string() + "'", dir);
    expectOneLineError(rendered, e.path(), "render");
    EXPECT_FALSE(fs::exists(png));
  }
  EXPECT_GE(series, 1);
}

// Raw-volume findings of fuzz_volume_raw (tests/regressions/fuzz/volume_raw_*): the first line is
// the options DIMS;TYPE;SPACING;HEADER;ENDIAN, the rest the file, as the fuzz target reads them.
TEST(RegressionReplay, RawVolumeOptionsFromTheFuzzerAreOneLine) {
  const fs::path dir = kinvis::test::freshDir("regression_raw");
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(KINVIS_SOURCE_DIR) / "tests/regressions/fuzz")) {
    if (e.path().filename().string().rfind("volume_raw_", 0) != 0) continue;
    ++count;
    const std::string all = ::kinvis::test::readBytes(e.path());
    const size_t newline = all.find('\n');
    ASSERT_NE(newline, std::string::npos);
    std::vector<std::string> f;
    std::stringstream options(all.substr(0, newline));
    for (std::string x; std::getline(options, x, ';');) f.push_back(x);
    f.resize(5);
    const fs::path input = dir / "input.raw";
    std::ofstream(input, std::ios::binary) << all.substr(newline + 1);
    auto quoted = [](const std::string& v) {
      std::string q;
      for (char c : v) q += (std::isalnum(static_cast<unsigned char>(c)) || c == ',' || c == '.' || c == '-') ? std::string(1, c) : "";
      return "'" + q + "'";
    };
    std::string args = "info '" + input.string() + "' --dims " + quoted(f[0].empty() ? "1,1,1" : f[0]) +
                       " --type " + quoted(f[1]);
    if (!f[2].empty()) args += " --spacing " + quoted(f[2]);
    const Outcome o = runKinvis(args, dir);
    SCOPED_TRACE(e.path().filename().string() + ": " + args);
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  }
  EXPECT_GE(count, 1);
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
