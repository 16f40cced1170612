#include "play_options.hpp"

#include "schema_options.hpp"

namespace kinvis::app {

void addPlayOptions(CLI::App& cmd, PlayCli& cli) {
  cmd.add_option("DIR", cli.dir, "bake directory written by kinvis bake")->required();
  cmd.add_option("-o,--output", cli.output, "FILE.mp4, FILE.gif, FILE.png or frames/%04d.png (default: a window)");
  addSchemaRows(cmd, playOptionRows(), cli.options);
  cmd.add_option("--screenshot", cli.screenshot, "window: save the last frame as PNG");
}

}  // namespace kinvis::app
