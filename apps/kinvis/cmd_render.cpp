// kinvis render INPUT -o OUT [options]: batch mode to .mp4, .gif, .png or frames/%04d.png.
#include "commands.hpp"
#include "render_job.hpp"

namespace kinvis::app {

void addRenderCommand(CLI::App& app) {
  struct State {
    JobCli job;
    std::string output;
  };
  auto state = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "render", "simulate and render to a video or images without a window (batch mode)");
  addSimulationOptions(*cmd, state->job);
  addRenderOptions(*cmd, state->job.options);
  cmd->add_option("-o,--output", state->output,
                  "output: FILE.mp4, FILE.gif, FILE.png (one frame) or a pattern like frames/%04d.png")
      ->required();
  cmd->callback([state] { runRenderJob(state->job.options, {RenderOutput{state->output}}); });
}

}  // namespace kinvis::app
