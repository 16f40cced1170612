#include "sim_options.hpp"

#include "kinvis/core/parallel.hpp"
#include "preset.hpp"
#include "schema_options.hpp"

namespace kinvis::app {

void addSimulationOptions(CLI::App& cmd, JobCli& cli) {
  cmd.add_option("input", cli.options.input,
                 "mesh file, volume file, or builtin:NAME[?key=value&...]")
      ->required();
  addSchemaGroup(cmd, "Simulation", cli.options);
  addSchemaGroup(cmd, "Volume input", cli.options);
  addSchemaGroup(cmd, "Raw volume input", cli.options);
  addPresetOption(cmd, cli.preset);
}

LoadedInput loadInput(const JobOptions& options) {
  setThreadCount(options.threads);
  return loadInput(inputOptions(options));
}

}  // namespace kinvis::app
