#pragma once
// Baking through the public API (paper Sec. V, docs/baking.md): a looped sequence simulated once
// and stored as surface particle textures in an atlas with density levels (V-A), or as a
// time-compressed particle volume (V-B), plus the looped tracks, in a bake directory that
// playBake (bake_player.hpp) shows with no simulation. `kinvis bake` and Python's kinvis.bake run
// this.
#include <optional>
#include <string>

#include "kinvis/api/bake_dir.hpp"
#include "kinvis/api/input.hpp"
#include "kinvis/api/render_sequence.hpp"
#include "kinvis/api/simulation_setup.hpp"
#include "kinvis/api/surface_texture.hpp"

namespace kinvis {

/// How to bake (API parameters loop, levels, atlas_size, volume_size, compression,
/// steps_per_frame, warmup, radius, voxel_radius, fps, lifetime, camera, surface_texture...).
struct BakeSettings {
  int loop = 64;               ///< loop length T in frames, 4..4096
  int levels = 3;              ///< surface: density levels, each half the particles of the one before (1..8)
  int atlasSize = 1024;        ///< surface: texture atlas side, texels (64..8192)
  int volumeSize = 128;        ///< volume: longest side of the particle volume, voxels (8..512)
  int compression = 4;         ///< volume: temporal compression 1, 2, 4 or 8
  int stepsPerFrame = 1;       ///< simulation steps between frames (1..100)
  int warmup = 200;            ///< steps simulated before the loop window (0..100000)
  float radius = 0.3f;         ///< surface: disc radius in mean spacings (0.01..5)
  float voxelRadius = 1.2f;    ///< volume: ball radius in particle-volume voxels (0.3..8)
  double fps = 30;             ///< playback rate stored in the bake (1..240)
  /// Mean particle lifetime in steps; nullopt = the longest a loop of this length allows.
  std::optional<float> lifetime;
  SurfaceTextureSettings texture;  ///< a static oriented texture in the bake's atlas (Sec. VIII)
  std::string camera;              ///< the view play starts with (recorded; the budget is chosen for it)
};

/// Throws ParameterError("loop" | "levels" | ..., ...) for a setting out of range.
void checkBakeSettings(const BakeSettings& settings);

/// What was baked.
struct BakeSummary {
  std::string kind;        ///< "surface" or "volume"
  int frames = 0;          ///< loop length
  size_t particles = 0;    ///< distinct particles over the loop
  double seconds = 0;      ///< the whole bake
};

/// Bakes `input` into `out` (opened by the caller before loading, so a bad path fails first)
/// and commits it. The particle budget (when 0) is chosen for play's start view at 1024x768.
/// Stopped by `control` (Interrupted), nothing is committed and the writer removes its files.
BakeSummary bakeToDirectory(const BakeSettings& settings, const LoadedInput& input, SimulationSetup simulation,
                            BakeDirWriter& out, const RunControl& control = {});

}  // namespace kinvis
