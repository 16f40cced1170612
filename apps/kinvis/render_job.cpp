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
#include "schema_options.hpp"
#include "kinvis/api/start_view.hpp"

namespace kinvis::app {

void addRenderOptions(CLI::App& cmd, RenderCli& cli) {
  addSchemaOption(cmd, "frames", cli.frames);
  addSchemaOption(cmd, "fps", cli.fps);
  addSchemaOption(cmd, "size", cli.size);
  addSchemaOption(cmd, "warmup", cli.warmup);
  addSchemaOption(cmd, "steps_per_frame", cli.stepsPerFrame);
  addSchemaOption(cmd, "camera", cli.camera);
  addSchemaOption(cmd, "orbit", cli.orbit);
  addSchemaOption(cmd, "color", cli.color);
  addSchemaOption(cmd, "color_smoothing", cli.colorSmoothing);
  addSchemaOption(cmd, "particle_color", cli.particleColor);
  addSchemaOption(cmd, "shape", cli.shape);
  addSchemaOption(cmd, "particle_size", cli.particleSize);
  addSchemaOption(cmd, "background", cli.background);
  addSchemaOption(cmd, "surface_color", cli.surfaceColor);
  addSchemaOption(cmd, "gooch", cli.gooch);
  addSchemaOption(cmd, "tf", cli.tf);
  addSchemaOption(cmd, "volume_step", cli.volumeStep);
  addSchemaOption(cmd, "volume_opacity", cli.volumeOpacity);
  addSchemaOption(cmd, "view_budget", cli.viewBudget);
  addSchemaOption(cmd, "metrics", cli.metrics);
  addSurfaceTextureOptions(cmd, cli.texture);
}

TransferFunction renderingTf(const std::string& spec, const LoadedInput& input) {
  return spec.empty() ? defaultRenderingTf(input) : TransferFunction::loadOrPreset(spec);
}

TransferFunction playingTf(const std::string& spec, const BakeData& data) {
  return spec.empty() ? defaultPlayTf(data) : TransferFunction::loadOrPreset(spec);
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

RenderSettings renderSettings(const RenderCli& cli) {
  RenderSettings rs;
  parseSize(cli.size, rs.width, rs.height);
  rs.warmup = cli.warmup;
  rs.stepsPerFrame = cli.stepsPerFrame;
  rs.camera = cli.camera;
  rs.orbit = cli.orbit;
  ParticleStyle& style = rs.style;
  style.shape = parseParticleShape(cli.shape, "shape");
  style.colorModes = parseColorModes(cli.color, "color");
  if (!cli.particleColor.empty()) style.color = parseColor(cli.particleColor, "particle_color");
  style.colorBlend = cli.colorSmoothing;
  style.sizePixels = cli.particleSize;  // 0: from the view (or kDefaultParticleSize)
  SceneSettings& scene = rs.scene;
  scene.shape = style.shape;
  if (!cli.background.empty()) scene.background = parseColor(cli.background, "background");
  if (!cli.surfaceColor.empty()) scene.surface.color = parseColor(cli.surfaceColor, "surface_color");
  scene.surface.gooch = cli.gooch;
  scene.volume.stepVoxels = cli.volumeStep;
  scene.volume.opacityScale = cli.volumeOpacity;
  if (!cli.tf.empty()) rs.tf = TransferFunction::loadOrPreset(cli.tf);  // a bad --tf fails before any work
  rs.viewBudget = cli.viewBudget == "on";
  rs.texture = cli.texture;
  checkRenderSettings(rs);
  return rs;
}

RunControl commandLineControl(ProgressBar& progress) {
  installInterruptHandler();
  RunControl control;
  control.cancelled = [] { return interruptRequested(); };
  control.progress = [&progress](int done, int) { progress.update(done); };
  return control;
}

void runRenderJob(const RenderCli& cli, const SimulationCli& simCli,
                  const std::vector<RenderOutput>& outputs) {
  // Every option and output is checked before any work, so a typo fails at once.
  const RenderSettings settings = renderSettings(cli);
  if (outputs.empty()) throw InputError("-o", "", "no output file given");
  if (!cli.metrics.empty()) AtomicFile probe(cli.metrics);  // a bad --metrics path fails before any work
  const SinkKind firstKind = sinkKindOf(outputs[0].path);
  const int frames = cli.frames > 0 ? cli.frames : (firstKind == SinkKind::Png ? 1 : 150);
  std::vector<VideoOutput> files;
  for (const RenderOutput& out : outputs) files.push_back({out.path, cli.fps, out.gifFps, out.gifWidth});
  ProgressBar progress(frames);
  const RunControl control = commandLineControl(progress);
  try {
    SequenceResult result =
        renderToFiles(settings, loadInput(simCli), simulationSetup(simCli), frames, files, control);
    progress.finish();
    if (!cli.metrics.empty()) {
      nlohmann::json j =
          metricsJson(measure(*result.simulation), *result.simulation, result.stepSeconds);
      j["in_view_fraction"] = result.inViewFraction;  // as the viewer writes it
      j["view_budget"] = cli.viewBudget == "on";
      j["screen_down_flow"] = result.screenDownFlow;
      writeFileAtomic(cli.metrics, j.dump(2) + "\n");
    }
  } catch (const Interrupted&) {
    std::fprintf(stderr, "\nkinvis: interrupted; no output written\n");
    std::exit(130);
  }
}

}  // namespace kinvis::app
