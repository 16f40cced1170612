// kinvis: kinetic visualization of static 3-D shape. See README.md and docs/ for the commands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kinvis: particles that flow over a static 3-D shape so their motion shows it"};
  app.require_subcommand(1);
  kinvis::app::addCommands(app);
  kinvis::log::setSpelling(kinvis::commandLineSpelling);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "kinvis: %s\n", e.what());
    return 2;
  } catch (const kinvis::InputError& e) {
    std::fprintf(stderr, "kinvis: %s\n", kinvis::commandLineMessage(e).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinvis: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
