#include "sim_options.hpp"

#include <sstream>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/io/load_volume.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/particles/rules/rules.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/volume/iso_choice.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/volume_fields.hpp"
#include "preset.hpp"

namespace kinvis::app {

void addSimulationOptions(CLI::App& cmd, SimulationCli& cli) {
  cmd.add_option("input", cli.input, "mesh file, volume file, or builtin:NAME[?key=value&...]")
      ->required();
  cmd.add_option("--particles", cli.particles,
                 "particle budget (constant; default: a mean spacing of 7 px at the start view, "
                 "docs/particles.md; simulate: 10000)")
      ->check(CLI::Range(1, 100000000));
  cmd.add_option("--seed", cli.seed, "random seed; the same seed gives the same run on any thread count");
  cmd.add_option("--speed", cli.speed, "world units moved per step (default: 0.002 x bounding-box diagonal)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--pcd", cli.pcd, "principal-curvature-direction weight k_c (Eq. 2), enables the rule")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--flock", cli.flock, "flocking weight k_f (Eq. 3), enables the rule")->check(CLI::Range(0.0, 1.0));
  cmd.add_option(
      "--prefer", cli.prefer,
      "preferred direction (Eq. 4), enables the rule: X,Y,Z:K (world) or down:K (down the view, "
      "the default direction)");
  cmd.add_option("--repel", cli.repel, "magnetic repulsion weight (Sec. IV-D), enables the rule")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--density", cli.density, "density control by lifetimes: on|off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--rules", cli.rules, "exactly these rules: comma list of pcd,flock,prefer,repel,density, or none");
  cmd.add_option("--set", cli.sets, "a rule parameter RULE.PARAM=VALUE (e.g. density.rate=0.01); repeatable");
  cmd.add_option("--lifetime", cli.lifetime, "mean particle lifetime in steps (0 = forever)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--flock-radius", cli.flockRadius, "flocking and density radius, in mean spacings")
      ->check(CLI::Range(0.5, 10.0));
  cmd.add_option("--repel-radius", cli.repelRadius, "repulsion radius, in mean spacings")
      ->check(CLI::Range(0.5, 10.0));
  cmd.add_option("--threads", cli.threads, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);

  const std::string volume = "Volume input";
  cmd.add_option("--iso", cli.iso, "volume: particles on these level sets, V[,V2...] (a narrow PTF)")
      ->group(volume);
  cmd.add_option("--ptf", cli.ptf, "volume: particle transfer function file (Sec. IV-D, docs/volumes.md)")
      ->group(volume);
  cmd.add_option("--scale", cli.scale, "volume: derivative kernel sigma, in voxels (default 1)")
      ->check(CLI::Range(0.25, 16.0))->group(volume);
  cmd.add_option("--max-memory", cli.maxMemory, "volume: budget for derived fields, e.g. 1.5G (default 3G)")
      ->group(volume);
  cmd.add_option("--dims", cli.dims, "raw volume: samples X,Y,Z")->group(volume);
  cmd.add_option("--type", cli.type, "raw volume: u8 i8 u16 i16 u32 i32 f32 f64")->group(volume);
  cmd.add_option("--spacing", cli.spacingText, "raw volume: voxel size SX,SY,SZ (default 1,1,1)")
      ->group(volume);
  cmd.add_option("--header-bytes", cli.headerBytes, "raw volume: bytes to skip before the samples")
      ->group(volume);
  cmd.add_option("--endian", cli.endian, "raw volume: little|big (default little)")
      ->check(CLI::IsMember({"little", "big"}))->group(volume);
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

float parseFloat(const std::string& text, const std::string& option, const std::string& expected) {
  try {
    size_t used = 0;
    const float v = std::stof(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(option, "", "'" + text + "' is not a number; expected " + expected);
}

/// Volume-only options given for a mesh are a mistake worth one clear line, not silence.
void rejectVolumeOptions(const SimulationCli& cli) {
  const char* given = !cli.iso.empty()         ? "--iso"
                      : !cli.ptf.empty()       ? "--ptf"
                      : !cli.type.empty()      ? "--type"
                      : !cli.spacingText.empty() ? "--spacing"
                                               : nullptr;
  if (given)
    throw InputError(given, "", std::string("applies to volumes only, and '") + cli.input +
                                    "' is a mesh");
}

}  // namespace

std::string formatIsovalue(double value) {
  std::ostringstream s;
  s.precision(6);
  s << value;
  return s.str();
}

std::vector<double> parseIsovalues(const std::string& text) {
  std::vector<double> isos;
  for (const std::string& v : splitList(text, ','))
    isos.push_back(parseFloat(v, "--iso", "isovalues V[,V2...]"));
  if (!text.empty() && isos.empty())
    throw InputError("--iso", "", "'" + text + "': expected isovalues V[,V2...]");
  return isos;
}

LoadedInput loadInput(const SimulationCli& cli) {
  setThreadCount(cli.threads);
  const RawVolumeOptions raw{cli.dims, cli.type, cli.spacingText, cli.headerBytes, cli.endian};
  LoadedInput in;
  if (!isVolumeInput(cli.input, raw)) {
    rejectVolumeOptions(cli);
    in.domain = std::make_shared<SurfaceDomain>(loadMesh(cli.input));
    return in;
  }
  FieldOptions fields;
  fields.scale = cli.scale;
  fields.maxMemoryBytes = parseByteSize(cli.maxMemory, "--max-memory");
  // From the header, before the samples are read (issue 19): a scan too large is refused at once.
  if (const auto dims = volumeDimsFromHeader(cli.input, raw)) checkFieldsFitBudget(cli.input, *dims, fields);
  auto volume = std::make_shared<ScalarVolume>(loadVolume(cli.input, raw));
  const std::vector<double> isos = parseIsovalues(cli.iso);
  if (!isos.empty() && !cli.ptf.empty())
    throw InputError("--iso", "", "give --iso or --ptf, not both");
  const bool byDefault = isos.empty() && cli.ptf.empty() && cli.defaultPtf;
  if (isos.empty() && cli.ptf.empty() && !byDefault) {
    const IsoChoice choice = chooseIso(*volume);
    if (choice.fromData) log::info("iso " + formatIsovalue(choice.value) + " " + choice.reason + "; --iso to change");
  }
  in.domain = std::make_shared<VolumeDomain>(
      *volume, byDefault ? cli.defaultPtf(*volume) : makeParticleTf(*volume, isos, cli.ptf), fields);
  in.volume = std::move(volume);
  return in;
}

std::shared_ptr<const Domain> loadDomain(const SimulationCli& cli) { return loadInput(cli).domain; }

namespace {

void applyPrefer(Simulation& sim, const std::string& text) {
  const std::string expected = "X,Y,Z:K (world) or down:K (down the view), e.g. down:0.1";
  const auto colon = text.find(':');
  auto* rule = static_cast<PreferRule*>(sim.rule("prefer"));
  const bool down = text.substr(0, colon) == "down";  // makeSimulation already set the view's down
  const auto xyz = splitList(text.substr(0, colon), ',');
  if (!down && xyz.size() != 3)
    throw InputError("--prefer", "", "'" + text + "': expected " + expected);
  if (!down) {
    rule->x = parseFloat(xyz[0], "--prefer", expected);
    rule->y = parseFloat(xyz[1], "--prefer", expected);
    rule->z = parseFloat(xyz[2], "--prefer", expected);
  }
  if (Vec3f(rule->x, rule->y, rule->z).norm() == 0)
    throw InputError("--prefer", "", "the preferred direction is zero; expected " + expected);
  if (colon != std::string::npos) {
    rule->k = parseFloat(text.substr(colon + 1), "--prefer", expected);
    if (rule->k < 0 || rule->k > 1) throw InputError("--prefer", "", "K must be in [0, 1]");
  }
}

void applySet(Simulation& sim, const std::string& assignment) {
  const std::string expected = "RULE.PARAM=VALUE, e.g. density.rate=0.01";
  const auto dot = assignment.find('.'), eq = assignment.find('=');
  if (dot == std::string::npos || eq == std::string::npos || eq < dot)
    throw InputError("--set", "", "'" + assignment + "': expected " + expected);
  const std::string ruleName = assignment.substr(0, dot), param = assignment.substr(dot + 1, eq - dot - 1);
  Rule* rule = sim.rule(ruleName);
  if (!rule) throw InputError("--set", "", "unknown rule '" + ruleName + "' in '" + assignment + "'");
  std::string known;
  for (RuleParam& p : rule->params()) {
    known += (known.empty() ? "" : ", ") + p.name;
    if (p.name != param) continue;
    const float v = parseFloat(assignment.substr(eq + 1), "--set", expected);
    if (v < p.min || v > p.max)
      throw InputError("--set", "", assignment + ": out of range [" + std::to_string(p.min) + ", " +
                                        std::to_string(p.max) + "]");
    *p.value = v;
    return;
  }
  throw InputError("--set", "", "rule '" + ruleName + "' has no parameter '" + param + "'; it has " + known);
}

}  // namespace

std::unique_ptr<Simulation> makeSimulation(const SimulationCli& cli, std::shared_ptr<const Domain> domain) {
  SimulationOptions options;
  options.particles = cli.particles > 0 ? cli.particles : kFixedParticles;
  options.seed = cli.seed;
  options.speed = cli.speed;
  if (cli.lifetime >= 0) options.lifetime = cli.lifetime;
  options.flockRadius = cli.flockRadius;
  options.repelRadius = cli.repelRadius;
  auto sim = std::make_unique<Simulation>(std::move(domain), options);

  // DESIGN.md: with no rule options, pcd, flock, repel and density are on, prefer only with
  // --prefer; --rules names exactly the rules to run; a weight option turns its rule on.
  // Sec. IV-C's water running down the shape: "down" is down the screen, not a fixed world axis.
  auto* prefer = static_cast<PreferRule*>(sim->rule("prefer"));
  prefer->x = cli.down.x(), prefer->y = cli.down.y(), prefer->z = cli.down.z();
  if (!cli.rules.empty()) sim->setEnabledRules(splitList(cli.rules, ','));
  if (cli.pcd) static_cast<PcdRule*>(sim->rule("pcd"))->k = *cli.pcd, sim->rule("pcd")->enabled = true;
  if (cli.flock) static_cast<FlockRule*>(sim->rule("flock"))->k = *cli.flock, sim->rule("flock")->enabled = true;
  if (cli.repel) static_cast<RepelRule*>(sim->rule("repel"))->k = *cli.repel, sim->rule("repel")->enabled = true;
  if (!cli.prefer.empty()) applyPrefer(*sim, cli.prefer), sim->rule("prefer")->enabled = true;
  if (!cli.density.empty()) sim->rule("density")->enabled = cli.density == "on";
  for (const std::string& s : cli.sets) applySet(*sim, s);
  return sim;
}

}  // namespace kinvis::app
