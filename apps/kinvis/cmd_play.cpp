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
  int width = 0, height = 0;
  parseSize(cli.size, width, height);
  PlaySettings play;
  SceneSettings settings;
  preparePlay(cli, play, settings);
  const SinkKind kind = sinkKindOf(cli.output);
  if (!cli.metrics.empty()) AtomicFile probe(cli.metrics);  // a bad path fails before any work

  const BakeData data = loadBake(cli.dir, cli.tracks);
  std::optional<BakeData> reference;
  if (!cli.reference.empty()) reference = loadBake(cli.reference, cli.tracks);
  if (reference && (reference->manifest.kind != data.manifest.kind || reference->frames != data.frames)) {
    throw InputError(cli.reference, "", "is not a bake of the same kind and loop length as " + cli.dir);
  }
  applyPlayPtf(cli, data, play);
  if (cli.particleSize <= 0) play.style.sizePixels = data.particleSize;
  const TransferFunction tf = renderingTf(cli.tf, data.manifest.info.value("input", ""));
  const int frames = cli.frames > 0 ? cli.frames : (kind == SinkKind::Png ? 1 : 2 * data.frames);
  SinkOptions options;
  options.width = width;
  options.height = height;
  options.frames = frames;
  options.fps = cli.fps > 0 ? cli.fps : data.fps;
  installInterruptHandler();
  auto sink = makeFrameSink(cli.output, options);

  EglContext context;
  Framebuffer target(width, height);
  BakePlayer player(data, tf);
  std::unique_ptr<BakePlayer> referencePlayer;
  if (reference) referencePlayer = std::make_unique<BakePlayer>(*reference, tf);
  Image referenceImage;
  double psnrSum = 0, ssimSum = 0, psnrWorst = INFINITY;
  const float aspect = float(width) / float(height);
  // The bake's view convention, so `play` starts where `render` would.
  const Camera camera = kinvis::startCamera(data.bounds, data.view, aspect,
                                            cli.camera.empty() ? data.camera : cli.camera);
  Image image;
  ProgressBar progress(frames);
  Stopwatch clock;
  double drawSeconds = 0;
  for (int f = 0; f < frames; ++f) {
    checkInterrupted();
    Camera c = camera;
    c.azimuthDeg += cli.orbit * float(f) / float(frames);
    const CameraView view = c.view(width, height);
    target.bind();
    Stopwatch draw;
    player.draw(view, settings, cli.startFrame + f, play);
    target.read(image);  // read-back finishes the frame, so the time is the frame's real cost
    drawSeconds += draw.seconds();
    sink->write(image);
    if (referencePlayer) {  // quality of this bake's frames against the reference's
      target.bind();
      referencePlayer->draw(view, settings, cli.startFrame + f, play);
      target.read(referenceImage);
      const double p = psnr(image.rgb.data(), referenceImage.rgb.data(), image.rgb.size());
      psnrSum += std::isfinite(p) ? p : 99.0;
      psnrWorst = std::min(psnrWorst, std::isfinite(p) ? p : 99.0);
      ssimSum += ssim(image.rgb.data(), referenceImage.rgb.data(), width, height, 3);
    }
    progress.update(f + 1);
  }
  progress.finish();
  sink->finish();
  const double fps = drawSeconds > 0 ? frames / drawSeconds : 0;
  if (!cli.metrics.empty()) {
    nlohmann::json j = {{"frames", frames}, {"width", width}, {"height", height},
                        {"mode", cli.tracks ? "tracks" : "texture"}, {"kind", data.manifest.kind},
                        {"frames_per_second", fps}, {"ms_per_frame", drawSeconds * 1000 / frames},
                        {"gpu_bytes", player.gpuBytes()}, {"renderer", context.renderer()},
                        {"density", play.density}};
    if (referencePlayer) {
      j["reference"] = cli.reference;
      j["psnr_db_mean"] = psnrSum / frames;
      j["psnr_db_worst"] = psnrWorst;
      j["ssim_mean"] = ssimSum / frames;
    }
    writeFileAtomic(cli.metrics, j.dump(2) + "\n");
  }
  char line[200];
  std::snprintf(line, sizeof line, "played %d frames of %dx%d (%s, %s) at %.1f frames/s -> %s", frames, width,
                height, data.manifest.kind.c_str(), cli.tracks ? "tracks" : "textures", fps, cli.output.c_str());
  log::info(line);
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
