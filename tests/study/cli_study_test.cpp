// `kinvis study generate|analyze|serve` end to end: the kit's files, identical top-down framing of
// the static image and the video, the manifest's click mapping checked against the shading, bad
// input exits with 2, and the collection server stores posted answers.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::run;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) { return ::kinvis::test::freshDir("study_" + name); }


std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Frame `index` of an image or video as RGB bytes, decoded by ffmpeg.
std::vector<uint8_t> decodeFrame(const fs::path& file, int index) {
  const Result r =
      run("ffmpeg -v error -i '" + file.string() + "' -vf 'select=eq(n\\," + std::to_string(index) +
          ")' -frames:v 1 -f rawvideo -pix_fmt rgb24 - 2>/dev/null");
  return std::vector<uint8_t>(r.output.begin(), r.output.end());
}

// A number after "key": in the manifest JSON text (first occurrence after `from`).
double jsonNumber(const std::string& text, const std::string& key, size_t from = 0) {
  const size_t at = text.find("\"" + key + "\":", from);
  EXPECT_NE(at, std::string::npos) << key;
  return std::atof(text.c_str() + at + key.size() + 3);
}

constexpr int kSize = 160;
const std::string kGenerate =
    "study generate --datasets 2 --size 160x160 --seconds 1 --fps 10 --participants 2 "
    "--particles 300 --mesh-n 48 --warmup 5 --seed 4 ";

class StudyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
#ifndef KINVIS_HAVE_RENDER
    GTEST_SKIP() << "kinvis was built without the renderer";
#endif
    // Each test runs in its own process (CTest), maybe in parallel: one kit per process.
    dir_ = new fs::path(tempDir("kit-" + std::to_string(getpid())) / "study");
    const Result r = kinvis(kGenerate + "-o '" + dir_->string() + "'");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  // A skip in SetUpTestSuite does not skip the tests: each one needs the kit.
  void SetUp() override {
    if (!dir_) GTEST_SKIP() << "kinvis was built without the renderer";
  }
  static void TearDownTestSuite() {
    if (dir_) fs::remove_all(dir_->parent_path());
    delete dir_;
    dir_ = nullptr;
  }
  static fs::path* dir_;
};
fs::path* StudyCli::dir_ = nullptr;

TEST_F(StudyCli, GenerateWritesTheWholeKit) {
  const fs::path& dir = *dir_;
  for (const char* f : {"index.html", "study.js", "study.css", "study.json", "study-data.js"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  EXPECT_TRUE(fs::is_directory(dir / "results"));
  for (const char* id : {"practice", "d01", "d02"}) {
    EXPECT_GT(fs::file_size(dir / "stimuli" / (std::string(id) + "-static.png")), 100u) << id;
    EXPECT_GT(fs::file_size(dir / "stimuli" / (std::string(id) + "-kinetic.webm")), 100u) << id;
  }
  // WebM VP9 of the requested size and length (1 s at 10 frames/s).
  const Result probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
          (dir / "stimuli/d01-kinetic.webm").string() + "'");
  EXPECT_EQ(probe.output, "vp9,160,160,10\n");
  // No temporary left beside the study.
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename(), "study");
  const std::string manifest = readFile(dir / "study.json");
  EXPECT_NE(manifest.find("\"projection\": \"orthographic\""), std::string::npos);
  EXPECT_EQ(readFile(dir / "study-data.js").rfind("window.KINVIS_STUDY = {", 0), 0u);
}

TEST_F(StudyCli, StaticAndKineticShareTheFramingAndTheMappingMatchesTheShading) {
  const fs::path& dir = *dir_;
  const std::vector<uint8_t> still = decodeFrame(dir / "stimuli/d01-static.png", 0);
  const std::vector<uint8_t> movie = decodeFrame(dir / "stimuli/d01-kinetic.webm", 0);
  ASSERT_EQ(still.size(), size_t(kSize * kSize * 3));
  ASSERT_EQ(movie.size(), still.size());
  // Identical framing: apart from the particles and compression, the video frame is the image.
  size_t same = 0;
  for (size_t i = 0; i < still.size(); i += 3) {
    const int d = std::abs(int(still[i + 1]) - int(movie[i + 1]));
    same += d < 20;
  }
  EXPECT_GT(double(same) / (kSize * kSize), 0.75);

  // The manifest's pixel -> ground map: the key light comes from the upper left of the image,
  // so left of / above the true peak (slopes facing the light) is brighter than right / below,
  // and the other way round in the valley. A flipped or shifted map breaks this.
  const std::string m = readFile(dir / "study.json");
  const double xMin = jsonNumber(m, "x_min"), xMax = jsonNumber(m, "x_max");
  const double yMin = jsonNumber(m, "y_min"), yMax = jsonNumber(m, "y_max");
  const size_t d01 = m.find("\"id\": \"d01\"");
  ASSERT_NE(d01, std::string::npos);
  auto grey = [&](double px, double py) {
    const size_t i = (size_t(py) * kSize + size_t(px)) * 3;
    return int(still[i]) + still[i + 1] + still[i + 2];
  };
  for (const char* task : {"max", "min"}) {
    const size_t at = m.find("\"" + std::string(task) + "\":", d01);
    const double x = jsonNumber(m, "x", at), y = jsonNumber(m, "y", at);
    const double px = (x - xMin) / (xMax - xMin) * kSize, py = (yMax - y) / (yMax - yMin) * kSize;
    const double r = 4;  // pixels, inside every bump (sigma >= 0.1 world = 7.7 pixels)
    const double sign = std::string(task) == "max" ? 1 : -1;
    EXPECT_GT(sign * (grey(px - r, py) - grey(px + r, py)), 0) << task;
    EXPECT_GT(sign * (grey(px, py - r) - grey(px, py + r)), 0) << task;
  }
  // The square fills the frame but for a thin border of background.
  EXPECT_NE(grey(kSize / 2, kSize / 2), grey(0, 0));
}

TEST_F(StudyCli, AnalyzeScoresPostedStyleResults) {
  // A results file written the way the page writes it: right answers at the true extremes.
  const fs::path& dir = *dir_;
  const std::string m = readFile(dir / "study.json");
  const double xMin = jsonNumber(m, "x_min"), xMax = jsonNumber(m, "x_max");
  const double yMin = jsonNumber(m, "y_min"), yMax = jsonNumber(m, "y_max");
  std::string csv =
      "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out\n";
  for (const std::string id : {"d01", "d02"})
    for (const std::string condition : {"static", "kinetic"})
      for (const std::string task : {"max", "min"}) {
        const size_t dataset = m.find("\"id\": \"" + id + "\"");
        // Static answers the min at the max (wrong); everything else at the true extremum.
        const bool wrong = condition == "static" && task == "min";
        const size_t at = m.find(wrong ? "\"max\":" : "\"" + task + "\":", dataset);
        const double x = jsonNumber(m, "x", at), y = jsonNumber(m, "y", at);
        char row[256];
        std::snprintf(row, sizeof row, "%d,%s,1,0,%s,%s,%s,%.3f,%.3f,0,0,1500,0\n",
                      condition == "static" ? 1 : 2, condition == "static" ? "sa" : "sb",
                      id.c_str(), condition.c_str(), task.c_str(),
                      (x - xMin) / (xMax - xMin) * kSize, (yMax - y) / (yMax - yMin) * kSize);
        csv += row;
      }
  const fs::path results = dir.parent_path() / "mine.csv";
  std::ofstream(results) << csv;
  const fs::path plot = dir.parent_path() / "plot.png";
  const Result r =
      kinvis("study analyze '" + results.string() + "' --manifest '" + dir.string() + "' --plot '" +
             plot.string() + "' --json '" + (dir.parent_path() / "a.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("Find Max\\s+2 \\(100%\\)\\s+2 \\(100%\\)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("Find Min\\s+2 \\(100%\\)\\s+0 \\(0%\\)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("df = 3"))) << r.output;
  EXPECT_GT(fs::file_size(plot), 500u);
  EXPECT_NE(readFile(dir.parent_path() / "a.json").find("\"p_one_sided\""), std::string::npos);
  // A stricter rule changes nothing for exact clicks; a bad rule is exit 2.
  EXPECT_EQ(kinvis("study analyze '" + results.string() + "' --manifest '" + dir.string() +
                   "' --plot none --scoring radius=0.05")
                .code,
            0);
  EXPECT_EQ(kinvis("study analyze '" + results.string() + "' --manifest '" + dir.string() +
                   "' --scoring nearest")
                .code,
            2);
}

TEST_F(StudyCli, BadInputExitsWithTwoAndOneLine) {
  const fs::path base = tempDir("bad");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {std::regex_replace(kGenerate, std::regex("160x160"), "161x160") + "-o '" +
           (base / "a").string() + "'",
       "even"},
      {kGenerate + "--conditions static,sound -o '" + (base / "b").string() + "'",
       "unknown condition"},
      {kGenerate + "--scoring nearest -o '" + (base / "c").string() + "'", "--scoring"},
      {kGenerate + "--set pcd.nothing=1 -o '" + (base / "d").string() + "'", "no parameter"},
      {kGenerate + "--particle-size 500 -o '" + (base / "e").string() + "'",
       "--particle-size: 500 is out of range [0.5, 200]"},
      {kGenerate + "-o '" + dir_->string() + "'", "not empty"},
      {"study analyze '" + (base / "missing.csv").string() + "' --manifest '" + dir_->string() +
           "'",
       "cannot read"},
      {"study analyze '" + (dir_->string() + "/study.json") + "' --manifest '" + dir_->string() +
           "'",
       "not a kinvis study results file"},
      {"study serve '" + base.string() + "'", "not a study directory"},
  };
  for (const Case& c : cases) {
    const Result r = kinvis(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  // Nothing half-made was left behind.
  for (const auto& e : fs::directory_iterator(base)) ADD_FAILURE() << "left behind: " << e.path();
  // --force replaces an earlier study, never a directory with other things in it.
  const fs::path other = tempDir("other");
  std::ofstream(other / "notes.txt") << "keep me";
  const Result force = kinvis(kGenerate + "--force -o '" + other.string() + "'");
  EXPECT_EQ(force.code, 2) << force.output;
  EXPECT_NE(force.output.find("holds no study.json"), std::string::npos) << force.output;
  EXPECT_TRUE(fs::exists(other / "notes.txt"));
  // A bad row in a results file names its line.
  const fs::path bad = base / "bad.csv";
  std::ofstream(bad)
      << "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out\n"
         "1,s,1,0,d01,static,max,1,1,0,0,10,0\n1,s,1,0,d01,static,highest,1,1,0,0,10,0\n";
  const Result r =
      kinvis("study analyze '" + bad.string() + "' --manifest '" + dir_->string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.csv:line 3: task 'highest'"), std::string::npos) << r.output;
}

// ---- the collection server ----------------------------------------------------------------

std::string http(int port, const std::string& request) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(uint16_t(port));
  inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
  if (connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    close(fd);
    return "";
  }
  (void)!write(fd, request.data(), request.size());
  std::string reply;
  char buffer[65536];
  ssize_t n;
  while ((n = read(fd, buffer, sizeof buffer)) > 0) reply.append(buffer, size_t(n));
  close(fd);
  return reply;
}

TEST_F(StudyCli, ServeGivesFilesRangesAndStoresPostedAnswers) {
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out[1], 1);
    close(out[0]);
    execl(KINVIS_EXE, KINVIS_EXE, "study", "serve", dir_->c_str(), "--port", "0",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string line;
  char c;
  while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
  std::smatch match;
  ASSERT_TRUE(std::regex_search(line, match, std::regex("http://127\\.0\\.0\\.1:(\\d+)/"))) << line;
  const int port = std::stoi(match[1]);

  const std::string index = http(port, "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(index.rfind("HTTP/1.1 200 OK", 0), 0u) << index.substr(0, 200);
  EXPECT_NE(index.find("text/html"), std::string::npos);
  EXPECT_EQ(http(port, "GET /../study.json HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 404", 0), 0u);
  EXPECT_EQ(http(port, "GET /%2e%2e/x HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 404", 0), 0u);
  const std::string range =
      http(port, "GET /stimuli/d01-kinetic.webm HTTP/1.1\r\nRange: bytes=0-9\r\n\r\n");
  EXPECT_EQ(range.rfind("HTTP/1.1 206", 0), 0u) << range.substr(0, 200);
  EXPECT_NE(range.find("Content-Length: 10\r\n"), std::string::npos);
  EXPECT_EQ(range.substr(range.find("\r\n\r\n") + 4),
            readFile(*dir_ / "stimuli/d01-kinetic.webm").substr(0, 10));

  const std::string csv =
      "participant,session,trial,practice,dataset,condition,task,px,py,x,y,time_ms,timed_out\n"
      "7,abc,1,0,d01,static,max,1,1,0,0,10,0\n";
  const std::string post =
      http(port,
           "POST /results?participant=7&session=abc HTTP/1.1\r\nContent-Type: text/csv\r\n"
           "Content-Length: " +
               std::to_string(csv.size()) + "\r\n\r\n" + csv);
  EXPECT_EQ(post.rfind("HTTP/1.1 200", 0), 0u) << post;
  EXPECT_EQ(readFile(*dir_ / "results/p007-abc.csv"), csv);
  const std::string junk = "hello";
  EXPECT_EQ(
      http(port,
           "POST /results?participant=7&session=abd HTTP/1.1\r\nContent-Length: 5\r\n\r\n" + junk)
          .rfind("HTTP/1.1 400", 0),
      0u);
  EXPECT_EQ(
      http(port, "POST /results?participant=7&session=../x HTTP/1.1\r\nContent-Length: 0\r\n\r\n")
          .rfind("HTTP/1.1 400", 0),
      0u);
  EXPECT_FALSE(fs::exists(*dir_ / "results/p007-abd.csv"));
  fs::remove(*dir_ / "results/p007-abc.csv");

  // Requests fuzz_study_http found (tests/regressions/fuzz/study_http_*): each gets an HTTP
  // error answer, and the server is still there for the next request.
  int replayed = 0;
  for (const auto& e : fs::directory_iterator(fs::path(KINVIS_SOURCE_DIR) / "tests/regressions/fuzz")) {
    if (e.path().filename().string().rfind("study_http_", 0) != 0) continue;
    ++replayed;
    const std::string reply = http(port, readFile(e.path()));
    EXPECT_EQ(reply.rfind("HTTP/1.1 4", 0), 0u) << e.path() << ": " << reply.substr(0, 200);
    EXPECT_EQ(http(port, "GET / HTTP/1.1\r\n\r\n").rfind("HTTP/1.1 200", 0), 0u) << e.path();
  }
  EXPECT_GE(replayed, 1);

  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  close(out[0]);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
