#include "sim_options.hpp"

#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/particles/rules/rules.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/volume_fields.hpp"
#include "preset.hpp"
#include "schema_options.hpp"

namespace kinvis::app {

void addSimulationOptions(CLI::App& cmd, SimulationCli& cli) {
  cmd.add_option("input", cli.input, "mesh file, volume file, or builtin:NAME[?key=value&...]")
      ->required();
  addSchemaOption(cmd, "particles", cli.particles);
  addSchemaOption(cmd, "seed", cli.seed);
  addSchemaOption(cmd, "speed", cli.speed);
  addSchemaOption(cmd, "pcd", cli.pcd);
  addSchemaOption(cmd, "flock", cli.flock);
  addSchemaOption(cmd, "prefer", cli.prefer);
  addSchemaOption(cmd, "repel", cli.repel);
  addSchemaOption(cmd, "density", cli.density);
  addSchemaOption(cmd, "rules", cli.rules);
  addSchemaOption(cmd, "set", cli.sets);
  addSchemaOption(cmd, "lifetime", cli.lifetime);
  addSchemaOption(cmd, "flock_radius", cli.flockRadius);
  addSchemaOption(cmd, "repel_radius", cli.repelRadius);
  addSchemaOption(cmd, "threads", cli.threads);
  addSchemaOption(cmd, "iso", cli.iso);
  addSchemaOption(cmd, "ptf", cli.ptf);
  addSchemaOption(cmd, "scale", cli.scale);
  addSchemaOption(cmd, "max_memory", cli.maxMemory);
  addSchemaOption(cmd, "dims", cli.dims);
  addSchemaOption(cmd, "type", cli.type);
  addSchemaOption(cmd, "spacing", cli.spacingText);
  addSchemaOption(cmd, "header_bytes", cli.headerBytes);
  addSchemaOption(cmd, "endian", cli.endian);
  addPresetOption(cmd, cli.preset);
}

namespace {

std::vector<std::string> splitList(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

float parseFloat(const std::string& text, const std::string& parameter, const std::string& expected) {
  try {
    size_t used = 0;
    const float v = std::stof(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw ParameterError(parameter, "", "'" + text + "' is not a number; expected " + expected);
}

PreferSetup parsePrefer(const std::string& text) {
  const std::string expected = "X,Y,Z:K (world) or down:K (down the view), e.g. down:0.1";
  const auto colon = text.find(':');
  const std::string head = text.substr(0, colon);
  PreferSetup prefer;
  if (head != "down") {
    const auto xyz = splitList(head, ',');
    if (xyz.size() != 3) throw ParameterError("prefer", "", "'" + text + "': expected " + expected);
    prefer.direction = Vec3f(parseFloat(xyz[0], "prefer", expected), parseFloat(xyz[1], "prefer", expected),
                             parseFloat(xyz[2], "prefer", expected));
    if (prefer.direction->norm() == 0)
      throw ParameterError("prefer", "", "the preferred direction is zero; expected " + expected);
  }
  if (colon != std::string::npos) prefer.k = parseFloat(text.substr(colon + 1), "prefer", expected);
  return prefer;
}

RuleParameterValue parseSet(const std::string& assignment) {
  const std::string expected = "RULE.PARAM=VALUE, e.g. density.rate=0.01";
  const auto dot = assignment.find('.'), eq = assignment.find('=');
  if (dot == std::string::npos || eq == std::string::npos || eq < dot)
    throw InputError("--set", "", "'" + assignment + "': expected " + expected);
  RuleParameterValue p{assignment.substr(0, dot), assignment.substr(dot + 1, eq - dot - 1), 0};
  p.value = parseFloat(assignment.substr(eq + 1), p.rule + "." + p.parameter, expected);
  return p;
}

}  // namespace

std::vector<double> parseIsovalues(const std::string& text) {
  std::vector<double> isos;
  for (const std::string& v : splitList(text, ','))
    isos.push_back(parseFloat(v, "iso", "isovalues V[,V2...]"));
  if (!text.empty() && isos.empty())
    throw ParameterError("iso", "", "'" + text + "': expected isovalues V[,V2...]");
  return isos;
}

InputOptions inputOptions(const SimulationCli& cli) {
  InputOptions in;
  in.input = cli.input;
  // Raw-volume options given for a mesh are a mistake worth one clear line, not silence.
  if (cli.dims.empty() && !isVolumeInput(cli.input)) {
    const char* given = !cli.type.empty() ? "type" : !cli.spacingText.empty() ? "spacing" : nullptr;
    if (given)
      throw ParameterError(given, "", std::string("applies to volumes only, and '") + cli.input + "' is a mesh");
  }
  in.raw = parseRawVolumeOptions({cli.dims, cli.type, cli.spacingText, cli.headerBytes, cli.endian});
  in.levels.allLevelSets = cli.iso == "all";
  if (!in.levels.allLevelSets) in.levels.isovalues = parseIsovalues(cli.iso);
  in.levels.ptfFile = cli.ptf;
  in.levels.scale = cli.scale;
  in.levels.maxMemoryBytes = parseByteSize(cli.maxMemory);
  in.levels.defaultPtf = cli.defaultPtf;
  return in;
}

LoadedInput loadInput(const SimulationCli& cli) {
  setThreadCount(cli.threads);
  return loadInput(inputOptions(cli));
}

std::shared_ptr<const Domain> loadDomain(const SimulationCli& cli) { return loadInput(cli).domain; }

SimulationSetup simulationSetup(const SimulationCli& cli) {
  SimulationSetup setup;
  SimulationOptions& options = setup.options;
  options.particles = cli.particles;  // 0: from the view, else kFixedParticles
  options.seed = cli.seed;
  options.speed = cli.speed;
  if (cli.lifetime >= 0) options.lifetime = cli.lifetime;
  options.flockRadius = cli.flockRadius;
  options.repelRadius = cli.repelRadius;
  setup.down = cli.down;
  RuleSetup& rules = setup.rules;
  if (!cli.rules.empty()) rules.enabled = splitList(cli.rules, ',');
  rules.pcd = cli.pcd, rules.flock = cli.flock, rules.repel = cli.repel;
  if (!cli.prefer.empty()) rules.prefer = parsePrefer(cli.prefer);
  if (!cli.density.empty()) rules.density = cli.density == "on";
  for (const std::string& s : cli.sets) rules.parameters.push_back(parseSet(s));
  return setup;
}

std::unique_ptr<Simulation> makeSimulation(const SimulationCli& cli, std::shared_ptr<const Domain> domain) {
  return makeSimulation(simulationSetup(cli), std::move(domain));
}

}  // namespace kinvis::app
