#pragma once
// Batch rendering shared by `kinvis render` and `kinvis demo`: the render options, and the loop
// simulate -> appearance -> renderer -> sinks (the paper's "offline batch mode", Sec. IV-G).
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kinvis/render/frame_sink.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "sim_options.hpp"
#include "surface_texture.hpp"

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
  SurfaceTextureCli texture;       ///< --surface-texture and its parameters (Sec. VIII)
};

/// The rendering TF for `spec` (a file or preset name), or when empty the preset that suits the
/// input (builtin:orbital -> orbital, builtin:jet -> hot, anything else -> grey).
TransferFunction renderingTf(const std::string& spec, const std::string& input);
/// The rendering TF of a loaded volume: `spec` when given; else, when the level sets are the
/// user's (--iso, --ptf) or chosen from a file's data, translucent shells at them
/// (levelSetTf, docs/volumes.md); else the builtin's preset.
TransferFunction renderingTf(const std::string& spec, const SimulationCli& sim, const LoadedInput& input);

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
/// The look of a job as its options give it: particle style, scene settings, rendering TF.
struct RenderLook {
  ParticleStyle style;
  SceneSettings settings;
  TransferFunction tf;
};
/// Parses the look options of `cli` for `input`; throws InputError for a bad colour, shape, TF or
/// surface texture option.
RenderLook parseRenderLook(const RenderCli& cli, const std::string& input);

/// What renderSequence leaves: the simulation in its final state and the time spent stepping it.
struct SequenceResult {
  std::unique_ptr<Simulation> simulation;
  double stepSeconds = 0;  ///< wall time of stepping only
  /// Fraction of the particles in the last frame's view and not hidden by the drawn surface, in
  /// [0, 1] (the viewer's in_view_fraction; 0 without particles).
  double inViewFraction = 0;
  /// Mean of the particles' unit directions along the last frame's screen down (world vector of
  /// the image's -y axis), in [-1, 1]: > 0 when they run down the screen.
  double screenDownFlow = 0;
};
/// Simulates and renders `frames` frames of width x height pixels (warm-up, orbit, view budget as
/// `cli` says), handing each to `onFrame`. With drawParticles false the scene is drawn alone and
/// the simulation is not stepped (the still shaded image a comparison starts from).
SequenceResult renderSequence(const RenderCli& cli, const RenderLook& look, const SimulationCli& sim,
                              int width, int height, int frames,
                              const std::function<void(const Image&)>& onFrame,
                              bool drawParticles = true);
/// Runs the whole job: checks every option and output first, then simulates and renders.
/// Ctrl-C stops it, removes unfinished outputs and exits with code 130.
void runRenderJob(const RenderCli& render, const SimulationCli& sim,
                  const std::vector<RenderOutput>& outputs);

}  // namespace kinvis::app
