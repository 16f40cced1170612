// kinvis demo [-o FILE] [--gif]: the embedded default, the paper's distorted sphere (Sec. VI) with
// all rules and a slow orbit, to MP4 (and a small GIF for READMEs and slides).
#include <filesystem>

#include "commands.hpp"
#include "render_job.hpp"

namespace kinvis::app {

void addDemoCommand(CLI::App& app) {
  struct State {
    JobOptions job;
    std::string output = "kinvis-demo.mp4";
    bool gif = false;
    bool volume = false;
    size_t particles = 8000;
    uint64_t seed = 1;
    int gifWidth = 320;
    double gifFps = 10;
  };
  auto state = std::make_shared<State>();
  setOptions(state->job, {{"frames", "300"},
                          {"orbit", "90"},
                          {"warmup", "100"},
                          {"camera", "dist=0.72"},  // the sphere fills the frame (the fit allows any rotation)
                          {"color", "direction"},   // Sec. IV-E: toward the viewer warm, receding cool
                          {"particle_size", "5"}});
  CLI::App* cmd = app.add_subcommand(
      "demo", "render the builtin distorted sphere (or with --volume, an orbital field) with all rules to kinvis-demo.mp4");
  cmd->add_option("-o,--output", state->output, "output video (default kinvis-demo.mp4)");
  cmd->add_flag("--gif", state->gif, "also write a small GIF beside it (same name, .gif)");
  cmd->add_flag("--volume", state->volume,
                "builtin:orbital instead: particles on two nested level sets over direct volume rendering");
  cmd->add_option("--gif-width", state->gifWidth, "GIF width in pixels (default 320)")
      ->check(CLI::Range(16, 4096));
  cmd->add_option("--gif-fps", state->gifFps, "GIF frame rate (default 10)")->check(CLI::Range(1.0, 60.0));
  cmd->add_option("--particles", state->particles, "particle budget (default 8000)")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", state->seed, "random seed");
  addRenderOptions(*cmd, state->job);
  cmd->callback([state, cmd] {
    JobOptions& job = state->job;
    job.input = "builtin:sphere";
    if (state->volume) {
      // Fig. 9: two PTF peaks give particles on two nested level sets, over the DVR context.
      job.input = "builtin:orbital";
      setOption(job, "iso", "0.2,0.45");
      // Ray casting costs per pixel: a smaller default frame keeps the demo near a minute.
      if (cmd->count("--size") == 0) setOption(job, "size", "800x600");
      if (cmd->count("--frames") == 0) setOption(job, "frames", "240");
      if (cmd->count("--camera") == 0) setOption(job, "camera", "dist=0.8");
    }
    job.simulation.options.particles = state->particles;
    job.simulation.options.seed = state->seed;
    std::vector<RenderOutput> outputs{RenderOutput{state->output}};
    if (state->gif) {
      std::filesystem::path gif(state->output);
      gif.replace_extension(".gif");
      outputs.push_back(RenderOutput{gif.string(), state->gifFps, state->gifWidth});
    }
    runRenderJob(job, outputs);
  });
}

}  // namespace kinvis::app
