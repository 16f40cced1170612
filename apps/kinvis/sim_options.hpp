#pragma once
// The options every command that runs particles shares (DESIGN.md "Shared options"), and how
// they become a Domain and a Simulation. `simulate`, `render`, `view`, `bake` all use this.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/particles/domain.hpp"
#include "kinvis/particles/simulation.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"

namespace kinvis::app {

/// Particle budget when --particles is not given and there is no view (`simulate`).
constexpr size_t kFixedParticles = 10000;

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

/// What an input became: the domain particles live on, and for volumes the volume itself (the
/// renderer ray-casts it). Meshes are in the SurfaceDomain.
struct LoadedInput {
  std::shared_ptr<const Domain> domain;
  std::shared_ptr<const ScalarVolume> volume;  ///< null for meshes
};

/// Adds the shared options (and the positional INPUT) to a command.
void addSimulationOptions(CLI::App& command, SimulationCli& cli);
/// Loads the input and builds its domain (mesh: SurfaceDomain; volume: VolumeDomain with the
/// PTF of --iso / --ptf). Throws InputError for bad files or options.
LoadedInput loadInput(const SimulationCli& cli);
/// The values of an `--iso V[,V2...]` option (empty text: none); InputError("--iso", ...) else.
std::vector<double> parseIsovalues(const std::string& text);
/// An isovalue as messages print it (6 significant digits: "412", "0.5").
std::string formatIsovalue(double value);
/// loadInput(cli).domain.
std::shared_ptr<const Domain> loadDomain(const SimulationCli& cli);
/// Builds the simulation with the rules and parameters the options ask for (particles 0:
/// kFixedParticles).
std::unique_ptr<Simulation> makeSimulation(const SimulationCli& cli,
                                           std::shared_ptr<const Domain> domain);

}  // namespace kinvis::app
