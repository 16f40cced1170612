// The public API (docs/api.md): inputs from memory, simulation setup, parameter errors in each
// front end's spelling, and the option schema the front ends are made from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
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
    if (s.kind == OptionKind::Number || s.kind == OptionKind::Integer) {
      EXPECT_LE(s.min, s.max) << s.name;
    }
    if (s.kind == OptionKind::Choice) {
      EXPECT_FALSE(s.choices.empty()) << s.name;
      if (!s.defaultText.empty()) {
        EXPECT_NO_THROW(checkOptionChoice(s, s.defaultText)) << s.name;
      }
    }
    const auto [lo, hi] = sliderRange(s);
    if (s.kind == OptionKind::Number) {
      EXPECT_TRUE(lo >= s.min && hi <= s.max) << s.name;
    }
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
    if (s.group == optionSpec("loop").group || s.group == optionSpec("tracks").group)
      continue;  // bake's, play's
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

// The long options in a command's help, as spelled there (--atlas-size).
std::set<std::string> helpOptions(const std::string& help) {
  std::set<std::string> out;
  for (size_t at = help.find("--"); at != std::string::npos; at = help.find("--", at + 2)) {
    if (at > 0 && help[at - 1] != ' ' && help[at - 1] != ',') continue;  // inside a word
    size_t end = at + 2;
    while (end < help.size() &&
           (std::isalnum(static_cast<unsigned char>(help[end])) || help[end] == '-'))
      ++end;
    out.insert(help.substr(at, end - at));
  }
  return out;
}

// A value the row's range refuses, as text.
std::string outOfRange(const OptionSpec& s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g",
                std::isfinite(s.max) ? s.max * 2 + 1
                : s.minExclusive     ? s.min
                                     : s.min - 1);
  return text;
}

// `bake` and `play` take their options from the schema: their help lists exactly the rows they
// take (bake: the simulation's groups and bakeOptionRows(); play: playOptionRows()) and their own
// -o, DIR, --preset, --screenshot; each row's range is the row's, refused with the schema's
// message.
TEST(OptionSchema, BakeAndPlayTakeTheirOptionsFromTheSchema) {
  struct Command {
    std::string name, prefix, suffix;
    std::vector<const OptionSpec*> rows;
    std::set<std::string> own;
  };
  std::vector<const OptionSpec*> bake =
      optionRows({"Simulation", "Volume input", "Raw volume input"});
  bake.insert(bake.end(), bakeOptionRows().begin(), bakeOptionRows().end());
  const std::vector<Command> commands = {{"bake",
                                          "bake builtin:sphere ",
                                          " -o /tmp/kinvis-never.bake",
                                          bake,
                                          {"--help", "--output", "--preset"}},
                                         {"play",
                                          "play /tmp/kinvis-never.bake ",
                                          " -o /tmp/kinvis-never.png",
                                          playOptionRows(),
                                          {"--help", "--output", "--screenshot"}}};
  for (const Command& c : commands) {
    std::set<std::string> expected = c.own;
    for (const OptionSpec* s : c.rows) {
      const std::string spelling = commandLineSpelling(parameterName(*s));
      EXPECT_TRUE(expected.insert(spelling).second) << c.name << ": two rows spelled " << spelling;
    }
    const test::RunResult help = test::kinvis(c.name + " --help");
    ASSERT_EQ(help.code, 0) << help.output;
    EXPECT_EQ(helpOptions(help.output), expected) << c.name;
    for (const OptionSpec* s : c.rows) {
      const std::string spelling = commandLineSpelling(parameterName(*s));
      EXPECT_NE(help.output.find(spelling + " "), std::string::npos) << spelling;
      EXPECT_NE(help.output.find(s->doc.substr(0, 40)), std::string::npos)
          << c.name << " " << spelling;
      const bool bounded = std::isfinite(s->min) || std::isfinite(s->max);
      std::string bad;
      if ((s->kind == OptionKind::Number || s->kind == OptionKind::Integer) && bounded)
        bad = outOfRange(*s);
      if (s->kind == OptionKind::Choice) bad = "bogus";
      if (bad.empty()) continue;
      const std::string problem = optionValueProblem(*s, bad);
      ASSERT_FALSE(problem.empty()) << spelling << " " << bad << " is in the row's range";
      const test::RunResult r = test::kinvis(c.prefix + spelling + " " + bad + c.suffix);
      EXPECT_EQ(r.code, 2) << c.name << " " << spelling << ": " << r.output;
      EXPECT_NE(r.output.find(spelling + ": " + problem), std::string::npos)
          << r.output << " vs " << problem;
    }
  }
  // The rows of the same meaning are render's own, not copies: play's particle size is render's.
  const auto& play = playOptionRows();
  EXPECT_NE(std::find(play.begin(), play.end(), &optionSpec("particle_size")), play.end());
  EXPECT_EQ(commandLineSpelling(parameterName(optionSpec("play_density"))), "--density");
}

// The one setter: each option's text lands in its typed field, checked against the schema.
TEST(JobOptionsSetter, FillsTheTypedSettingsTheSchemaNames) {
  JobOptions o;
  setOptions(o, {{"particles", "2500"},
                 {"seed", "18446744073709551615"},  // all 64 bits, exactly
                 {"pcd", "0.25"},
                 {"prefer", "0,0,2:0.1"},
                 {"density", "off"},
                 {"rules", "pcd,prefer"},
                 {"set", "density.rate=0.02"},
                 {"set", "flock.k=0.3"},
                 {"lifetime", "0"},
                 {"iso", "0.2,0.45"},
                 {"max_memory", "1.5G"},
                 {"size", "320x200"},
                 {"shape", "disc"},
                 {"color", "direction+lighting"},
                 {"background", "#ff0000"},
                 {"gooch", "true"},
                 {"tf", "bone"},
                 {"view_budget", "off"},
                 {"texture_size", "512"},
                 {"frames", "12"}});
  EXPECT_EQ(o.simulation.options.particles, 2500u);
  EXPECT_EQ(o.simulation.options.seed, 18446744073709551615ull);
  EXPECT_EQ(o.simulation.rules.pcd, 0.25f);
  ASSERT_TRUE(o.simulation.rules.prefer && o.simulation.rules.prefer->direction);
  EXPECT_EQ(*o.simulation.rules.prefer->direction, Vec3f(0, 0, 2));
  EXPECT_EQ(o.simulation.rules.prefer->k, 0.1f);
  EXPECT_EQ(o.simulation.rules.density, false);
  EXPECT_EQ(o.simulation.rules.enabled, (std::vector<std::string>{"pcd", "prefer"}));
  ASSERT_EQ(o.simulation.rules.parameters.size(), 2u);  // repeatable: both kept, in order
  EXPECT_EQ(o.simulation.rules.parameters[1].rule + "." + o.simulation.rules.parameters[1].parameter, "flock.k");
  EXPECT_EQ(o.simulation.options.lifetime, 0.0f);
  EXPECT_EQ(o.levels.isovalues, (std::vector<double>{0.2f, 0.45f}));  // as --iso has always read them
  EXPECT_EQ(o.levels.maxMemoryBytes, size_t(1.5 * (1 << 30)));
  EXPECT_EQ(o.render.width, 320);
  EXPECT_EQ(o.render.height, 200);
  EXPECT_EQ(o.render.style.shape, ParticleShape::Disc);
  EXPECT_EQ(o.render.scene.shape, ParticleShape::Disc);  // the scene follows the particles' shape
  EXPECT_EQ(o.render.style.colorModes, uint32_t(kColorDirection | kColorLighting));
  EXPECT_EQ(o.render.scene.background, Vec3f(1, 0, 0));
  EXPECT_TRUE(o.render.scene.surface.gooch);
  EXPECT_TRUE(o.render.tf.has_value());
  EXPECT_EQ(o.tf, "bone");
  EXPECT_FALSE(o.render.viewBudget);
  EXPECT_EQ(o.render.texture.size, 512);
  EXPECT_EQ(o.frames, 12);
  // setOptionValues replaces a repeatable option's values.
  setOptionValues(o, "set", {"repel.k=0.5"});
  ASSERT_EQ(o.simulation.rules.parameters.size(), 1u);
  EXPECT_EQ(o.simulation.rules.parameters[0].value, 0.5f);
  // The defaults are the schema's.
  const JobOptions d;
  EXPECT_EQ(std::to_string(d.simulation.options.seed), optionSpec("seed").defaultText);
  EXPECT_EQ(std::to_string(d.render.width) + "x" + std::to_string(d.render.height), optionSpec("size").defaultText);
  EXPECT_EQ(d.render.texture.spec, optionSpec("surface_texture").defaultText);
}

// bake's own rows set its settings; the rows it shares with render and the simulation come along.
TEST(JobOptionsSetter, BakeSettingsAreTheBakeRowsAndTheRowsBakeShares) {
  const BakeSettings d = bakeSettings(JobOptions{});
  EXPECT_EQ(std::to_string(d.loop), optionSpec("loop").defaultText);
  EXPECT_EQ(std::to_string(d.warmup), optionSpec("bake_warmup").defaultText);
  EXPECT_EQ(std::to_string(d.compression), optionSpec("compression").defaultText);
  EXPECT_FALSE(d.lifetime.has_value());  // the longest the loop allows
  JobOptions o;
  setOptions(o, {{"loop", "16"}, {"bake_warmup", "20"}, {"fps", "12"}, {"camera", "left"},
                 {"surface_texture", "lic:pcd1"}, {"lifetime", "10"}, {"loop", "24"}});
  const BakeSettings s = bakeSettings(o);
  EXPECT_EQ(s.loop, 24);
  EXPECT_EQ(s.warmup, 20);
  EXPECT_EQ(o.render.warmup, 60);  // render's warm-up is another row
  EXPECT_EQ(s.fps, 12);
  EXPECT_EQ(s.camera, "left");
  EXPECT_EQ(s.texture.spec, "lic:pcd1");
  ASSERT_TRUE(s.lifetime.has_value());
  EXPECT_EQ(*s.lifetime, 10.0f);
  EXPECT_EQ(o.given, (std::vector<std::string>{"loop", "bake_warmup", "fps", "camera", "surface_texture", "lifetime"}));
  // Errors name the spelling: bake's warm-up is --warmup, play's density --density.
  EXPECT_EQ(messageOf([&] { setOption(o, "bake_warmup", "200000"); }),
            "parameter warmup | --warmup: 200000 is out of range [0, 100000] (an integer)");
  EXPECT_EQ(messageOf([&] { setOption(o, "play_density", "2"); }), "parameter density | --density: 2 is out of range [0, 1]");
  EXPECT_EQ(messageOf([&] { checkBakeSettings(bakeSettings(o)); }), "no error");
  o.bake.compression = 3;
  EXPECT_EQ(messageOf([&] { checkBakeSettings(bakeSettings(o)); }),
            "parameter compression | --compression: 3: expected 1, 2, 4 or 8");
  o.bake.compression = 4, o.bake.radius = 0.01f;  // the row's bound, rounded to a float
  EXPECT_EQ(messageOf([&] { checkBakeSettings(bakeSettings(o)); }), "no error");
}

TEST(JobOptionsSetter, AnUnknownNameOrABadValueIsOneLineInTheFrontEndsSpelling) {
  JobOptions o;
  EXPECT_EQ(messageOf([&] { setOption(o, "particels", "5"); }),
            "parameter particels | --particels: unknown option; the options are those of docs/api.md \"Options\"");
  EXPECT_EQ(messageOf([&] { setOption(o, "particles", "0"); }),
            "parameter particles | --particles: 0 is out of range [1, 1e+08] (an integer)");
  EXPECT_EQ(messageOf([&] { setOption(o, "pcd", "lots"); }), "parameter pcd | --pcd: 'lots' is not a number");
  EXPECT_EQ(messageOf([&] { setOption(o, "endian", "middle"); }),
            "parameter endian | --endian: 'middle': expected one of little, big");
  EXPECT_EQ(messageOf([&] { setOption(o, "max_memory", "lots"); }).rfind("parameter max_memory | --max-memory: ", 0), 0u);
  EXPECT_EQ(messageOf([&] { setOption(o, "size", "10x2"); }).rfind("parameter size | --size: '10x2' is not WxH", 0), 0u);
  EXPECT_EQ(messageOf([&] { setOption(o, "set", "density"); }).rfind("parameter set | --set: 'density': expected", 0), 0u);
  EXPECT_EQ(messageOf([&] { setOption(o, "gooch", "maybe"); }), "parameter gooch | --gooch: 'maybe': expected true or false");
  // A failed value leaves the field as it was.
  EXPECT_EQ(o.simulation.options.particles, SimulationOptions{0}.particles);
  EXPECT_EQ(o.render.width, 1024);
}

TEST(JobOptionsSetter, EveryOptionSetsAFieldAndTheCommandLineWordsReadBack) {
  for (const OptionSpec& s : optionSchema()) {
    EXPECT_NE(s.apply, nullptr) << s.name;
    EXPECT_EQ(s.repeatable, s.clear != nullptr) << s.name;
  }
  EXPECT_EQ(commandLineWords({{"camera", "up=0,0,1,el=35"}, {"particle_size", "16"}, {"gooch", "true"},
                              {"view_budget", "off"}, {"gooch", "false"}, {"background", "dark blue"}}),
            "--camera up=0,0,1,el=35 --particle-size 16 --gooch --view-budget off --background 'dark blue'");
  EXPECT_EQ(shellWord("it's"), "'it'\\''s'");
  EXPECT_THROW(commandLineWords({{"pcd", "2"}}), ParameterError);
}

}  // namespace
}  // namespace kinvis

namespace kinvis {
namespace {

// renderSequence makes a volume's ray caster on a second thread beside the warm-up steps: the
// particles are those of the steps taken alone, bit for bit, and the first frame shows the volume.
TEST(PublicApi, WarmUpBesideTheVolumesTexturesGivesTheParticlesOfTheStepsAlone) {
  ScalarVolume v;
  v.dims = Vec3i(40, 36, 32);
  v.values.resize(v.voxelCount());
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i)
        v.values[v.linear(i, j, k)] = float((Vec3d(i, j, k) - Vec3d(19.5, 17.5, 15.5)).norm());
  LevelSetOptions levels;
  levels.isovalues = {10.0};
  const LoadedInput in = volumeInput(v, levels, "ball");
  SimulationSetup setup;
  setup.options.particles = 600;
  setup.options.seed = 7;
  RenderSettings rs;
  rs.width = 96, rs.height = 80;
  rs.warmup = 15;
  for (bool viewBudget : {false, true}) {
    rs.viewBudget = viewBudget;
    std::vector<Image> frames;
    const SequenceResult result =
        renderSequence(rs, in, setup, 1, [&](const Image& image) { frames.push_back(image); });
    ASSERT_EQ(frames.size(), 1u);
    // The volume was drawn: the frame is not the background alone.
    const Vec3f bg = rs.scene.background;
    size_t drawn = 0;
    for (int y = 0; y < rs.height; ++y)
      for (int x = 0; x < rs.width; ++x) drawn += (frames[0].at(x, y) - bg).norm() > 0.05f;
    EXPECT_GT(drawn, size_t(rs.width * rs.height / 20)) << viewBudget;
    if (viewBudget) continue;  // the budget's region comes from a render: compared without it
    SimulationSetup alone = setup;
    alone.down = -startCamera(in, rs.camera, float(rs.width) / float(rs.height)).up;  // as renderSequence sets it
    auto sim = makeSimulation(alone, in.domain);
    for (int s = 0; s < rs.warmup; ++s) sim->step();
    const ParticleSet &a = result.simulation->particles(), &b = sim->particles();
    ASSERT_EQ(a.size(), b.size());
    size_t different = 0;
    for (size_t i = 0; i < a.size(); ++i) different += a.position(i) != b.position(i);
    EXPECT_EQ(different, 0u);
  }
}

}  // namespace
}  // namespace kinvis
