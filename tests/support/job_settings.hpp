#pragma once
// Typed job settings in tests: every field of kinvis::JobOptions as JSON (two ways of setting
// options compare equal only when every field does), and the settings `kinvis render ARGS`
// parses its command line into (the real command's options and preset, without running it).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "kinvis/api/job_options.hpp"
#include "kinvis/core/error.hpp"
#include "render_job.hpp"
#include "sim_options.hpp"

namespace kinvis::test {

inline nlohmann::json vec(const Vec3f& v) {
  return {v.x(), v.y(), v.z()};
}

/// Every field of `o` that a job reads.
inline nlohmann::json settingsJson(const JobOptions& o) {
  nlohmann::json j;
  j["input"] = o.input;
  j["raw"] = {o.raw.dims, o.raw.type, o.raw.spacing, o.raw.headerBytes, o.raw.endian};
  j["levels"] = {o.levels.isovalues, o.levels.ptfFile, o.levels.scale, o.levels.maxMemoryBytes};
  const SimulationOptions& s = o.simulation.options;
  j["simulation"] = {s.particles, s.seed, s.speed, s.flockRadius, s.repelRadius, s.lifetime};
  const RuleSetup& r = o.simulation.rules;
  nlohmann::json rules;
  rules["enabled"] = r.enabled ? nlohmann::json(*r.enabled) : nlohmann::json();
  const auto orNull = [](const std::optional<float>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  rules["pcd"] = orNull(r.pcd), rules["flock"] = orNull(r.flock), rules["repel"] = orNull(r.repel);
  if (r.prefer)
    rules["prefer"] = {r.prefer->direction ? vec(*r.prefer->direction) : nlohmann::json(),
                       orNull(r.prefer->k)};
  rules["density"] = r.density ? nlohmann::json(*r.density) : nlohmann::json();
  for (const RuleParameterValue& p : r.parameters)
    rules["parameters"].push_back({p.rule, p.parameter, p.value});
  j["rules"] = rules;
  j["down"] = vec(o.simulation.down);
  j["threads"] = o.threads;
  const RenderSettings& g = o.render;
  j["render"] = {g.width, g.height, g.warmup, g.stepsPerFrame, g.camera, g.orbit, g.viewBudget};
  j["style"] = {uint32_t(g.style.shape), g.style.colorModes, vec(g.style.color), g.style.colorBlend,
                g.style.sizePixels};
  j["scene"] = {vec(g.scene.background), vec(g.scene.surface.color), g.scene.surface.gooch,
                uint32_t(g.scene.shape), g.scene.volume.stepVoxels,  g.scene.volume.opacityScale};
  j["tf"] = {o.tf, g.tf ? g.tf->toText() : ""};
  j["texture"] = {g.texture.spec,  g.texture.length,   g.texture.density,
                  g.texture.width, g.texture.strength, g.texture.size};
  j["job"] = {o.frames, o.fps, o.metrics};
  return j;
}

/// The job options `kinvis render ARGS` (ARGS without the command name) parses into: the real
/// render options, --preset and every other command beside it, nothing run. CLI11's and the
/// library's errors are thrown.
inline JobOptions renderCommandOptions(const std::vector<std::string>& args) {
  CLI::App root;
  app::addCommands(root);
  root.remove_subcommand(root.get_subcommand("render"));
  CLI::App* render = root.add_subcommand("render");
  app::JobCli cli;
  std::string output;
  app::addSimulationOptions(*render, cli);
  app::addRenderOptions(*render, cli.options);
  render->add_option("-o,--output", output)->required();
  std::vector<std::string> argv{"render"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::reverse(argv.begin(), argv.end());  // CLI11 takes the arguments last first
  root.parse(argv);
  return cli.options;
}

/// The words of a command line as a POSIX shell splits them (single quotes; no variables).
inline std::vector<std::string> shellWords(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool inWord = false, quoted = false, escaped = false;
  for (const char c : line) {
    if (escaped) {
      word += c, escaped = false;
    } else if (quoted) {
      if (c == '\'')
        quoted = false;
      else
        word += c;
    } else if (c == '\'') {
      quoted = inWord = true;
    } else if (c == '\\') {
      escaped = inWord = true;
    } else if (c == ' ') {
      if (inWord) words.push_back(word), word.clear(), inWord = false;
    } else {
      word += c, inWord = true;
    }
  }
  if (inWord) words.push_back(word);
  return words;
}

}  // namespace kinvis::test
