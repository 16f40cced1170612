#pragma once
// The command line's batch rendering, shared by `kinvis render`, `kinvis demo` and the gallery:
// the render options as the library's RenderSettings, and the job that runs renderSequence
// (kinvis/api/render_sequence.hpp) into the output sinks (the paper's offline batch mode).
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinvis/api/bake_player.hpp"
#include "kinvis/api/render_sequence.hpp"
#include "kinvis/render/batch_control.hpp"
#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "sim_options.hpp"
#include "surface_texture_options.hpp"

namespace kinvis::app {

/// Values of the render options as parsed.
struct RenderCli {
  int frames = 0;                  ///< 0 = default: 1 for a .png, else 150
  double fps = 30;
  std::string size = "1024x768";   ///< WxH pixels
  int warmup = 60;                 ///< steps simulated before the first frame
  int stepsPerFrame = 1;           ///< simulation steps between frames
  std::string camera;              ///< --camera spec (see applyCameraSpec)
  float orbit = 0;                 ///< degrees the camera turns over the sequence
  std::string color = "constant";  ///< colour modes, '+'-combined
  std::string particleColor;       ///< base particle colour ("" = orange)
  std::string shape = "point";
  float colorSmoothing = 0.35f;    ///< new colour's weight per frame (ParticleStyle::colorBlend)
  float particleSize = 0;          ///< pixels; 0 = from the spacing (start_view.hpp), else 4
  std::string background;          ///< "" = dark blue-grey
  std::string surfaceColor;        ///< "" = neutral grey
  bool gooch = false;              ///< Gooch tone shading of the surface
  std::string tf;                  ///< volume rendering TF: file or preset; "" = by input
  float volumeStep = 1.0f;         ///< ray step in voxels
  float volumeOpacity = 1.0f;      ///< multiplies the TF's opacity
  std::string viewBudget = "on";   ///< zoom-aware budget (Sec. VIII): on|off
  std::string metrics;             ///< metrics JSON of the final state ("" = none)
  SurfaceTextureSettings texture;       ///< --surface-texture and its parameters (Sec. VIII)
};

/// The rendering TF of a loaded volume: `spec` (a file or preset name) when given, else
/// defaultRenderingTf(input).
TransferFunction renderingTf(const std::string& spec, const LoadedInput& input);
/// The rendering TF of a played volume bake: `spec` when given, else defaultPlayTf(data), the one
/// `render` gives the baked input.
TransferFunction playingTf(const std::string& spec, const BakeData& data);

/// One output of a job: a path and, for GIFs, its frame rate and width.
struct RenderOutput {
  std::string path;
  double gifFps = 0;
  int gifWidth = 0;
};

/// Adds the render options to a command (the shared simulation options are added separately).
void addRenderOptions(CLI::App& command, RenderCli& cli);
/// Parses "WxH"; throws InputError("--size", ...).
void parseSize(const std::string& text, int& width, int& height);
/// The library's settings for the options: size, look (colours, shape, TF loaded when given),
/// camera, budget, texture. Throws InputError for a bad value before any work.
RenderSettings renderSettings(const RenderCli& cli);
/// The progress bar and Ctrl-C of a batch command, as the library's RunControl (installs the
/// interrupt handler).
RunControl commandLineControl(ProgressBar& progress);

/// Runs the whole job: checks every option and output first, then simulates and renders.
/// Ctrl-C stops it, removes unfinished outputs and exits with code 130.
void runRenderJob(const RenderCli& render, const SimulationCli& sim,
                  const std::vector<RenderOutput>& outputs);

}  // namespace kinvis::app
