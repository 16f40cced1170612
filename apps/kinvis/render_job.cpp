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

void addRenderOptions(CLI::App& cmd, JobOptions& options) {
  addSchemaGroup(cmd, "Rendering", options);
  addSchemaGroup(cmd, "Volume rendering", options);
  addSchemaGroup(cmd, optionSpec("surface_texture").group, options);
}

TransferFunction renderingTf(const std::string& spec, const LoadedInput& input) {
  return spec.empty() ? defaultRenderingTf(input) : TransferFunction::loadOrPreset(spec);
}

RenderSettings renderSettings(const JobOptions& options) {
  checkRenderSettings(options.render);
  return options.render;
}

RunControl commandLineControl(ProgressBar& progress) {
  installInterruptHandler();
  RunControl control;
  control.cancelled = [] { return interruptRequested(); };
  control.progress = [&progress](int done, int) { progress.update(done); };
  return control;
}

void runRenderJob(const JobOptions& cli, const std::vector<RenderOutput>& outputs) {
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
        renderToFiles(settings, loadInput(cli), cli.simulation, frames, files, control);
    progress.finish();
    if (!cli.metrics.empty()) {
      nlohmann::json j =
          metricsJson(measure(*result.simulation), *result.simulation, result.stepSeconds);
      j["in_view_fraction"] = result.inViewFraction;  // as the viewer writes it
      j["view_budget"] = cli.render.viewBudget;
      j["screen_down_flow"] = result.screenDownFlow;
      writeFileAtomic(cli.metrics, j.dump(2) + "\n");
    }
  } catch (const Interrupted&) {
    std::fprintf(stderr, "\nkinvis: interrupted; no output written\n");
    std::exit(130);
  }
}

}  // namespace kinvis::app
