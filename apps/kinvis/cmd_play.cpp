// kinvis play DIR [-o OUT]: playback of a bake with no simulation (Sec. V). With -o the frames go
// to a video or images; without, a window opens (play_window.cpp).
#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "kinvis/bake/image_quality.hpp"
#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/egl_context.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/framebuffer.hpp"
#include "play_options.hpp"
#include "render_job.hpp"

namespace kinvis::app {

namespace {

void playToFile(const PlayCli& cli) {
  PlayOptions options;
  parseSize(cli.size, options.width, options.height);
  preparePlay(cli, options.play, options.scene);
  if (cli.particleSize <= 0) options.play.style.sizePixels = 0;  // the bake's choice
  options.frames = cli.frames;
  options.startFrame = cli.startFrame;
  options.fps = cli.fps;
  options.camera = cli.camera;
  options.orbit = cli.orbit;
  (void)sinkKindOf(cli.output);
  if (!cli.metrics.empty()) AtomicFile probe(cli.metrics);  // a bad path fails before any work

  const std::shared_ptr<const BakeData> data = loadBakeShared(cli.dir, cli.tracks);
  std::shared_ptr<const BakeData> reference;
  if (!cli.reference.empty()) reference = loadBakeShared(cli.reference, cli.tracks);
  applyPlayPtf(cli, *data, options.play);
  options.tf = playingTf(cli.tf, *data);
  const int frames = cli.frames > 0 ? cli.frames : (sinkKindOf(cli.output) == SinkKind::Png ? 1 : 2 * data->frames);
  ProgressBar progress(frames);
  const RunControl control = commandLineControl(progress);
  const PlayResult r = playToFiles(data, options, {VideoOutput{cli.output}}, control, reference);
  progress.finish();
  const double fps = r.drawSeconds > 0 ? r.frames / r.drawSeconds : 0;
  if (!cli.metrics.empty()) {
    nlohmann::json j = {{"frames", r.frames}, {"width", options.width}, {"height", options.height},
                        {"mode", cli.tracks ? "tracks" : "texture"}, {"kind", data->manifest.kind},
                        {"frames_per_second", fps}, {"ms_per_frame", r.drawSeconds * 1000 / r.frames},
                        {"gpu_bytes", r.gpuBytes}, {"renderer", r.renderer},
                        {"density", options.play.density}};
    if (reference) {
      j["reference"] = cli.reference;
      j["psnr_db_mean"] = r.psnrMean;
      j["psnr_db_worst"] = r.psnrWorst;
      j["ssim_mean"] = r.ssimMean;
    }
    writeFileAtomic(cli.metrics, j.dump(2) + "\n");
  }
}

}  // namespace

void addPlayCommand(CLI::App& app) {
  auto cli = std::make_shared<PlayCli>();
  CLI::App* cmd = app.add_subcommand("play", "play a bake (kinvis bake) in a window, or to a video with -o");
  addPlayOptions(*cmd, *cli);
  cmd->callback([cli] {
    try {
      if (cli->output.empty()) {
        runPlayWindow(*cli);
      } else {
        playToFile(*cli);
      }
    } catch (const Interrupted&) {
      std::fprintf(stderr, "\nkinvis: interrupted; no output written\n");
      std::exit(130);
    }
  });
}

}  // namespace kinvis::app
