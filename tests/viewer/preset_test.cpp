// --preset FILE.toml on `simulate` and `render`: values fill the options the command line left
// unset, the command line wins, and mistakes are one line naming the file and line, exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using Result = ::kinvis::test::RunResult;

class Preset : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::kinvis::test::freshDir(
        "preset_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  }
  std::string file(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();  // named: GCC 12 warns (-Wrestrict) on "'" + a temporary
    std::ofstream(path) << text;
    return "'" + path + "'";
  }
  nlohmann::json simulate(const std::string& args) {
    const std::string out = (dir_ / "m.json").string();
    const Result r = kinvis("simulate " + args + " --steps 2 --metrics '" + out + "'");
    EXPECT_EQ(r.code, 0) << r.output;
    std::ifstream in(out);
    return r.code == 0 ? nlohmann::json::parse(in) : nlohmann::json{};
  }
  fs::path dir_;
};

const std::string kPreset =
    "input = \"builtin:sphere?n=8\"\n"
    "[simulation]\nparticles = 500\nseed = 3\nspeed = 0.02\nlifetime = 120\n"
    "[rules]\nenabled = [\"flock\", \"density\"]\n"
    "[rules.flock]\nk = 0.4\n[rules.density]\nrate = 0.01\n"
    "[render]\nsize = \"64x48\"\nwarmup = 2\n"  // render keys: simulate skips them
    "[camera]\naz = 60\nel = 15\nfov = 40\n";

TEST_F(Preset, FillsEveryOptionAndCarriesTheInput) {
  const nlohmann::json m = simulate("--preset " + file("p.toml", kPreset));
  EXPECT_EQ(m["particles"], 500);
  EXPECT_EQ(m["seed"], 3);
  EXPECT_FLOAT_EQ(m["speed"].get<float>(), 0.02f);
  EXPECT_FLOAT_EQ(m["lifetime"].get<float>(), 120.0f);
  EXPECT_EQ(m["rules"]["enabled"], nlohmann::json::array({"flock", "density"}));
  EXPECT_FLOAT_EQ(m["rules"]["parameters"]["flock"]["k"].get<float>(), 0.4f);
  EXPECT_FLOAT_EQ(m["rules"]["parameters"]["density"]["rate"].get<float>(), 0.01f);
}

TEST_F(Preset, CommandLineWins) {
  const nlohmann::json m =
      simulate("builtin:torus --particles 300 --set flock.k=0.2 --rules flock,repel --preset " +
               file("p.toml", kPreset));
  EXPECT_EQ(m["particles"], 300);
  EXPECT_EQ(m["seed"], 3);  // not on the command line: from the preset
  EXPECT_FLOAT_EQ(m["rules"]["parameters"]["flock"]["k"].get<float>(), 0.2f);
  EXPECT_FLOAT_EQ(m["rules"]["parameters"]["density"]["rate"].get<float>(), 0.01f);
  EXPECT_EQ(m["rules"]["enabled"], nlohmann::json::array({"flock", "repel"}));
  // A weight option beats the preset's parameter of the same rule.
  const nlohmann::json w = simulate("--flock 0.05 --preset " + file("p.toml", kPreset));
  EXPECT_FLOAT_EQ(w["rules"]["parameters"]["flock"]["k"].get<float>(), 0.05f);
}

TEST_F(Preset, RenderReadsTheSameFile) {
  const std::string out = (dir_ / "frame.png").string();
  const Result r = kinvis("render --preset " + file("p.toml", kPreset) + " -o '" + out + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(Preset, CameraViewIsAViewName) {
  const std::string base =
      "input = \"builtin:heightfield?n=16\"\n[simulation]\nparticles = 100\n"
      "[render]\nsize = \"64x48\"\nwarmup = 0\n[camera]\n";
  // `render --preset FILE -o PNG` for a preset of base + camera (built by appending: GCC 12 warns,
  // wrongly, on "'" + std::string&&).
  auto render = [&](const std::string& name, const std::string& camera) {
    std::ofstream(dir_ / (name + ".toml")) << base << camera;
    std::string args = "render --preset '";
    args += (dir_ / (name + ".toml")).string();
    args += "' -o '";
    args += (dir_ / (name + ".png")).string();
    args += "'";
    return kinvis(args);
  };
  auto bytes = [&](const std::string& name) {
    std::ifstream in(dir_ / (name + ".png"), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  Result r = render("named", "view = \"left\"\nel = 10\n");
  ASSERT_EQ(r.code, 0) << r.output;
  r = render("angles", "az = -90\nel = 10\n");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(bytes("named"), bytes("angles"));
  r = render("anatomical", "view = \"anterior\"\n");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--camera"), std::string::npos) << r.output;
}

TEST_F(Preset, MistakesNameTheFileAndLine) {
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"input = \"builtin:sphere\"\n[simulation]\nparticels = 5\n",
       "line 3: unknown key 'particels'"},
      {"input = \"builtin:sphere\"\n\n[simulation]\nparticles = 0\n", "line 4: particles"},
      {"input = \"builtin:sphere\"\n[rules.flock]\nk = 3\n", "line 3: flock.k = 3: out of range"},
      {"input = \"builtin:sphere\"\n[rules.flock]\nweight = 0.1\n",
       "line 3: flock.weight: unknown parameter"},
      {"input = \"builtin:sphere\"\n[rules]\nenabled = [\"swirl\"]\n",
       "line 3: rules.enabled: unknown rule"},
      {"input = \"builtin:sphere\"\nparticles = [1, \n", "line "},
      {"input = \"builtin:sphere\"\n[camera]\nzoom = 2\n", "line 3: camera.zoom: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string path = file("bad.toml", c.text);
    const Result r = kinvis("simulate --steps 1 --preset " + path);
    EXPECT_EQ(r.code, 2) << c.text << r.output;
    EXPECT_NE(r.output.find("bad.toml:" + c.expected), std::string::npos) << c.text << "\n"
                                                                          << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  const Result missing =
      kinvis("simulate builtin:sphere --preset '" + (dir_ / "none.toml").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("none.toml: cannot open"), std::string::npos) << missing.output;
}

}  // namespace
