// kinvis study generate|analyze|serve: the user-study kit of Sec. VII (see docs/study.md).
#include "cmd_study.hpp"

#include "commands.hpp"

namespace kinvis::app {

void addStudyCommand(CLI::App& app) {
  CLI::App* study = app.add_subcommand(
      "study", "user-study kit: generate a depth study, serve its page, analyse its results");
  study->require_subcommand(1);
#ifdef KINVIS_HAVE_RENDER
  addStudyGenerateCommand(*study);
#endif
  addStudyAnalyzeCommand(*study);
  addStudyServeCommand(*study);
}

}  // namespace kinvis::app
