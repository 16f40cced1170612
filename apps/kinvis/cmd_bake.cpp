// kinvis bake INPUT -o DIR: the texture-based precompute of Sec. V. Simulates a looped sequence
// once (Fig. 12) and stores it as surface particle textures in an atlas with density levels
// (V-A), or as a time-compressed particle volume (V-B), plus the looped tracks; `kinvis play`
// shows the result with no simulation.
#include <cstdio>

#include "commands.hpp"
#include "kinvis/api/bake_job.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/render/batch_control.hpp"
#include "schema_options.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

namespace {

struct BakeCli {
  JobCli sim;  ///< the simulation's options and bake's (bakeOptionRows)
  std::string output;
};

void runBake(const BakeCli& cli) {
  const JobOptions& options = cli.sim.options;
  const BakeSettings bake = bakeSettings(options);
  checkBakeSettings(bake);              // bad options fail before any work
  BakeDirWriter out(cli.output);        // a bad -o fails before any work
  installInterruptHandler();
  RunControl control;
  control.cancelled = [] { return interruptRequested(); };
  const BakeSummary summary =
      bakeToDirectory(bake, loadInput(options), options.simulation, out, control);
  log::info("bake written to " + cli.output + " (" + summary.kind + ")");
}

}  // namespace

void addBakeCommand(CLI::App& app) {
  auto cli = std::make_shared<BakeCli>();
  CLI::App* cmd = app.add_subcommand("bake", "precompute a looped particle sequence as textures (Sec. V) for kinvis play");
  addSimulationOptions(*cmd, cli->sim);
  cmd->add_option("-o,--output", cli->output, "bake directory to write")->required();
  // loop, levels, ..., the oriented texture, camera, fps
  addSchemaRows(*cmd, bakeOptionRows(), cli->sim.options);
  cmd->callback([cli] {
    try {
      runBake(*cli);
    } catch (const Interrupted&) {
      std::fprintf(stderr, "\nkinvis: interrupted; no bake written\n");
      std::exit(130);
    }
  });
}

}  // namespace kinvis::app
