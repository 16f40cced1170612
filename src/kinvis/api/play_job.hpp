#pragma once
// Playing a bake into files through the public API (paper Sec. V): no simulation, the baked
// textures (or the looped tracks) drawn frame by frame. `kinvis play -o` and Python's kinvis.play
// run this; the playback window is the command line's own (play_window.cpp).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/api/bake_player.hpp"
#include "kinvis/api/job_options.hpp"
#include "kinvis/api/render_sequence.hpp"

namespace kinvis {

/// How to play (API parameters width, height, frames, start_frame, fps, camera, orbit, density,
/// tracks, the particle style, scene settings, tf).
struct PlayOptions {
  int width = 1024, height = 768;
  int frames = 0;        ///< 0 = two loops (one frame for a .png)
  int startFrame = 0;    ///< loop frame of the first output frame
  double fps = 0;        ///< 0 = the bake's rate
  std::string camera;    ///< "" = the bake's (names follow the bake's view convention)
  float orbit = 0;       ///< degrees the camera turns over the sequence
  PlaySettings play;     ///< density, tracks, colour, style, PTF; style.sizePixels 0 = the bake's
  SceneSettings scene;
  std::optional<TransferFunction> tf;  ///< volume rendering TF; nullopt = the input's preset
};

/// What playToFiles measured.
struct PlayResult {
  int frames = 0;
  double drawSeconds = 0;   ///< drawing and read-back only
  size_t gpuBytes = 0;      ///< texture data on the GPU
  std::string renderer;     ///< the OpenGL renderer
  /// Against a reference bake (when one was given): frame quality, mean and worst.
  double psnrMean = 0, psnrWorst = 0, ssimMean = 0;
};

/// How to play `data` with the play options (the rows of playOptionRows(), set in `options`):
/// the bake's particle size and rendering TF where none is given; iso (all: every
/// value) or ptf as the particle TF of a volume bake (ParameterError("iso" | "ptf") for a surface
/// bake).
PlayOptions playOptions(const JobOptions& options, const BakeData& data);

/// Loads a bake (InputError for a missing, old or damaged one), shared.
std::shared_ptr<const BakeData> loadBakeShared(const std::string& dir, bool withTracks);

/// Plays `data` into `outputs` (every output opened before the first frame; nothing is left at
/// any output path when stopped or failing). With `reference`, every frame is compared with the
/// same frame of that bake (same kind and loop length, else InputError).
PlayResult playToFiles(std::shared_ptr<const BakeData> data, const PlayOptions& options,
                       const std::vector<VideoOutput>& outputs, const RunControl& control = {},
                       std::shared_ptr<const BakeData> reference = nullptr);

}  // namespace kinvis
