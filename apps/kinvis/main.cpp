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

// Two settings are read only when the program starts, so the commands that hold scans restart
// themselves once with them set (docs/volumes.md "Large buffers take huge pages"):
// - The OpenGL driver's copies of a scan's textures run to gigabytes, and it allocates them with
//   malloc: their pages can be huge pages only through glibc's malloc tunable. Set where the
//   kernel gives huge pages on request (THP "madvise"); kinvis's own large buffers are advised
//   directly (kinvis/core/large_memory.hpp).
// - OpenMP threads that wait for work sleep (OMP_WAIT_POLICY=passive) rather than spin. A
//   spinning thread holds a core that the driver's threads, the other team (render_sequence runs
//   the warm-up beside the ray caster's textures) and other programs on a shared machine need: on
//   this project's 2-core host a 512^3 scan's first frame took 15-18 s with spinning threads and
//   7-10 s without (docs/PERFORMANCE.md). OMP_WAIT_POLICY or GOMP_SPINCOUNT set by the user are
//   left as they are.
void restartWithStartupSettings(int argc, char** argv) {
  if (argc < 2) return;
  const std::string_view command = argv[1];
  bool holdsScans = false;
  for (std::string_view c : {"render", "bake", "play", "view", "simulate", "demo", "gallery", "bench"})
    holdsScans = holdsScans || command == c;
  if (!holdsScans) return;
  bool changed = false;
  const char* set = std::getenv("GLIBC_TUNABLES");
  std::string tunables = set ? set : "";
  if (tunables.find("glibc.malloc.hugetlb") == std::string::npos) {  // else the user's, or ours
    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string mode;
    std::getline(thp, mode);
    if (mode.find("[madvise]") != std::string::npos) {  // "always" needs nothing, "never" gives nothing
      tunables += tunables.empty() ? "glibc.malloc.hugetlb=1" : ":glibc.malloc.hugetlb=1";
      changed = setenv("GLIBC_TUNABLES", tunables.c_str(), 1) == 0 || changed;
    }
  }
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT"))
    changed = setenv("OMP_WAIT_POLICY", "passive", 1) == 0 || changed;
  if (changed) execv("/proc/self/exe", argv);  // returns only when it failed: then go on as we are
}

}  // namespace

int main(int argc, char** argv) {
  restartWithStartupSettings(argc, argv);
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
