#pragma once
// Batch rendering through the public API (the paper's "offline batch mode", Sec. IV-G): simulate
// -> appearance -> renderer, frame by frame, handed to the caller. `kinvis render`, `kinvis demo`,
// the gallery and Python's kinvis.render / render_video all run this loop.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/api/input.hpp"
#include "kinvis/api/simulation_setup.hpp"
#include "kinvis/api/surface_texture.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/render/image.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/volume/transfer_function.hpp"

namespace kinvis {

/// How a long call reports and stops: the front end's progress display and its Ctrl-C.
struct RunControl {
  /// Called after each frame with the frames done and the total (may be empty).
  std::function<void(int done, int total)> progress;
  /// Polled between steps and frames; true stops the call with Interrupted (may be empty).
  std::function<bool()> cancelled;
  /// Throws Interrupted when cancelled() says so.
  void check() const;
};

/// How a sequence looks and moves (API parameters width, height, warmup, steps_per_frame, camera,
/// orbit, the particle style, the scene settings, tf, view_budget, surface_texture...).
struct RenderSettings {
  int width = 1024, height = 768;  ///< pixels, 8..8192 each
  int warmup = 60;                 ///< steps simulated before the first frame
  int stepsPerFrame = 1;           ///< simulation steps between frames
  std::string camera;              ///< a view name and/or az=,el=,dist=,fov=,up= (applyCameraSpec)
  float orbit = 0;                 ///< degrees the camera turns about its up over the sequence
  /// Particle look; sizePixels 0 (the default here) = from the start view's spacing (with the
  /// budget) or kDefaultParticleSize.
  ParticleStyle style = [] {
    ParticleStyle s;
    s.sizePixels = 0;
    return s;
  }();
  SceneSettings scene;             ///< background, surface style, volume style (scene.shape follows style)
  /// Volume rendering TF; nullopt = defaultRenderingTf(input).
  std::optional<TransferFunction> tf;
  bool viewBudget = true;          ///< Sec. VIII's zoom-aware budget
  SurfaceTextureSettings texture;  ///< oriented surface texture ("none" = off)
};

/// Throws ParameterError("width" / "height" / "warmup" / "steps_per_frame" / "surface_texture",
/// ...) for a setting out of range, before any work.
void checkRenderSettings(const RenderSettings& settings);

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

/// The rendering TF a volume input gets by default: when its level sets are the caller's or
/// chosen from a file's data, translucent shells at them (levelSetTf, docs/volumes.md); else
/// the builtin's preset (builtin:orbital -> orbital, builtin:jet -> hot, else grey).
TransferFunction defaultRenderingTf(const LoadedInput& input, bool announce = true);
/// The preset a volume input's name asks for when no level sets were chosen: the builtins' own
/// (orbital, hot for the jet), else grey.
TransferFunction presetTfFor(const std::string& inputName);

/// Simulates and renders `frames` frames (warm-up, orbit, view budget as `settings` say), handing
/// each to `onFrame`. The simulation is built from `simulation` with the particle budget (when
/// 0) and "down" taken from the start view. With drawParticles false the scene is drawn alone
/// and nothing is simulated. Needs an OpenGL context (it makes a headless one).
SequenceResult renderSequence(const RenderSettings& settings, const LoadedInput& input,
                              SimulationSetup simulation, int frames,
                              const std::function<void(const Image&)>& onFrame,
                              const RunControl& control = {}, bool drawParticles = true);

/// One file a sequence is written to; the format follows the extension (frame_sink.hpp: .mp4
/// .webm .gif .png, a directory for numbered PNGs).
struct VideoOutput {
  std::string path;
  double fps = 30;   ///< frames per second of a video
  double gifFps = 0; ///< GIF: its own frame rate (0 = fps) and width (0 = the image's)
  int gifWidth = 0;
};

/// renderSequence into files: every output is opened (and its path checked) before any work,
/// written frame by frame, and committed at the end. Stopped by `control`, or failing, it
/// leaves no file at any output path (Interrupted or the error is passed on).
SequenceResult renderToFiles(const RenderSettings& settings, const LoadedInput& input,
                             SimulationSetup simulation, int frames, const std::vector<VideoOutput>& outputs,
                             const RunControl& control = {});

}  // namespace kinvis
