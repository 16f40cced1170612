#pragma once
// Each command of the kinvis program adds itself to the CLI11 app; the list is in commands.cpp.
#include <CLI/CLI.hpp>

namespace kinvis::app {

/// Adds every command as a subcommand of app.
void addCommands(CLI::App& app);

// One function per command, each defined in its own cmd_NAME.cpp.
void addSimulateCommand(CLI::App& app);
void addCurvatureCommand(CLI::App& app);
void addInfoCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addViewCommand(CLI::App& app);
void addGalleryCommand(CLI::App& app);
void addStudyCommand(CLI::App& app);
void addBakeCommand(CLI::App& app);
void addPlayCommand(CLI::App& app);

}  // namespace kinvis::app
