#include "kinvis/api/render_sequence.hpp"

#include <cstdio>

#include "kinvis/api/start_view.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/surface_texture_gl.hpp"
#include "kinvis/render/view_budget.hpp"
#include "kinvis/volume/level_set_tf.hpp"

namespace kinvis {

void RunControl::check() const {
  if (cancelled && cancelled()) throw Interrupted();
}

void checkRenderSettings(const RenderSettings& s) {
  if (s.width < 8 || s.width > 8192) throw ParameterError("width", "", "expected 8 to 8192 pixels, got " + std::to_string(s.width));
  if (s.height < 8 || s.height > 8192) throw ParameterError("height", "", "expected 8 to 8192 pixels, got " + std::to_string(s.height));
  if (s.warmup < 0) throw ParameterError("warmup", "", "expected 0 or more steps");
  if (s.stepsPerFrame < 1) throw ParameterError("steps_per_frame", "", "expected at least 1 step");
  if (!(s.style.sizePixels >= 0 && s.style.sizePixels <= 200))
    throw ParameterError("particle_size", "", "expected 0 (from the view) to 200 pixels");
  if (!(s.style.colorBlend > 0 && s.style.colorBlend <= 1))
    throw ParameterError("color_smoothing", "", "expected a weight in (0, 1]");
  (void)parseSurfaceTexture(s.texture, s.texture.spec, 1.0f);
}

TransferFunction presetTfFor(const std::string& inputName) {
  if (inputName.rfind("builtin:orbital", 0) == 0) return TransferFunction::preset("orbital");
  if (inputName.rfind("builtin:jet", 0) == 0) return TransferFunction::preset("hot");
  return TransferFunction::preset("grey");
}

TransferFunction defaultRenderingTf(const LoadedInput& input, bool announce) {
  const auto* volume = dynamic_cast<const VolumeDomain*>(input.domain.get());
  if (volume && input.volume && input.levelSetsChosen) {
    if (announce)
      log::info("volume rendering: translucent shells at the particles' level sets (" + log::spelled("tf") +
                " to change)");
    return levelSetTf(volume->fields(), volume->ptf(), valueRangeOf(*input.volume, &volume->fields()),
                      borderMedian(*input.volume));
  }
  return presetTfFor(input.name);
}

SequenceResult renderSequence(const RenderSettings& rs, const LoadedInput& input, SimulationSetup setup,
                              int frames, const std::function<void(const Image&)>& onFrame,
                              const RunControl& control, bool drawParticles) {
  checkRenderSettings(rs);
  const int width = rs.width, height = rs.height;
  ParticleStyle style = rs.style;
  SceneSettings settings = rs.scene;
  settings.shape = style.shape;
  const auto& domain = input.domain;
  const auto* surface = dynamic_cast<const SurfaceDomain*>(domain.get());
  checkSurfaceTexture(rs.texture, surface != nullptr);
  checkColorModes(style.colorModes, surface != nullptr, "color");
  const Box3 box = domain->bounds();
  const Camera camera = startCamera(input, rs.camera, float(width) / float(height));
  setup.down = -camera.up;  // the orbit turns about up, so down stays down the screen
  const std::string chosen =
      applyParticleDefaults(setup.options.particles, style.sizePixels, *domain, camera.view(width, height));
  SequenceResult result;
  result.simulation = makeSimulation(setup, domain);
  if (!chosen.empty()) log::info(chosen);
  Simulation* sim = result.simulation.get();
  SceneContent content;
  content.mesh = surface ? &surface->mesh() : nullptr;
  content.volume = input.volume.get();
  const auto* volumeDomain = dynamic_cast<const VolumeDomain*>(domain.get());
  content.fields = volumeDomain ? &volumeDomain->fields() : nullptr;
  if (content.volume) content.tf = rs.tf ? *rs.tf : defaultRenderingTf(input);
  std::unique_ptr<SurfaceTextureCache> textures;  // Sec. VIII: the atlas mesh carries the texture
  if (surface && rs.texture.spec != "none") {
    textures = std::make_unique<SurfaceTextureCache>(std::static_pointer_cast<const SurfaceDomain>(domain), rs.texture);
    content.atlasMesh = &textures->atlasMesh();
  }

  // The volume's pass is made below, beside the warm-up steps: its textures take seconds on a
  // large scan (the driver clears its copies on one core), and the steps need no renderer.
  SceneContent withoutVolume = content;
  withoutVolume.volume = nullptr, withoutVolume.fields = nullptr;
  OffscreenRenderer renderer(width, height, withoutVolume);
  log::debug("rendering with " + renderer.rendererName());
  std::unique_ptr<SurfaceTextureGl> textureGl;
  SurfaceOrientedTexture oriented;
  if (textures) {
    textureGl = std::make_unique<SurfaceTextureGl>(textures->image(rs.texture.spec), textures->size());
    oriented = {textureGl->id(), rs.texture.strength};
    settings.surfaceTexture = &oriented;
  }
  Appearance appearance(style);
  std::vector<ParticleInstance> instances;
  const bool wantDensity = style.shape == ParticleShape::Density;
  auto lookAt = [&](const CameraView& view) {
    if (!drawParticles) return;
    sim->refreshFrames();
    ViewInfo info{view.eye, view.lightDirWorld, view.worldPerPixel};
    info.hiddenSide = renderer.scene().hiddenSideSign(view);
    appearance.update(sim->particles(), sim->frames(), info, instances,
                      wantDensity ? sim->neighbors().density.data() : nullptr);
  };

  // Warm up so the first frame already shows the flow; strokes also collect their tails.
  const int tailSteps = style.shape == ParticleShape::Stroke ? int(2 * style.strokeFrames) : 0;
  const CameraView firstView = camera.view(width, height);
  const bool viewBudget = rs.viewBudget && drawParticles;
  Image image;
  auto budget = [&](const CameraView& view) {  // after a render: its depth says what is hidden
    const ViewRegion region = budgetRegion(view, box.diagonal(), readDepth(width, height));
    setViewBudget(*sim, &region);
  };
  // The budget reads the depth alone: the volume is not ray cast for it.
  if (viewBudget) renderer.renderDepth(firstView, settings, {}, box.diagonal()), budget(firstView);
  auto step = [&] {
    if (!drawParticles) return;
    Stopwatch watch;
    sim->step();
    result.stepSeconds += watch.seconds();
  };
  const auto warmUp = [&] {
    for (int s = 0; s < rs.warmup && drawParticles; ++s) {
      control.check();
      step();
      if (s >= rs.warmup - tailSteps) lookAt(firstView);
    }
  };
  if (content.volume) {
    // The volume's pass on a second thread with the OpenGL context, the steps here (the run
    // control's callbacks stay on the caller's thread). The particles do not depend on the
    // order: the view budget above read the depth alone, which the volume does not write.
    renderer.runBeside([&](SceneRenderer& scene) { scene.setVolume(content); }, warmUp);
  } else {
    warmUp();
  }

  Stopwatch clock;
  for (int f = 0; f < frames; ++f) {
    control.check();
    if (f > 0)
      for (int s = 0; s < rs.stepsPerFrame; ++s) step();
    Camera c = camera;
    c.azimuthDeg += rs.orbit * float(f) / float(frames);
    const CameraView view = c.view(width, height);
    lookAt(view);
    renderer.render(view, settings, instances, box.diagonal(), image);
    if (viewBudget) budget(view);
    if (f == frames - 1 && drawParticles) {  // the depth of this frame is still bound
      result.inViewFraction =
          fractionInView(sim->particles(),
                         ViewRegion(view, 0.0f, readDepth(width, height), 0.01f * box.diagonal()));
      const Vec3f screenUp(view.viewFromWorld(1, 0), view.viewFromWorld(1, 1),
                           view.viewFromWorld(1, 2));
      result.screenDownFlow = meanDirectionAlong(sim->particles(), -screenUp);
    }
    onFrame(image);
    if (control.progress) control.progress(f + 1, frames);
  }
  char line[160];
  std::snprintf(line, sizeof line, "%d frames of %dx%d with %zu particles in %.1f s", frames,
                width, height, drawParticles ? sim->particles().size() : size_t(0), clock.seconds());
  log::info(line);
  return result;
}

SequenceResult renderToFiles(const RenderSettings& settings, const LoadedInput& input, SimulationSetup simulation,
                             int frames, const std::vector<VideoOutput>& outputs, const RunControl& control) {
  checkRenderSettings(settings);
  if (outputs.empty()) throw ParameterError("output", "", "no output file given");
  std::vector<std::unique_ptr<FrameSink>> sinks;
  for (const VideoOutput& out : outputs) {
    SinkOptions options;
    options.width = settings.width;
    options.height = settings.height;
    options.frames = frames;
    options.fps = out.fps;
    options.gifFps = out.gifFps;
    options.gifWidth = out.gifWidth;
    sinks.push_back(makeFrameSink(out.path, options));
  }
  // An exception unwinds the sinks unfinished: each removes its temporary file.
  SequenceResult result = renderSequence(
      settings, input, std::move(simulation), frames,
      [&](const Image& image) {
        for (auto& sink : sinks) sink->write(image);
      },
      control);
  for (auto& sink : sinks) sink->finish();
  return result;
}

}  // namespace kinvis
