// kinvis bench: particle-steps per second of the surface simulation with all rules on, for several
// budgets and meshes (medians over repeats), as JSON. The numbers go to docs/PERFORMANCE.md.
#include <algorithm>
#include <cstdio>

#include "commands.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/parallel.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/io/load_mesh.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "metrics_json.hpp"

namespace kinvis::app {

namespace {

struct BenchCli {
  std::vector<std::string> meshes{"builtin:sphere", "builtin:sphere?n=224"};
  std::vector<size_t> sizes{10000, 100000, 1000000};
  int steps = 20, repeats = 3, warmup = 5, threads = 0;
  std::string out;
};

void runBench(const BenchCli& cli) {
  setThreadCount(cli.threads);
  nlohmann::json runs = nlohmann::json::array();
  for (const std::string& spec : cli.meshes) {
    TriMesh mesh = loadMesh(spec);
    const int32_t faces = mesh.faceCount();
    Stopwatch setup;
    auto domain = std::make_shared<SurfaceDomain>(std::move(mesh));
    const double precompute = setup.seconds();
    for (size_t n : cli.sizes) {
      Simulation sim(domain, SimulationOptions{.particles = n});
      for (int s = 0; s < cli.warmup; ++s) sim.step();
      std::vector<double> rates;
      for (int r = 0; r < cli.repeats; ++r) {
        Stopwatch watch;
        for (int s = 0; s < cli.steps; ++s) sim.step();
        rates.push_back(double(n) * cli.steps / watch.seconds());
      }
      std::sort(rates.begin(), rates.end());
      const double median = rates[rates.size() / 2];
      nlohmann::json run = {{"mesh", spec},
                            {"triangles", faces},
                            {"particles", n},
                            {"threads", threadCount()},
                            {"precompute_seconds", precompute},
                            {"particle_steps_per_second", median},
                            {"steps_per_second", median / double(n)},
                            {"ns_per_particle_step", 1e9 / median},
                            {"state_bytes_per_particle", ParticleSet::bytesPerParticle()}};
      log::info(run.dump());
      runs.push_back(run);
    }
  }
  const nlohmann::json j = {{"benchmark", "surface_simulation_all_rules"}, {"runs", runs}};
  if (cli.out.empty())
    std::printf("%s\n", j.dump(2).c_str());
  else
    writeFileAtomic(cli.out, j.dump(2) + "\n");
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto cli = std::make_shared<BenchCli>();
  CLI::App* cmd = app.add_subcommand("bench", "measure simulation speed (particle-steps/s, JSON)");
  cmd->add_option("--mesh", cli->meshes, "meshes to run on (repeatable)");
  cmd->add_option("--sizes", cli->sizes, "particle budgets (repeatable)")->delimiter(',');
  cmd->add_option("--steps", cli->steps, "timed steps per repeat")->check(CLI::PositiveNumber);
  cmd->add_option("--repeats", cli->repeats, "repeats; the median is reported")->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", cli->warmup, "untimed steps first")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", cli->threads, "worker threads (0 = all cores)");
  cmd->add_option("--out", cli->out, "write the JSON here (default: stdout)");
  cmd->callback([cli] { runBench(*cli); });
}

}  // namespace kinvis::app
