#pragma once
// The options every command that runs particles shares (DESIGN.md "Shared options"), bound to
// the library's typed job options (kinvis/api/job_options.hpp): each option given on the
// command line or in a preset is set through kinvis::setOption. `simulate`, `render`, `view`,
// `bake` all use this.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "kinvis/api/input.hpp"
#include "kinvis/api/job_options.hpp"
#include "kinvis/api/simulation_setup.hpp"

namespace kinvis::app {

/// Particle budget when --particles is not given and there is no view (`simulate`).
constexpr size_t kFixedParticles = kDefaultParticleBudget;

/// The options of a command as parsed: every job option, typed, and the preset file.
struct JobCli {
  JobOptions
      options;  ///< simulation.options.particles 0 = not given: from the view, else kFixedParticles
  std::string preset;  ///< TOML file; command line wins
};

/// Adds the shared options (and the positional INPUT) and --preset to a command.
void addSimulationOptions(CLI::App& command, JobCli& cli);
/// Sets the worker threads (--threads) and loads the input (kinvis::loadInput).
LoadedInput loadInput(const JobOptions& options);

}  // namespace kinvis::app
