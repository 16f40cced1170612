// kinvis: kinetic visualization of static 3-D shape. See README.md and docs/ for the commands.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <string_view>

#include "commands.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"

namespace {

// The OpenGL driver's copies of a scan's textures run to gigabytes, and it allocates them with
// malloc: their pages can be huge pages only through glibc's malloc tunable, which is read when
// the program starts. Where the kernel gives huge pages on request (THP "madvise"), the commands
// that hold a scan restart themselves once with it set; their own large buffers are advised
// directly (kinvis/core/large_memory.hpp). A 512^3 scan's first frame: docs/PERFORMANCE.md.
void restartWithHugePageMalloc(int argc, char** argv) {
  if (argc < 2) return;
  const std::string_view command = argv[1];
  bool holdsScans = false;
  for (std::string_view c : {"render", "bake", "play", "view", "simulate", "demo", "gallery", "bench"})
    holdsScans = holdsScans || command == c;
  if (!holdsScans) return;
  const char* set = std::getenv("GLIBC_TUNABLES");
  std::string tunables = set ? set : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // the user's, or ours
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(thp, mode);
  if (mode.find("[madvise]") == std::string::npos) return;  // "always" needs nothing, "never" gives nothing
  tunables += tunables.empty() ? "glibc.malloc.hugetlb=1" : ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only when it failed: then go on as we are
}

}  // namespace

int main(int argc, char** argv) {
  restartWithHugePageMalloc(argc, argv);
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
