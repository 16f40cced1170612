// kinvis view INPUT [options]: the interactive window (docs/viewer.md). With --frames N it runs
// unattended (tests, CI under Xvfb): --script for timed actions, --screenshot and --metrics at the
// end.
#include "commands.hpp"
#include "viewer/viewer.hpp"

namespace kinvis::app {

void addViewOptions(CLI::App& cmd, ViewCli& cli) {
  addSimulationOptions(cmd, cli.job);
  addRenderOptions(cmd, cli.job.options);
  // In the viewer --frames means "stop after N frames" (unattended runs), never from a preset.
  if (CLI::Option* frames = cmd.get_option_no_throw("--frames"))
    frames->description("stop after N frames (unattended; default: run until the window closes)")
        ->configurable(false);
  if (CLI::Option* metrics = cmd.get_option_no_throw("--metrics"))
    metrics->description("write the metrics JSON of the final state when the window closes")
        ->configurable(false);
  if (CLI::Option* budget = cmd.get_option_no_throw("--view-budget"))
    budget->description(
        "zoom-aware budget (Sec. VIII): particles outside the view move into it: on|off (default "
        "on)");
  const std::string group = "Viewer";
  cmd.add_option("--screenshot", cli.screenshot, "write a PNG of the window after the last frame")
      ->configurable(false)
      ->group(group);
  cmd.add_option("--script", cli.script,
                 "timed actions, one 'FRAME ACTION ARGS' per line (docs/viewer.md)")
      ->configurable(false)
      ->group(group);
  cmd.add_option("--record", cli.record,
                 "record the view (without the panel) to this MP4 from the first frame")
      ->configurable(false)
      ->group(group);
  cmd.add_flag("--hide-panel", cli.hidePanel, "start with the panel hidden (key h shows it)")
      ->configurable(false)
      ->group(group);
  cmd.add_flag(
         "--lock-step", cli.lockStep,
         "exactly --steps-per-frame steps per frame (deterministic runs); default: free running")
      ->configurable(false)
      ->group(group);
}

void addViewCommand(CLI::App& app) {
  auto cli = std::make_shared<ViewCli>();
  CLI::App* cmd =
      app.add_subcommand("view", "interactive window: orbit, tune every rule live, record");
  addViewOptions(*cmd, *cli);
  cmd->callback([cli, cmd] { runViewer(*cli, *cmd); });
}

}  // namespace kinvis::app
