#pragma once
// The command line's batch rendering, shared by `kinvis render`, `kinvis demo` and the gallery:
// the render options (set into the library's JobOptions), and the job that runs renderSequence
// (kinvis/api/render_sequence.hpp) into the output sinks (the paper's offline batch mode).
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinvis/api/render_sequence.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "sim_options.hpp"

namespace kinvis::app {

/// The rendering TF of a loaded volume: `spec` (a file or preset name) when given, else
/// defaultRenderingTf(input).
TransferFunction renderingTf(const std::string& spec, const LoadedInput& input);

/// One output of a job: a path and, for GIFs, its frame rate and width.
struct RenderOutput {
  std::string path;
  double gifFps = 0;
  int gifWidth = 0;
};

/// Adds the render options (every schema option of the groups Rendering, Volume rendering and the
/// surface texture) to a command; the shared simulation options are added separately.
void addRenderOptions(CLI::App& command, JobOptions& options);
/// The render settings of the options, checked (checkRenderSettings): a bad value fails before
/// any work.
RenderSettings renderSettings(const JobOptions& options);
/// The progress bar and Ctrl-C of a batch command, as the library's RunControl (installs the
/// interrupt handler).
RunControl commandLineControl(ProgressBar& progress);

/// Runs the whole job: checks every option and output first, then simulates and renders.
/// Ctrl-C stops it, removes unfinished outputs and exits with code 130.
void runRenderJob(const JobOptions& options, const std::vector<RenderOutput>& outputs);

}  // namespace kinvis::app
