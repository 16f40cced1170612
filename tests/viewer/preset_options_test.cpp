// The viewer's "load preset" (presetOptions: every value through the library's setter) gives the
// typed settings `kinvis render --preset FILE` gives, and its mistakes are the same one line.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_run.hpp"
#include "preset.hpp"
#include "support/job_settings.hpp"

namespace kinvis::app {
namespace {

class PresetOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::make_unique<CLI::App>();
    addCommands(*root_);
    dir_ = test::freshDir(
        "preset_options_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  }
  std::string file(const std::string& text) {
    const std::string path = (dir_ / "p.toml").string();
    std::ofstream(path) << text;
    return path;
  }
  // What the viewer loads, and what it shows for a mistake ("" when none).
  JobOptions viewerOptions(const std::string& path) {
    return presetOptions(path, *root_->get_subcommand("view"));
  }
  std::string viewerMessage(const std::string& path) {
    try {
      viewerOptions(path);
    } catch (const InputError& e) {
      return commandLineMessage(e);
    }
    return "";
  }
  std::string renderMessage(const std::string& path) {
    try {
      test::renderCommandOptions({"--preset", path, "-o", "x.png"});
    } catch (const InputError& e) {
      return commandLineMessage(e);
    }
    return "";
  }
  std::unique_ptr<CLI::App> root_;
  std::filesystem::path dir_;
};

const std::string kPreset =
    "input = \"builtin:torus\"\n"
    "[simulation]\nparticles = 500\nseed = 3\nspeed = 0.02\nlifetime = 120\nflock-radius = 3\n"
    "set = [\"density.rate=0.02\"]\n"
    "[rules]\nenabled = [\"flock\", \"density\", \"prefer\"]\n"
    "[rules.flock]\nk = 0.4\n[rules.prefer]\nk = 0.2\n"
    "[camera]\naz = 60\nel = 15\nfov = 40\norbit = 30\n"
    "[appearance]\ncolor = \"direction+lighting\"\nparticle-color = \"0.5,0.25,1\"\nshape = "
    "\"disc\"\n"
    "particle-size = 6.5\nbackground = \"#102030\"\ngooch = true\nsurface-texture = \"lic:pcd1\"\n"
    "[render]\nsize = \"320x200\"\nwarmup = 7\nsteps-per-frame = 3\ntf = \"bone\"\nview-budget = "
    "\"off\"\n"
    "[options]\nsteps = 10\nscreenshot = \"x.png\"\n";  // keys of `simulate` and `view`: skipped

TEST_F(PresetOptions, TheViewerPathGivesWhatRenderPresetGives) {
  const std::string path = file(kPreset);
  const JobOptions viewer = viewerOptions(path);
  const JobOptions render = test::renderCommandOptions({"--preset", path, "-o", "x.png"});
  EXPECT_EQ(test::settingsJson(viewer).dump(1), test::settingsJson(render).dump(1));
  // And what they both hold is the file's, field by field.
  EXPECT_EQ(viewer.input, "builtin:torus");
  EXPECT_EQ(viewer.simulation.options.particles, 500u);
  EXPECT_EQ(viewer.simulation.options.seed, 3u);
  EXPECT_EQ(viewer.simulation.options.lifetime, 120.0f);
  EXPECT_EQ(viewer.simulation.options.flockRadius, 3.0f);
  EXPECT_EQ(viewer.simulation.rules.enabled,
            (std::vector<std::string>{"flock", "density", "prefer"}));
  std::vector<std::string> parameters;  // set = [...], [rules.flock] k, [rules.prefer] k
  for (const RuleParameterValue& p : viewer.simulation.rules.parameters)
    parameters.push_back(p.rule + "." + p.parameter + "=" + std::to_string(p.value));
  std::sort(parameters.begin(), parameters.end());
  EXPECT_EQ(parameters, (std::vector<std::string>{"density.rate=0.020000", "flock.k=0.400000",
                                                  "prefer.k=0.200000"}));
  EXPECT_EQ(viewer.render.camera, "fov=40,az=60,el=15");
  EXPECT_EQ(viewer.render.orbit, 30.0f);
  EXPECT_EQ(viewer.render.style.colorModes, uint32_t(kColorDirection | kColorLighting));
  EXPECT_EQ(viewer.render.style.color, Vec3f(0.5f, 0.25f, 1));
  EXPECT_EQ(viewer.render.style.shape, ParticleShape::Disc);
  EXPECT_EQ(viewer.render.style.sizePixels, 6.5f);
  EXPECT_TRUE(viewer.render.scene.surface.gooch);
  EXPECT_EQ(viewer.render.texture.spec, "lic:pcd1");
  EXPECT_EQ(viewer.render.width, 320);
  EXPECT_EQ(viewer.render.height, 200);
  EXPECT_EQ(viewer.render.warmup, 7);
  EXPECT_EQ(viewer.render.stepsPerFrame, 3);
  EXPECT_EQ(viewer.tf, "bone");
  EXPECT_FALSE(viewer.render.viewBudget);
}

TEST_F(PresetOptions, AnUnknownKeyOrAValueOutOfRangeIsOneLine) {
  const std::string unknown = file("input = \"builtin:sphere\"\n[simulation]\nparticels = 5\n");
  EXPECT_EQ(viewerMessage(unknown), unknown +
                                        ":line 3: unknown key 'particels'; keys are the long "
                                        "option names of `kinvis view --help`");
  const std::string range = file("input = \"builtin:sphere\"\n\n[simulation]\nparticles = 0\n");
  EXPECT_EQ(viewerMessage(range),
            range + ":line 4: particles: --particles: 0 is out of range [1, 1e+08] (an integer)");
  EXPECT_EQ(renderMessage(range), viewerMessage(range));
  const std::string size = file("input = \"builtin:sphere\"\n[render]\nsize = \"10x10000\"\n");
  EXPECT_EQ(viewerMessage(size).rfind(size + ":line 3: size: --size: '10x10000' is not WxH", 0), 0u)
      << viewerMessage(size);
  EXPECT_EQ(renderMessage(size), viewerMessage(size));
  const std::string memory = file("input = \"builtin:sphere\"\nmax-memory = \"lots\"\n");
  EXPECT_EQ(viewerMessage(memory).rfind(memory + ":line 2: max-memory: --max-memory: ", 0), 0u)
      << viewerMessage(memory);
  EXPECT_EQ(renderMessage(memory), viewerMessage(memory));
}

}  // namespace
}  // namespace kinvis::app
