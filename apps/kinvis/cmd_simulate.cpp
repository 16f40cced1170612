// kinvis simulate INPUT [options] --metrics FILE.json [--tracks FILE.csv --track-every K]
#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/timer.hpp"
#include "metrics_json.hpp"
#include "sim_options.hpp"
#ifdef KINVIS_HAVE_RENDER
#include "kinvis/api/start_view.hpp"
#endif

namespace kinvis::app {

namespace {

struct SimulateCli {
  JobCli sim;
  uint64_t steps = 1000;
  std::string metrics, tracks;
  uint64_t trackEvery = 1;
};

// Tracks CSV (DESIGN.md): frame,id,x,y,z,dx,dy,dz for every particle every K steps.
class TrackWriter {
 public:
  explicit TrackWriter(const std::string& path) : file_(path), out_(file_.tempPath()) {
    if (!out_) throw InputError(path, "", "cannot open for writing");
    out_ << "frame,id,x,y,z,dx,dy,dz\n";
  }
  void record(uint64_t frame, const ParticleSet& p) {
    char line[256];
    for (size_t i = 0; i < p.size(); ++i) {
      const int len = std::snprintf(line, sizeof line, "%llu,%u,%.7g,%.7g,%.7g,%.6f,%.6f,%.6f\n",
                                    (unsigned long long)frame, p.id[i], p.px[i], p.py[i], p.pz[i],
                                    p.dx[i], p.dy[i], p.dz[i]);
      out_.write(line, len);
    }
  }
  void finish() {
    out_.close();
    if (!out_) throw InputError(file_.path(), "", "write failed (disk full?)");
    file_.commit();
  }

 private:
  AtomicFile file_;
  std::ofstream out_;
};

void runSimulate(const SimulateCli& cli) {
  // Check output paths before any work, so a typo fails at once.
  std::unique_ptr<AtomicFile> metricsCheck;
  if (!cli.metrics.empty()) metricsCheck = std::make_unique<AtomicFile>(cli.metrics);
  std::unique_ptr<TrackWriter> tracks;
  if (!cli.tracks.empty()) tracks = std::make_unique<TrackWriter>(cli.tracks);

  const LoadedInput input = loadInput(cli.sim.options);
  SimulationSetup setup = cli.sim.options.simulation;
#ifdef KINVIS_HAVE_RENDER
  setup.down = -startCamera(input, "", 1.0f).up;  // down of the view `render` would start with
#endif
  auto sim = makeSimulation(setup, input.domain);
  if (tracks) tracks->record(0, sim->particles());
  double seconds = 0;
  for (uint64_t s = 1; s <= cli.steps; ++s) {
    Stopwatch watch;
    sim->step();
    seconds += watch.seconds();
    if (tracks && s % cli.trackEvery == 0) tracks->record(s, sim->particles());
  }
  const SimulationMetrics m = measure(*sim);
  const nlohmann::json j = metricsJson(m, *sim, seconds);
  if (tracks) tracks->finish();
  if (!cli.metrics.empty()) {
    metricsCheck.reset();
    writeFileAtomic(cli.metrics, j.dump(2) + "\n");
  } else {
    std::printf("%s\n", j.dump(2).c_str());
  }
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto cli = std::make_shared<SimulateCli>();
  CLI::App* cmd = app.add_subcommand("simulate", "run the particle system and report metrics (JSON)");
  addSimulationOptions(*cmd, cli->sim);
  cmd->add_option("--steps", cli->steps, "steps to run")->check(CLI::NonNegativeNumber);
  cmd->add_option("--metrics", cli->metrics, "write the metrics JSON here (default: stdout)");
  cmd->add_option("--tracks", cli->tracks, "write particle tracks CSV here");
  cmd->add_option("--track-every", cli->trackEvery, "record tracks every K steps")->check(CLI::PositiveNumber);
  cmd->callback([cli] { runSimulate(*cli); });
}

}  // namespace kinvis::app
