// Live PTF editing in `kinvis view` (Sec. IV-D, Fig. 9) under Xvfb: a scripted `ptf` action moves
// every particle to the newly selected level set without restarting the simulation while frames
// keep being drawn, and a preset saved after the edit makes `render --preset` use the same PTF.
// On sphere-field f(p) = |p| (values in [0, sqrt 3]) the level set of v is the sphere of radius v.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "viewer/viewer_run.hpp"

namespace {

namespace fs = std::filesystem;

using ::kinvis::test::kinvis;
using ::kinvis::test::readJson;
using ::kinvis::test::run;
using ::kinvis::test::view;
using ::kinvis::test::writeText;
using Result = ::kinvis::test::RunResult;

fs::path tempDir(const std::string& name) {
  return ::kinvis::test::freshDir("ptf_" + name);
}

const std::string kField =
    "'builtin:sphere-field?n=48' --particles 1500 --size 640x480 --lock-step ";
constexpr double kVoxel = 2.0 / 47.0;  // world units

TEST(ViewerPtf, BadPtfScriptLineExitsTwoWithTheLine) {
  const fs::path dir = tempDir("bad");
  writeText(dir / "s.txt", "0 ptf iso 0.4\n2 ptf points 0.3:0,0.4:1.5\n");
  Result r = run("env -u DISPLAY '" KINVIS_EXE "' view " + kField + "--script '" +
                 (dir / "s.txt").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("s.txt:line 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outside [0, 1]"), std::string::npos) << r.output;
  writeText(dir / "t.txt", "0 ptf peak 0.4\n");
  r = run("env -u DISPLAY '" KINVIS_EXE "' view " + kField + "--script '" +
          (dir / "t.txt").string() + "'");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("t.txt:line 1"), std::string::npos) << r.output;
}

TEST(ViewerPtf, ScriptedPeakMoveMovesTheParticlesWithoutARestartWhileFramesKeepComing) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("move");
  writeText(dir / "s.txt", "10 ptf iso 0.7\n");
  const std::string common = kField + "--iso 0.4 --frames 40 ";
  Result r = view(common + "--metrics '" + (dir / "base.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  r = view(common + "--script '" + (dir / "s.txt").string() + "' --metrics '" +
           (dir / "edit.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json base = readJson(dir / "base.json"), edit = readJson(dir / "edit.json");

  EXPECT_NEAR(base["volume"]["iso_min"].get<double>(), 0.4, 2e-4);
  EXPECT_NEAR(base["volume"]["iso_max"].get<double>(), 0.4, 2e-4);
  EXPECT_NEAR(edit["volume"]["iso_min"].get<double>(), 0.7, 2e-4) << "every particle moved";
  EXPECT_NEAR(edit["volume"]["iso_max"].get<double>(), 0.7, 2e-4);
  EXPECT_DOUBLE_EQ(edit["volume"]["ptf_admitted_fraction"].get<double>(), 1.0);
  EXPECT_LE(edit["surface_distance_max"].get<double>(), 0.05 * kVoxel) << "on the new level set";
  // Lock step runs one step per frame: the same count means the simulation went on, no restart.
  EXPECT_EQ(edit["steps"], base["steps"]);
  EXPECT_EQ(edit["particles"], 1500);
  EXPECT_EQ(edit["frames"], 40) << "every frame was drawn";
  EXPECT_EQ(edit["ptf_rebuilds"], 1);
  EXPECT_GE(edit["ptf_rebuild_frames"].get<long>(), 1) << "frames were drawn during the rebuild";
  EXPECT_GT(edit["ptf_rebuild_seconds"].get<double>(), 0.0);
  EXPECT_EQ(base["ptf_rebuilds"], 0);
}

TEST(ViewerPtf, PresetWithAnEditedPtfRendersTheSamePtf) {
  REQUIRE_XVFB();
  const fs::path dir = tempDir("preset");
  const fs::path preset = dir / "tuned.toml";
  const std::vector<double> scalars{0.3, 0.35, 0.5, 0.55}, weights{0, 1, 1, 0};
  writeText(dir / "s.txt",
            "0 ptf points 0.3:0,0.35:1,0.5:1,0.55:0\n3 save-preset " + preset.string() + "\n");
  Result r = view(kField + "--iso 0.7 --frames 5 --hide-panel --script '" +
                  (dir / "s.txt").string() + "' --metrics '" + (dir / "view.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  ASSERT_TRUE(fs::exists(preset)) << r.output;
  EXPECT_TRUE(fs::exists(dir / "tuned.ptf"));
  std::ifstream in(preset);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("ptf = \"" + (dir / "tuned.ptf").string() + "\""), std::string::npos) << text;
  EXPECT_EQ(text.find("iso ="), std::string::npos) << "the edited PTF replaces --iso\n" << text;

  r = kinvis("render --preset '" + preset.string() + "' --warmup 0 -o '" +
             (dir / "batch.png").string() + "' --metrics '" + (dir / "render.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json viewed = readJson(dir / "view.json"),
                       rendered = readJson(dir / "render.json");
  for (const nlohmann::json* m : {&viewed, &rendered}) {
    const auto& ptf = (*m)["volume"]["ptf"];
    ASSERT_EQ(ptf["scalars"].size(), scalars.size()) << m->dump();
    for (size_t k = 0; k < scalars.size(); ++k) {
      EXPECT_NEAR(ptf["scalars"][k].get<double>(), scalars[k], 1e-12);
      EXPECT_NEAR(ptf["weights"][k].get<double>(), weights[k], 1e-12);
    }
    EXPECT_GE((*m)["volume"]["iso_min"].get<double>(), 0.3);
    EXPECT_LE((*m)["volume"]["iso_max"].get<double>(), 0.55);
    EXPECT_DOUBLE_EQ((*m)["volume"]["ptf_admitted_fraction"].get<double>(), 1.0);
  }
}

}  // namespace
