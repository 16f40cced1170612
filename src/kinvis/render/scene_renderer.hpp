#pragma once
// One frame of kinetic visualization: the shaded surface, then the particles over it, then the
// volume (its rays stop at the depth of what is already drawn, so particles inside semi-transparent
// material look inside it). Passes draw
// into whatever framebuffer is bound, so the same code serves the headless batch renderer here
// and a window in the viewer; OffscreenRenderer adds an EGL context and an FBO read back to memory.
#include <functional>
#include <memory>
#include <vector>

#include "kinvis/look/appearance.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/render/camera.hpp"
#include "kinvis/render/egl_context.hpp"
#include "kinvis/render/framebuffer.hpp"
#include "kinvis/render/particle_pass.hpp"
#include "kinvis/render/surface_pass.hpp"
#include "kinvis/render/volume_pass.hpp"

namespace kinvis {

/// Per-frame settings of the whole scene.
struct SceneSettings {
  Vec3f background{0.10f, 0.11f, 0.13f};  ///< clear colour, linear RGB [0,1]
  SurfaceStyle surface;
  ParticleShape shape = ParticleShape::Point;
  bool occlusionCulling = true;  ///< drop particles the surface hides entirely (same picture, faster)
  float depthBias = 0.0f;  ///< world units particles sit in front of the surface; 0 = 0.3% of the box
  VolumeStyle volume;      ///< ray casting, when the scene has a volume
  const SurfaceParticleTexture* surfaceParticles = nullptr;  ///< baked particle texture (needs an atlas mesh)
  const SurfaceOrientedTexture* surfaceTexture = nullptr;    ///< static oriented texture (needs an atlas mesh)
};

/// What a scene shows besides the particles: a mesh, a volume with its rendering TF, or neither.
struct SceneContent {
  const TriMesh* mesh = nullptr;
  const ScalarVolume* volume = nullptr;
  TransferFunction tf;  ///< rendering TF of the volume (relative scalars are resolved on its range)
  const AtlasMesh* atlasMesh = nullptr;  ///< instead of `mesh`: a mesh with atlas coordinates (baked textures)
  /// The volume's reconstructed fields (those its particles follow): the ray caster classifies
  /// and shades them, so picture and particles show one level set. Null: the samples as stored.
  const VolumeFields* fields = nullptr;
};

/// The surface and particle passes, in a current context.
class SceneRenderer {
 public:
  /// mesh may be null (particles only).
  explicit SceneRenderer(const TriMesh* mesh);
  /// A mesh and/or a volume (each may be null); uploads them once.
  explicit SceneRenderer(const SceneContent& content);
  /// Builds the pass of content.volume (with content.tf and content.fields) in place of the
  /// scene's volume pass; none when content.volume is null. The rest of `content` is not read.
  void setVolume(const SceneContent& content);
  /// Replaces the volume's rendering TF (no-op without a volume).
  void setTransferFunction(const TransferFunction& tf);
  /// ViewInfo::hiddenSide for particles on the scene's mesh in this view (0 without a mesh).
  float hiddenSideSign(const CameraView& view) const {
    return surface_ ? surface_->hiddenSideSign(view) : 0.f;
  }
  /// The volume pass, or null when the scene has no volume (for its particle layer).
  VolumePass* volumePass() { return volume_.get(); }
  /// The surface pass, or null when the scene has no mesh (e.g. to count the work it does).
  SurfacePass* surfacePass() { return surface_.get(); }
  /// Clears and draws the scene into the bound framebuffer. `sceneDiagonal` sets the default bias.
  void draw(const CameraView& view, const SceneSettings& settings,
            const std::vector<ParticleInstance>& instances, float sceneDiagonal);
  /// The same less the volume: clears and draws what writes depth (the surface and the
  /// particles). The volume's rays leave depth as it is, so the depth is that of draw(), without
  /// the cost of ray casting (what a view budget reads).
  void drawDepth(const CameraView& view, const SceneSettings& settings,
                 const std::vector<ParticleInstance>& instances, float sceneDiagonal);

 private:
  std::unique_ptr<SurfacePass> surface_;
  std::unique_ptr<ParticlePass> particles_;
  std::unique_ptr<OcclusionTiles> occlusion_;
  std::unique_ptr<VolumePass> volume_;
};

/// Headless renderer: its own EGL context and framebuffer, frames read back as Images.
class OffscreenRenderer {
 public:
  /// Creates the context (InputError when there is no OpenGL) and uploads the mesh (may be null).
  OffscreenRenderer(int width, int height, const TriMesh* mesh);
  /// The same for any scene content (mesh and/or volume).
  OffscreenRenderer(int width, int height, const SceneContent& content);
  /// Renders one frame and reads it back into `image`.
  void render(const CameraView& view, const SceneSettings& settings,
              const std::vector<ParticleInstance>& instances, float sceneDiagonal, Image& image);
  /// Renders the frame's depth alone (SceneRenderer::drawDepth) into the framebuffer, which stays
  /// bound (readDepth reads it); reads nothing back.
  void renderDepth(const CameraView& view, const SceneSettings& settings,
                   const std::vector<ParticleInstance>& instances, float sceneDiagonal);
  /// Runs `onContext` on a second thread with this renderer's context current there (and this
  /// thread's thread count), while `here` runs on this thread, which must not use OpenGL
  /// meanwhile. Returns when both are done, with the context current on this thread again; then
  /// rethrows what `onContext` threw, else what `here` threw. For OpenGL work that takes long
  /// beside CPU work that needs no renderer: a scan's textures beside the warm-up steps.
  void runBeside(const std::function<void(SceneRenderer&)>& onContext, const std::function<void()>& here);
  /// The scene's passes (e.g. to give the volume pass a particle volume).
  SceneRenderer& scene() { return *scene_; }
  /// GL_RENDERER of the context.
  std::string rendererName() const { return context_->renderer(); }

 private:
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Framebuffer> target_;
  std::unique_ptr<SceneRenderer> scene_;
};

}  // namespace kinvis
