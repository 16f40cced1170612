#pragma once
// The options every command that runs particles shares (DESIGN.md "Shared options"), and how
// they become a Domain and a Simulation. `simulate`, `render`, `view`, `bake` all use this.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/api/input.hpp"
#include "kinvis/api/simulation_setup.hpp"
#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis::app {

/// Particle budget when --particles is not given and there is no view (`simulate`).
constexpr size_t kFixedParticles = kDefaultParticleBudget;

/// Values of the shared options as parsed.
struct SimulationCli {
  std::string input;        ///< mesh file, volume file or builtin:NAME?k=v
  size_t particles = 0;     ///< 0 = not given: from the view (start_view.hpp), else kFixedParticles
  uint64_t seed = 1;
  float speed = 0;          ///< world units per step; 0 = relative to the mean spacing
  std::optional<float> pcd, flock, repel;  ///< rule weights (giving one enables the rule)
  std::string prefer;       ///< "X,Y,Z:K" (world) or "down[:K]" (minus the view's up)
  /// World direction "down" means for --prefer down and the prefer rule's default direction:
  /// minus the up of the view the command starts with (render, view, bake set it; +Y up else).
  Vec3f down{0, -1, 0};
  std::string density;      ///< "on" | "off" | "" (default)
  std::string rules;        ///< comma list or "none"; "" = defaults
  std::vector<std::string> sets;  ///< --set RULE.PARAM=VALUE
  float lifetime = -1;      ///< mean lifetime in steps; < 0 = default
  float flockRadius = 2.5f; ///< in mean spacings
  float repelRadius = 1.5f; ///< in mean spacings
  int threads = 0;
  std::string preset;       ///< TOML file; command line wins
  // Volume inputs (raw reader, particle transfer function, derived fields).
  std::string dims, type, spacingText, endian = "little";
  size_t headerBytes = 0;
  std::string iso;            ///< --iso V[,V2...]: narrow PTF peaks
  std::string ptf;            ///< --ptf FILE
  float scale = 1.0f;         ///< derivative kernel sigma, in smallest spacings
  std::string maxMemory = "3G";  ///< budget for the derived fields
  /// Volume PTF when neither --iso nor --ptf is given (empty: a peak at the default isovalue).
  std::function<ParticleTransferFunction(const ScalarVolume&)> defaultPtf;
};

/// Adds the shared options (and the positional INPUT) to a command.
void addSimulationOptions(CLI::App& command, SimulationCli& cli);
/// The input the options name, as the library's InputOptions (raw options and isovalues parsed).
InputOptions inputOptions(const SimulationCli& cli);
/// The simulation the options ask for, as the library's SimulationSetup (particles 0:
/// kFixedParticles; --prefer and --set parsed).
SimulationSetup simulationSetup(const SimulationCli& cli);
/// Sets the worker threads (--threads) and loads the input (kinvis::loadInput).
LoadedInput loadInput(const SimulationCli& cli);
/// The values of an `--iso V[,V2...]` option (empty text: none); ParameterError("iso", ...) else.
std::vector<double> parseIsovalues(const std::string& text);
/// loadInput(cli).domain.
std::shared_ptr<const Domain> loadDomain(const SimulationCli& cli);
/// kinvis::makeSimulation(simulationSetup(cli), domain).
std::unique_ptr<Simulation> makeSimulation(const SimulationCli& cli,
                                           std::shared_ptr<const Domain> domain);

}  // namespace kinvis::app
