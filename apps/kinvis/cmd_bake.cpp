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
#include "sim_options.hpp"
#include "surface_texture_options.hpp"

namespace kinvis::app {

namespace {

struct BakeCli {
  JobCli sim;
  std::string output;
  BakeSettings bake;
};

void runBake(BakeCli cli, bool lifetimeGiven) {
  JobOptions& options = cli.sim.options;
  if (lifetimeGiven) cli.bake.lifetime = options.simulation.options.lifetime;
  cli.bake.texture = options.render.texture;
  checkBakeSettings(cli.bake);          // bad options fail before any work
  BakeDirWriter out(cli.output);        // a bad -o fails before any work
  installInterruptHandler();
  RunControl control;
  control.cancelled = [] { return interruptRequested(); };
  const BakeSummary summary = bakeToDirectory(cli.bake, loadInput(options), options.simulation, out, control);
  log::info("bake written to " + cli.output + " (" + summary.kind + ")");
}

}  // namespace

void addBakeCommand(CLI::App& app) {
  auto cli = std::make_shared<BakeCli>();
  CLI::App* cmd = app.add_subcommand("bake", "precompute a looped particle sequence as textures (Sec. V) for kinvis play");
  addSimulationOptions(*cmd, cli->sim);
  cmd->add_option("-o,--output", cli->output, "bake directory to write")->required();
  cmd->add_option("--loop", cli->bake.loop, "loop length in frames (particle lifetimes are kept shorter)");
  cmd->add_option("--levels", cli->bake.levels, "surface: density levels, each half the particles of the one before");
  cmd->add_option("--atlas-size", cli->bake.atlasSize, "surface: texture atlas side, texels");
  cmd->add_option("--volume-size", cli->bake.volumeSize, "volume: longest side of the particle volume, voxels");
  cmd->add_option("--compression", cli->bake.compression, "volume: temporal compression 1, 2, 4 or 8");
  cmd->add_option("--steps-per-frame", cli->bake.stepsPerFrame, "simulation steps between frames")->check(CLI::Range(1, 100));
  cmd->add_option("--warmup", cli->bake.warmup, "steps simulated before the loop window")->check(CLI::Range(0, 100000));
  cmd->add_option("--radius", cli->bake.radius, "surface: particle disc radius, in mean particle spacings")->check(CLI::Range(0.01, 5.0));
  cmd->add_option("--voxel-radius", cli->bake.voxelRadius, "volume: particle ball radius, in particle-volume voxels")->check(CLI::Range(0.3, 8.0));
  cmd->add_option("--fps", cli->bake.fps, "playback frames per second stored in the bake")->check(CLI::Range(1.0, 240.0));
  addSurfaceTextureOptions(*cmd, cli->sim.options, /*withSize=*/false);  // the texture uses the bake's atlas
  cmd->add_option("--camera", cli->bake.camera,
                  "the view play starts with (as render --camera: front, left, anterior..., az=, el=, "
                  "dist=); the default particle count is chosen for it at 1024x768");
  cmd->callback([cli, cmd] {
    try {
      runBake(*cli, cmd->count("--lifetime") > 0);
    } catch (const Interrupted&) {
      std::fprintf(stderr, "\nkinvis: interrupted; no bake written\n");
      std::exit(130);
    }
  });
}

}  // namespace kinvis::app
