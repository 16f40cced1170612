#include "render_job.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

#include "kinvis/core/atomic_file.hpp"
#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"
#include "kinvis/core/timer.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/particles/metrics.hpp"
#include "kinvis/particles/surface_domain.hpp"
#include "kinvis/particles/volume_domain.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/surface_texture_gl.hpp"
#include "kinvis/volume/level_set_tf.hpp"
#include "metrics_json.hpp"
#include "start_view.hpp"
#include "viewer/view_budget.hpp"

namespace kinvis::app {

void addRenderOptions(CLI::App& cmd, RenderCli& cli) {
  cmd.add_option("--frames", cli.frames, "frames to render (default: 1 for .png, else 150)")
      ->check(CLI::Range(1, 1000000));
  cmd.add_option("--fps", cli.fps, "frames per second of the video")->check(CLI::Range(1.0, 240.0));
  cmd.add_option("--size", cli.size, "image size WxH in pixels (default 1024x768)");
  cmd.add_option("--warmup", cli.warmup, "steps simulated before the first frame (default 60)")
      ->check(CLI::Range(0, 100000000));
  cmd.add_option("--steps-per-frame", cli.stepsPerFrame, "simulation steps between frames (default 1)")
      ->check(CLI::Range(1, 10000));
  cmd.add_option("--camera", cli.camera,
                 "a view (front|back|left|right|top|bottom; anterior|posterior|superior|inferior on "
                 "oriented volumes) and/or az=DEG,el=DEG,dist=SCALE,fov=DEG,up=X,Y,Z or "
                 "eye=X,Y,Z,target=X,Y,Z");
  cmd.add_option("--orbit", cli.orbit, "degrees the camera turns about the up axis over the sequence");
  cmd.add_option("--color", cli.color,
                 "particle colour modes, combined with '+': constant, lighting (Gooch warm/cool), "
                 "direction (toward the viewer warmer), curvature, gradient, view (dark toward silhouettes)");
  cmd.add_option("--color-smoothing", cli.colorSmoothing,
                 "weight of each frame's particle colour against the previous one, (0, 1]; 1 = no "
                 "smoothing (default 0.35)")
      ->check(CLI::Range(0.01, 1.0));
  cmd.add_option("--particle-color", cli.particleColor, "base particle colour: #rrggbb, R,G,B or a name");
  cmd.add_option("--shape", cli.shape, "particle shape: point, perspective, density, disc, stroke");
  cmd.add_option("--particle-size", cli.particleSize,
                 "particle diameter in pixels (world shapes: at the target); default: 0.6 x the mean "
                 "spacing when --particles is not given, else 4")
      ->check(CLI::Range(0.5, 200.0));
  cmd.add_option("--background", cli.background, "background colour: #rrggbb, R,G,B or a name");
  cmd.add_option("--surface-color", cli.surfaceColor, "surface colour: #rrggbb, R,G,B or a name");
  cmd.add_flag("--gooch", cli.gooch, "Gooch warm/cool tone shading of the surface");
  const std::string volume = "Volume rendering";
  cmd.add_option("--tf", cli.tf,
                 "volume rendering transfer function: a file (docs/volumes.md) or a preset "
                 "(grey, bone, tissue, hot, orbital)")->group(volume);
  cmd.add_option("--volume-step", cli.volumeStep, "ray step in voxels (default 1; smaller is finer)")
      ->check(CLI::Range(0.1, 4.0))->group(volume);
  cmd.add_option("--volume-opacity", cli.volumeOpacity, "multiplies every TF opacity (default 1)")
      ->check(CLI::Range(0.0, 100.0))->group(volume);
  cmd.add_option("--view-budget", cli.viewBudget,
                 "zoom-aware budget (Sec. VIII): particles outside the view or on the hidden side "
                 "are moved into view: on|off (default on)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--metrics", cli.metrics, "write the metrics JSON of the final state (as `simulate` does)");
  addSurfaceTextureOptions(cmd, cli.texture);
}

TransferFunction renderingTf(const std::string& spec, const std::string& input) {
  if (!spec.empty()) return TransferFunction::loadOrPreset(spec);
  if (input.rfind("builtin:orbital", 0) == 0) return TransferFunction::preset("orbital");
  if (input.rfind("builtin:jet", 0) == 0) return TransferFunction::preset("hot");
  return TransferFunction::preset("grey");
}

TransferFunction renderingTf(const std::string& spec, const SimulationCli& sim, const LoadedInput& input) {
  const auto* volume = dynamic_cast<const VolumeDomain*>(input.domain.get());
  const bool builtin = sim.input.rfind("builtin:", 0) == 0;
  const bool levelSetsChosen = !sim.iso.empty() || !sim.ptf.empty() || !builtin;
  if (!spec.empty() || !volume || !input.volume || !levelSetsChosen) return renderingTf(spec, sim.input);
  log::info("volume rendering: translucent shells at the particles' level sets (--tf to change)");
  return levelSetTf(volume->fields(), volume->ptf(), input.volume->valueRange(), borderMedian(*input.volume));
}

void parseSize(const std::string& text, int& width, int& height) {
  const size_t x = text.find('x');
  char* end1 = nullptr;
  char* end2 = nullptr;
  if (x != std::string::npos) {
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    width = int(std::strtol(w.c_str(), &end1, 10));
    height = int(std::strtol(h.c_str(), &end2, 10));
    if (!w.empty() && !h.empty() && *end1 == '\0' && *end2 == '\0' && width >= 8 &&
        height >= 8 && width <= 8192 && height <= 8192)
      return;
  }
  throw InputError("--size", "", "'" + text + "' is not WxH with 8..8192 pixels each (e.g. 1024x768)");
}

RenderLook parseRenderLook(const RenderCli& cli, const std::string& input) {
  RenderLook look;
  ParticleStyle& style = look.style;
  style.shape = parseParticleShape(cli.shape, "--shape");
  style.colorModes = parseColorModes(cli.color, "--color");
  if (!cli.particleColor.empty()) style.color = parseColor(cli.particleColor, "--particle-color");
  style.colorBlend = cli.colorSmoothing;
  style.sizePixels = cli.particleSize > 0 ? cli.particleSize : kDefaultParticleSize;
  SceneSettings& settings = look.settings;
  settings.shape = style.shape;
  if (!cli.background.empty()) settings.background = parseColor(cli.background, "--background");
  if (!cli.surfaceColor.empty()) settings.surface.color = parseColor(cli.surfaceColor, "--surface-color");
  settings.surface.gooch = cli.gooch;
  settings.volume.stepVoxels = cli.volumeStep;
  settings.volume.opacityScale = cli.volumeOpacity;
  look.tf = renderingTf(cli.tf, input);  // a bad --tf fails before any work
  (void)parseSurfaceTexture(cli.texture, cli.texture.spec, 1.0f);
  return look;
}

SequenceResult renderSequence(const RenderCli& cli, const RenderLook& look, const SimulationCli& simCli,
                              int width, int height, int frames,
                              const std::function<void(const Image&)>& onFrame, bool drawParticles) {
  ParticleStyle style = look.style;
  SceneSettings settings = look.settings;
  const LoadedInput input = loadInput(simCli);
  const auto& domain = input.domain;
  const auto* surface = dynamic_cast<const SurfaceDomain*>(domain.get());
  checkSurfaceTexture(cli.texture, surface != nullptr);
  checkColorModes(style.colorModes, surface != nullptr, "--color");
  const Box3 box = domain->bounds();
  const Camera camera = startCamera(input, cli.camera, float(width) / float(height));
  SimulationCli sized = simCli;  // --particles and --particle-size from the first view if not given
  sized.down = -camera.up;       // the orbit turns about up, so down stays down the screen
  style.sizePixels = cli.particleSize;
  const std::string chosen =
      applyParticleDefaults(sized, style.sizePixels, *domain, camera.view(width, height));
  SequenceResult result;
  result.simulation = makeSimulation(sized, domain);
  if (!chosen.empty()) log::info(chosen);
  Simulation* sim = result.simulation.get();
  SceneContent content;
  content.mesh = surface ? &surface->mesh() : nullptr;
  content.volume = input.volume.get();
  const auto* volumeDomain = dynamic_cast<const VolumeDomain*>(domain.get());
  content.fields = volumeDomain ? &volumeDomain->fields() : nullptr;
  if (content.volume) content.tf = renderingTf(cli.tf, simCli, input);
  std::unique_ptr<SurfaceTextureCache> textures;  // Sec. VIII: the atlas mesh carries the texture
  if (surface && cli.texture.spec != "none") {
    textures = std::make_unique<SurfaceTextureCache>(*surface, cli.texture);
    content.atlasMesh = &textures->atlasMesh();
  }

  OffscreenRenderer renderer(width, height, content);
  log::debug("rendering with " + renderer.rendererName());
  std::unique_ptr<SurfaceTextureGl> textureGl;
  SurfaceOrientedTexture oriented;
  if (textures) {
    textureGl = std::make_unique<SurfaceTextureGl>(textures->image(cli.texture.spec), textures->size());
    oriented = {textureGl->id(), cli.texture.strength};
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
  const bool viewBudget = cli.viewBudget == "on" && drawParticles;
  Image image;
  auto budget = [&](const CameraView& view) {  // after a render: its depth says what is hidden
    const ViewRegion region = budgetRegion(view, box.diagonal(), readDepth(width, height));
    setViewBudget(*sim, &region);
  };
  if (viewBudget) renderer.render(firstView, settings, {}, box.diagonal(), image), budget(firstView);
  auto step = [&] {
    if (!drawParticles) return;
    Stopwatch watch;
    sim->step();
    result.stepSeconds += watch.seconds();
  };
  for (int s = 0; s < cli.warmup && drawParticles; ++s) {
    checkInterrupted();
    step();
    if (s >= cli.warmup - tailSteps) lookAt(firstView);
  }

  ProgressBar progress(frames);
  Stopwatch clock;
  for (int f = 0; f < frames; ++f) {
    checkInterrupted();
    if (f > 0)
      for (int s = 0; s < cli.stepsPerFrame; ++s) step();
    Camera c = camera;
    c.azimuthDeg += cli.orbit * float(f) / float(frames);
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
    progress.update(f + 1);
  }
  progress.finish();
  char line[160];
  std::snprintf(line, sizeof line, "%d frames of %dx%d with %zu particles in %.1f s", frames,
                width, height, drawParticles ? sim->particles().size() : size_t(0), clock.seconds());
  log::info(line);
  return result;
}

void runRenderJob(const RenderCli& cli, const SimulationCli& simCli,
                  const std::vector<RenderOutput>& outputs) {
  // Every option and output is checked before any work, so a typo fails at once.
  int width = 0, height = 0;
  parseSize(cli.size, width, height);
  const RenderLook look = parseRenderLook(cli, simCli.input);

  if (outputs.empty()) throw InputError("-o", "", "no output file given");
  if (!cli.metrics.empty()) AtomicFile probe(cli.metrics);  // a bad --metrics path fails before any work
  const SinkKind firstKind = sinkKindOf(outputs[0].path);
  const int frames = cli.frames > 0 ? cli.frames : (firstKind == SinkKind::Png ? 1 : 150);
  installInterruptHandler();
  std::vector<std::unique_ptr<FrameSink>> sinks;
  try {
    for (const RenderOutput& out : outputs) {
      SinkOptions options;
      options.width = width;
      options.height = height;
      options.frames = frames;
      options.fps = cli.fps;
      options.gifFps = out.gifFps;
      options.gifWidth = out.gifWidth;
      sinks.push_back(makeFrameSink(out.path, options));
    }
    SequenceResult result = renderSequence(cli, look, simCli, width, height, frames,
                                           [&](const Image& image) {
                                             for (auto& sink : sinks) sink->write(image);
                                           });
    for (auto& sink : sinks) sink->finish();
    if (!cli.metrics.empty()) {
      nlohmann::json j =
          metricsJson(measure(*result.simulation), *result.simulation, result.stepSeconds);
      j["in_view_fraction"] = result.inViewFraction;  // as the viewer writes it
      j["view_budget"] = cli.viewBudget == "on";
      j["screen_down_flow"] = result.screenDownFlow;
      writeFileAtomic(cli.metrics, j.dump(2) + "\n");
    }
  } catch (const Interrupted&) {
    sinks.clear();  // stops ffmpeg and removes the temporary files
    std::fprintf(stderr, "\nkinvis: interrupted; no output written\n");
    std::exit(130);
  }
}

}  // namespace kinvis::app
