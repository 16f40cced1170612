// TOML presets (--preset FILE.toml): the input is applied to a fresh `simulate` and `render`
// command of the real program, as the command line would. CLI11's own parse errors are the
// program's exit code 2 too, so they are accepted like InputError.
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "fuzz_common.hpp"
#include "preset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = (kinvis::fuzz::quiet(), true);
  (void)once;
  const std::string path = kinvis::fuzz::writeInput("input.toml", data, size);
  CLI::App app{"kinvis"};
  kinvis::app::addCommands(app);
  for (const char* name : {"simulate", "info"}) {
    CLI::App* command = app.get_subcommand(name);
    kinvis::fuzz::expectInputErrorOnly([&] {
      try {
        kinvis::app::applyPreset(*command, path);
      } catch (const CLI::ParseError&) {
      }
    });
  }
  return 0;
}
