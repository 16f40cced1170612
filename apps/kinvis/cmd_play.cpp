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
  const JobOptions& given = cli.options;
  (void)sinkKindOf(cli.output);
  const std::string& metrics = given.play.metrics;
  if (!metrics.empty()) AtomicFile probe(metrics);  // a bad path fails before any work

  const std::shared_ptr<const BakeData> data = loadBakeShared(cli.dir, given.play.tracks);
  std::shared_ptr<const BakeData> reference;
  if (!given.play.reference.empty())
    reference = loadBakeShared(given.play.reference, given.play.tracks);
  const PlayOptions options = playOptions(given, *data);
  const int frames = options.frames > 0
                         ? options.frames
                         : (sinkKindOf(cli.output) == SinkKind::Png ? 1 : 2 * data->frames);
  ProgressBar progress(frames);
  const RunControl control = commandLineControl(progress);
  const PlayResult r = playToFiles(data, options, {VideoOutput{cli.output}}, control, reference);
  progress.finish();
  const double fps = r.drawSeconds > 0 ? r.frames / r.drawSeconds : 0;
  if (!metrics.empty()) {
    nlohmann::json j = {{"frames", r.frames},
                        {"width", options.width},
                        {"height", options.height},
                        {"mode", options.play.tracks ? "tracks" : "texture"},
                        {"kind", data->manifest.kind},
                        {"frames_per_second", fps},
                        {"ms_per_frame", r.drawSeconds * 1000 / r.frames},
                        {"gpu_bytes", r.gpuBytes},
                        {"renderer", r.renderer},
                        {"density", options.play.density}};
    if (reference) {
      j["reference"] = given.play.reference;
      j["psnr_db_mean"] = r.psnrMean;
      j["psnr_db_worst"] = r.psnrWorst;
      j["ssim_mean"] = r.ssimMean;
    }
    writeFileAtomic(metrics, j.dump(2) + "\n");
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
