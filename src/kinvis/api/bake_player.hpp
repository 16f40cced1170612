#pragma once
// Playback of a bake (Sec. V): no simulation, only textures. Surfaces: the atlas mesh with its
// normal shading and the baked particle texture of the current frame on it, two density levels
// blended (V-A). Volumes: direct volume rendering with the particle volume of the current frame,
// decoded on the GPU, shown where the particle TF chosen now admits the scalar value (V-B,
// Fig. 13). Either can instead draw the looped tracks as particles (`--tracks`).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinvis/api/bake_dir.hpp"
#include "kinvis/bake/bake_files.hpp"
#include "kinvis/bake/loop.hpp"
#include "kinvis/bake/temporal_codec.hpp"
#include "kinvis/bake/volume_splat.hpp"
#include "kinvis/look/appearance.hpp"
#include "kinvis/render/default_view.hpp"
#include "kinvis/render/scene_renderer.hpp"
#include "kinvis/render/surface_texture_gl.hpp"
#include "kinvis/play/temporal_decode.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

/// Everything a bake directory holds, loaded and checked.
struct BakeData {
  std::string dir;
  BakeManifest manifest;
  int frames = 0;         ///< loop length T
  int levels = 1;         ///< density levels (surface)
  double fps = 30;        ///< playback rate stored in the bake
  Box3 bounds;            ///< world box of the shape
  /// The input's view convention ("view" in the manifest; older bakes: y-up).
  ViewConvention view = ViewConvention::YUp;
  /// The bake's --camera spec: play's start view unless play is given one ("camera").
  std::string camera;
  /// Tracks: particle diameter the bake chose, pixels ("particle_size_px").
  float particleSize = 4;
  AtlasMesh mesh;         ///< surface: drawing mesh with atlas coordinates
  TextureLayers layers;   ///< surface: particle textures
  SurfaceTextureImage texture;   ///< surface: static oriented texture (Sec. VIII; size 0 = none)
  float textureStrength = 1;     ///< how strongly it modulates the surface colour
  std::shared_ptr<ScalarVolume> volume;            ///< volume: the scalar field
  /// volume: its reconstructed fields (at the bake's derivative scale), which the ray caster
  /// classifies and shades as `render` does, so a played volume looks like a rendered one.
  std::shared_ptr<const VolumeFields> fields;
  /// volume: the rendering TF `render` gives the baked input (bakes before it was recorded: the
  /// input name's preset); play's default.
  std::optional<TransferFunction> renderingTf;
  std::optional<EncodedVolumeSequence> particles;  ///< volume: the particle volume sequence
  ParticleVolumeGrid grid;                         ///< volume: where the particle volume lies
  float splatRadiusVoxels = 1.2f;                  ///< volume: the particles' ball radius, grid voxels
  LoopedSequence tracks;  ///< looped tracks (loaded only when asked)

  /// True for a volume bake.
  bool isVolume() const { return manifest.kind == "volume"; }
};

/// Loads DIR (tracks only when `withTracks`); InputError for a missing, old or damaged bake.
BakeData loadBake(const std::string& dir, bool withTracks);

/// The volume rendering `play` shows by default: the one `render` gives the baked input.
TransferFunction defaultPlayTf(const BakeData& data);

/// What playback shows, changeable every frame.
struct PlaySettings {
  float density = 1.0f;        ///< fraction of the baked particles, in [levelDensity(L-1), 1]
  bool tracks = false;         ///< draw the looped tracks as particles instead of the textures
  Vec3f particleColor{1.0f, 0.55f, 0.10f};
  ParticleStyle style;         ///< tracks: how particles are drawn
  std::optional<ParticleTransferFunction> ptf;  ///< volume: which scalar values show particles (empty = all)
};

/// The two density levels blended for `density` and the weight of the second (Sec. V-A).
struct LevelBlend {
  int a = 0, b = 0;
  float weight = 0;
};
/// Levels nearest `density` among levelDensity(0..levels-1), density clamped to that range.
LevelBlend levelBlendFor(float density, int levels);

/// Draws a bake's frames; needs a current OpenGL 4.5 context for its whole life.
class BakePlayer {
 public:
  /// Uploads the mesh and every texture layer (surface) or the volume and the encoded particle
  /// volume (volume). `tf` is the volume's rendering TF. Keeps the bake alive.
  BakePlayer(std::shared_ptr<const BakeData> data, const TransferFunction& tf);
  ~BakePlayer();
  BakePlayer(const BakePlayer&) = delete;
  BakePlayer& operator=(const BakePlayer&) = delete;

  /// Clears and draws loop frame `frame` (taken modulo T) into the bound framebuffer.
  void draw(const CameraView& view, SceneSettings settings, int frame, const PlaySettings& play);
  /// The scene's passes.
  SceneRenderer& scene() { return *scene_; }
  /// Bytes of texture data uploaded to the GPU.
  size_t gpuBytes() const { return gpuBytes_; }

 private:
  void buildInstances(const CameraView& view, int frame, const PlaySettings& play);

  std::shared_ptr<const BakeData> owner_;
  const BakeData& data_;
  std::unique_ptr<SceneRenderer> scene_;
  GLuint layers_ = 0;
  std::unique_ptr<SurfaceTextureGl> texture_;
  std::unique_ptr<TemporalVolumeDecoder> decoder_;
  std::optional<ParticleTransferFunction> ptfInUse_;   ///< last PTF given to the volume pass
  std::optional<ParticleTransferFunction> allValues_;  ///< volume: the PTF when none is chosen
  size_t gpuBytes_ = 0;
  Appearance appearance_;
  // The kept tracks of the frame being drawn, in the arrays appearance reads.
  std::vector<float> px_, py_, pz_, dx_, dy_, dz_, nx_, ny_, nz_;
  std::vector<uint32_t> id_;
  std::vector<ParticleInstance> instances_;
};

}  // namespace kinvis
