#include "kinvis/api/play_job.hpp"

#include <cmath>
#include <cstdio>

#include "kinvis/bake/image_quality.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/render/egl_context.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/framebuffer.hpp"

namespace kinvis {

std::shared_ptr<const BakeData> loadBakeShared(const std::string& dir, bool withTracks) {
  return std::make_shared<const BakeData>(loadBake(dir, withTracks));
}

PlayOptions playOptions(const JobOptions& j, const BakeData& data) {
  PlayOptions o;
  o.width = j.render.width, o.height = j.render.height;
  o.frames = j.frames, o.startFrame = j.play.startFrame, o.fps = j.play.fps;
  o.camera = j.render.camera, o.orbit = j.render.orbit;
  o.play.density = j.play.density, o.play.tracks = j.play.tracks;
  if (optionGiven(j, "particle_color")) o.play.particleColor = j.render.style.color;
  o.play.style.shape = j.render.style.shape;
  o.play.style.colorModes = j.render.style.colorModes;
  o.play.style.sizePixels =
      j.render.style.sizePixels > 0 ? j.render.style.sizePixels : data.particleSize;
  o.scene = j.render.scene;
  o.scene.shape = o.play.style.shape;
  o.scene.volume.particleColor = o.play.particleColor;
  o.tf = j.render.tf ? *j.render.tf : defaultPlayTf(data);
  const LevelSetOptions& levels = j.levels;
  const bool iso = !levels.isovalues.empty() || levels.allLevelSets;
  if (!iso && levels.ptfFile.empty()) return o;
  if (!data.isVolume())
    throw ParameterError(iso ? "iso" : "ptf", "",
                         "applies to volume bakes; " + data.dir + " is a surface bake");
  if (levels.allLevelSets) {
    o.play.ptf = ParticleTransferFunction::everywhere(*data.volume);
  } else if (iso) {  // particles of a whole-volume bake lie on every level: a visible band
    const auto [lo, hi] = data.volume->valueRange();
    o.play.ptf =
        ParticleTransferFunction::narrow(levels.isovalues, 0.02 * (double(hi) - double(lo)));
  } else {
    o.play.ptf = makeParticleTf(*data.volume, {}, levels.ptfFile);
  }
  return o;
}

PlayResult playToFiles(std::shared_ptr<const BakeData> data, const PlayOptions& o,
                       const std::vector<VideoOutput>& outputs, const RunControl& control,
                       std::shared_ptr<const BakeData> reference) {
  if (o.width < 8 || o.width > 8192) throw ParameterError("width", "", "expected 8 to 8192 pixels");
  if (o.height < 8 || o.height > 8192) throw ParameterError("height", "", "expected 8 to 8192 pixels");
  if (outputs.empty()) throw ParameterError("output", "", "no output file given");
  if (reference && (reference->manifest.kind != data->manifest.kind || reference->frames != data->frames))
    throw InputError(reference->dir, "", "is not a bake of the same kind and loop length as " + data->dir);
  PlaySettings play = o.play;
  if (play.style.sizePixels <= 0) play.style.sizePixels = data->particleSize;
  const int frames = o.frames > 0 ? o.frames : (sinkKindOf(outputs[0].path) == SinkKind::Png ? 1 : 2 * data->frames);
  std::vector<std::unique_ptr<FrameSink>> sinks;
  for (const VideoOutput& out : outputs) {
    SinkOptions options;
    options.width = o.width, options.height = o.height, options.frames = frames;
    options.fps = o.fps > 0 ? o.fps : data->fps;
    options.gifFps = out.gifFps, options.gifWidth = out.gifWidth;
    sinks.push_back(makeFrameSink(out.path, options));
  }
  const TransferFunction tf = o.tf ? *o.tf : TransferFunction::preset("grey");

  EglContext context;
  Framebuffer target(o.width, o.height);
  BakePlayer player(data, tf);
  std::unique_ptr<BakePlayer> referencePlayer;
  if (reference) referencePlayer = std::make_unique<BakePlayer>(reference, tf);
  Image image, referenceImage;
  PlayResult result;
  result.frames = frames;
  result.renderer = context.renderer();
  double psnrSum = 0, ssimSum = 0, psnrWorst = INFINITY;
  // The bake's view convention, so `play` starts where `render` would.
  const Camera camera = startCamera(data->bounds, data->view, float(o.width) / float(o.height),
                                    o.camera.empty() ? data->camera : o.camera);
  for (int f = 0; f < frames; ++f) {
    control.check();
    Camera c = camera;
    c.azimuthDeg += o.orbit * float(f) / float(frames);
    const CameraView view = c.view(o.width, o.height);
    target.bind();
    Stopwatch draw;
    player.draw(view, o.scene, o.startFrame + f, play);
    target.read(image);  // read-back finishes the frame, so the time is the frame's real cost
    result.drawSeconds += draw.seconds();
    for (auto& sink : sinks) sink->write(image);
    if (referencePlayer) {  // quality of this bake's frames against the reference's
      target.bind();
      referencePlayer->draw(view, o.scene, o.startFrame + f, play);
      target.read(referenceImage);
      const double p = psnr(image.rgb.data(), referenceImage.rgb.data(), image.rgb.size());
      psnrSum += std::isfinite(p) ? p : 99.0;
      psnrWorst = std::min(psnrWorst, std::isfinite(p) ? p : 99.0);
      ssimSum += ssim(image.rgb.data(), referenceImage.rgb.data(), o.width, o.height, 3);
    }
    if (control.progress) control.progress(f + 1, frames);
  }
  for (auto& sink : sinks) sink->finish();
  result.gpuBytes = player.gpuBytes();
  if (referencePlayer) {
    result.psnrMean = psnrSum / frames;
    result.psnrWorst = psnrWorst;
    result.ssimMean = ssimSum / frames;
  }
  char line[200];
  std::snprintf(line, sizeof line, "played %d frames of %dx%d (%s, %s) at %.1f frames/s", frames, o.width, o.height,
                data->manifest.kind.c_str(), play.tracks ? "tracks" : "textures",
                result.drawSeconds > 0 ? frames / result.drawSeconds : 0.0);
  log::info(line);
  return result;
}

}  // namespace kinvis
