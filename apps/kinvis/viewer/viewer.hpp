#pragma once
// `kinvis view`: the interactive window (issue 5). The same passes as batch mode (SceneRenderer)
// draw the latest complete state of a simulation that runs on its own thread; a Dear ImGui panel
// switches and tunes every rule live; the view drives the zoom-aware budget (Sec. VIII).
#include <CLI/CLI.hpp>
#include <string>

#include "render_job.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

/// Values of the `view` options as parsed.
struct ViewCli {
  JobCli job;              ///< the job options: as `render`, but the budget follows the view
  std::string screenshot;  ///< PNG of the window after the last frame
  std::string script;      ///< timed actions (viewer_script.hpp)
  std::string record;      ///< MP4 recorded from the first frame
  bool hidePanel = false;  ///< start with the panel hidden
  bool lockStep = false;   ///< exactly --steps-per-frame steps per frame (deterministic)
};

/// Adds every `view` option (shared simulation options, render options, viewer options).
void addViewOptions(CLI::App& command, ViewCli& cli);

/// Opens the window and runs until it is closed (or --frames frames were shown). `command` is
/// the parsed `view` command (presets saved from the viewer carry its other options along).
/// Throws InputError("display", ...) without a display.
void runViewer(const ViewCli& cli, CLI::App& command);

}  // namespace kinvis::app
