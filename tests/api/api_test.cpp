// The public API (docs/api.md): inputs from memory, simulation setup, parameter errors in each
// front end's spelling, and the option schema the front ends are made from.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

#include "cli_run.hpp"
#include "kinvis/kinvis.hpp"
#include "kinvis/particles/rules/rules.hpp"

namespace kinvis {
namespace {

TriMesh octahedron() {
  TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return "parameter " + e.parameter() + " | " + commandLineMessage(e);
  } catch (const InputError& e) {
    return std::string("input | ") + e.what();
  }
  return "no error";
}

TEST(PublicApi, ParameterErrorsNameTheParameterAndEachFrontEndSpellsIt) {
  const LoadedInput in = meshInput(octahedron(), "octahedron");
  SimulationSetup setup;
  setup.options.particles = 100;
  setup.rules.parameters.push_back({"density", "rate", 50});
  EXPECT_EQ(messageOf([&] { makeSimulation(setup, in.domain); }).rfind("parameter density.rate | --set density.rate: 50 is out of range [0, ", 0), 0u);
  const ParameterError e("max_memory", "", "expected a memory size");
  EXPECT_EQ(commandLineMessage(e), "--max-memory: expected a memory size");
  EXPECT_EQ(e.message("max_memory="), "max_memory=: expected a memory size");
  // A caller's own source (a file and line) is left as it is.
  EXPECT_EQ(commandLineSpelling("/tmp/x.txt:3: shape"), "/tmp/x.txt:3: shape");
  EXPECT_EQ(messageOf([&] { parseByteSize("lots"); }).rfind("parameter max_memory | --max-memory: expected a memory size", 0), 0u);
}

TEST(PublicApi, MeshInputIsValidatedAndSharedBySimulations) {
  TriMesh bad = octahedron();
  bad.triangles[3][1] = 17;
  EXPECT_NE(messageOf([&] { meshInput(bad, "arrays"); }).find("arrays"), std::string::npos);
  const LoadedInput in = meshInput(octahedron(), "octahedron");
  SimulationSetup setup;
  setup.options.particles = 500;
  auto a = makeSimulation(setup, in.domain);
  auto b = makeSimulation(setup, in.domain);
  for (int s = 0; s < 5; ++s) a->step(), b->step();
  EXPECT_EQ(a->particles().px, b->particles().px);  // one domain, two simulations, same seed
  EXPECT_EQ(&a->domain(), &b->domain());
}

TEST(PublicApi, RuleSetupTurnsRulesOnAndSetsTheirWeights) {
  const LoadedInput in = meshInput(octahedron());
  SimulationSetup setup;
  setup.options.particles = 200;
  setup.rules.enabled = std::vector<std::string>{};
  setup.rules.pcd = 0.4f;
  setup.rules.prefer = PreferSetup{Vec3f(0, 0, -2), 0.25f};
  auto sim = makeSimulation(setup, in.domain);
  std::set<std::string> on;
  for (auto& r : sim->rules())
    if (r->enabled) on.insert(r->name());
  EXPECT_EQ(on, (std::set<std::string>{"pcd", "prefer"}));
  EXPECT_FLOAT_EQ(static_cast<PcdRule*>(sim->rule("pcd"))->k, 0.4f);
  EXPECT_FLOAT_EQ(static_cast<PreferRule*>(sim->rule("prefer"))->k, 0.25f);
  setup.rules.prefer = PreferSetup{Vec3f(0, 0, 0), std::nullopt};
  EXPECT_NE(messageOf([&] { makeSimulation(setup, in.domain); }).find("parameter prefer"), std::string::npos);
}

TEST(PublicApi, VolumeInputFromMemoryMatchesTheLevelSetsAsked) {
  ScalarVolume v;
  v.dims = Vec3i(20, 20, 20);
  v.spacing = Vec3d(1, 1, 2);
  v.values.resize(v.voxelCount());
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i)
        v.values[v.linear(i, j, k)] = float((v.worldFromIndex(Vec3d(i, j, k)) - v.worldFromIndex(Vec3d(9.5, 9.5, 9.5))).norm());
  LevelSetOptions levels;
  levels.isovalues = {6.0};
  const LoadedInput in = volumeInput(v, levels, "ball");
  EXPECT_TRUE(in.levelSetsChosen);
  SimulationSetup setup;
  setup.options.particles = 400;
  auto sim = makeSimulation(setup, in.domain);
  const Vec3f centre = v.worldFromIndex(Vec3d(9.5, 9.5, 9.5)).cast<float>();
  // The fields are smoothed (sigma one world unit here): the level set of |p - c| = 6 moves in by
  // about sigma^2 / r = 0.17. Ignoring the 1,1,2 spacing would put particles up to 3 units off.
  for (size_t i = 0; i < sim->particles().size(); ++i)
    EXPECT_NEAR((sim->particles().position(i) - centre).norm(), 5.83f, 0.1f) << i;
  levels.ptfFile = "x.ptf";
  EXPECT_NE(messageOf([&] { volumeInput(v, levels); }).find("parameter iso"), std::string::npos);
}

TEST(PublicApi, MetricValuesHaveTheNamesOfTheMetricsJson) {
  const LoadedInput in = meshInput(octahedron());
  SimulationSetup setup;
  setup.options.particles = 300;
  auto sim = makeSimulation(setup, in.domain);
  sim->step();
  std::set<std::string> names;
  for (const MetricValue& v : metricValues(measure(*sim), *sim, 1.0)) names.insert(v.name);
  for (const char* name : {"particles", "pcd_alignment", "direction_consistency", "nn_distance_cv",
                           "surface_distance_max", "nan_count", "respawns", "speed_error_max"})
    EXPECT_TRUE(names.count(name)) << name;
}

TEST(OptionSchema, EveryOptionIsWellFormedAndNamedOnce) {
  std::set<std::string> seen;
  for (const OptionSpec& s : optionSchema()) {
    EXPECT_TRUE(seen.insert(s.name).second) << s.name;
    EXPECT_FALSE(s.doc.empty()) << s.name;
    for (char c : s.name) EXPECT_TRUE((c >= 'a' && c <= 'z') || c == '_') << s.name;
    if (s.kind == OptionKind::Number || s.kind == OptionKind::Integer) EXPECT_LE(s.min, s.max) << s.name;
    if (s.kind == OptionKind::Choice) {
      EXPECT_FALSE(s.choices.empty()) << s.name;
      if (!s.defaultText.empty()) EXPECT_NO_THROW(checkOptionChoice(s, s.defaultText)) << s.name;
    }
    const auto [lo, hi] = sliderRange(s);
    if (s.kind == OptionKind::Number) EXPECT_TRUE(lo >= s.min && hi <= s.max) << s.name;
  }
  EXPECT_THROW(checkOptionValue(optionSpec("pcd"), 1.5), ParameterError);
  EXPECT_NO_THROW(checkOptionValue(optionSpec("pcd"), 1.0));
  EXPECT_THROW(checkOptionValue(optionSpec("texture_length"), 0.0), ParameterError);  // (0, 1]
  EXPECT_THROW(checkOptionValue(optionSpec("particles"), 2.5), ParameterError);      // an integer
}

// The command line is made from the schema: every option of `render` in the schema is in its help
// and enforces the schema's range, with the schema's message.
TEST(OptionSchema, TheCommandLineTakesItsOptionsFromTheSchema) {
  const test::RunResult help = test::kinvis("render --help");
  for (const OptionSpec& s : optionSchema()) {
    if (s.name == "threads" || s.name == "header_bytes") continue;
    EXPECT_NE(help.output.find(commandLineSpelling(s.name)), std::string::npos) << s.name;
  }
  const test::RunResult bad = test::kinvis("render builtin:sphere --pcd 1.5 -o /tmp/kinvis-never.png");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("--pcd: 1.5 is out of range [0, 1]"), std::string::npos) << bad.output;
  const test::RunResult shape = test::kinvis("render builtin:sphere --shape blob -o /tmp/kinvis-never.png");
  EXPECT_NE(shape.output.find("--shape: 'blob': expected one of point, perspective, density, disc, stroke"),
            std::string::npos)
      << shape.output;
}

}  // namespace
}  // namespace kinvis
