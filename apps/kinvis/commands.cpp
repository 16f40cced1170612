#include "commands.hpp"

namespace kinvis::app {

void addCommands(CLI::App& app) {
  addSimulateCommand(app);
  addCurvatureCommand(app);
  addInfoCommand(app);
  addBenchCommand(app);
  addStudyCommand(app);
#ifdef KINVIS_HAVE_RENDER
  addRenderCommand(app);
  addDemoCommand(app);
  addViewCommand(app);
  addBakeCommand(app);
  addPlayCommand(app);
  addGalleryCommand(app);
#endif
}

}  // namespace kinvis::app
