#pragma once
// Options of `kinvis play` shared by its file output (cmd_play.cpp) and its window
// (play_window.cpp): the schema's play rows (playOptionRows, kinvis/api/option_schema.hpp) and
// the command's own DIR, -o and --screenshot.
#include <CLI/CLI.hpp>
#include <string>

#include "kinvis/api/play_job.hpp"

namespace kinvis::app {

/// Values of the play options as parsed.
struct PlayCli {
  std::string dir;         ///< the bake directory
  std::string output;      ///< "" = open a window
  std::string screenshot;  ///< window: PNG of the last frame
  JobOptions options;      ///< the play rows as set (playOptions makes them settings)
};

/// Adds the options (and the positional DIR) to the command.
void addPlayOptions(CLI::App& command, PlayCli& cli);
/// Opens the playback window (rotate, zoom, density slider, particle TF) until it is closed.
void runPlayWindow(const PlayCli& cli);

}  // namespace kinvis::app
