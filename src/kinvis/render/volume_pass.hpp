#pragma once
// Volume pass (issue 4, Fig. 1, 2, 13): a fragment-shader ray caster over a 3-D texture with an
// RGBA transfer function, gradient Blinn-Phong shading, opacity corrected for the step size and
// early ray termination, and empty-space skipping over 8^3 bricks whose value range the TF
// maps to zero opacity. It runs after the surface and particle passes: each ray stops at the
// depth already in the framebuffer (particles, opaque geometry) and the volume in front of that
// depth is composited over it, so particles inside semi-transparent tissue look inside it.
// Volume particle textures (Sec. V-B, Fig. 13): an optional R8 3-D texture of splatted particles is
// sampled in the same ray march, shown only where the particle TF admits the scalar value there.
// Without a particle texture the pass runs the plain DVR shader, so nothing changes for it.
#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "kinvis/render/camera.hpp"
#include "kinvis/render/framebuffer.hpp"
#include "kinvis/render/gl_program.hpp"
#include "kinvis/volume/particle_grid.hpp"
#include "kinvis/volume/particle_tf.hpp"
#include "kinvis/volume/scalar_volume.hpp"
#include "kinvis/volume/transfer_function.hpp"
#include "kinvis/volume/volume_fields.hpp"

namespace kinvis {

/// Ray-casting settings.
struct VolumeStyle {
  float stepVoxels = 1.0f;   ///< ray step, in units of the smallest spacing
  bool shading = true;       ///< gradient Blinn-Phong (else emission-absorption only)
  float ambient = 0.35f, diffuse = 0.65f, specular = 0.25f;
  float shininess = 30.0f;   ///< Blinn-Phong exponent
  float opacityScale = 1.0f; ///< multiplies every TF opacity (per voxel of the smallest spacing)
  Vec3f particleColor{1.0f, 0.5f, 0.05f};  ///< volume particle texture colour, linear RGB [0, 1]
  /// Opacity of a full (255) particle texel per voxel of the particle grid, clamped to 1: at 3 the
  /// inner part of each splat is opaque, so a baked particle shows as solid as a drawn one.
  float particleOpacity = 3.0f;
  /// Rays stop this far (smallest spacings, along the level set's normal) in front of drawn
  /// particles, so the surface a particle lies on never hides it (docs/volumes.md "Compositing").
  float particleToleranceVoxels = 1.5f;
  bool jitter = true;  ///< per-pixel ray offsets, fixed over frames (no rings, no flicker)
};

/// Ray-casts one ScalarVolume; needs a current OpenGL 4.5 context for its whole life.
class VolumePass {
 public:
  /// Uploads the volume as a 16-bit normalised 3-D texture (+ an RGBA8 texture of unit world
  /// gradients for shading, 4 bytes per voxel) and the TF (relative TFs are resolved on the
  /// volume's value range) as a pre-integrated table. With `fields` (on the volume's grid) the
  /// texture holds their reconstructed value and the shading their Gaussian-derivative gradient:
  /// the picture shows the level sets the particles follow. Without, the samples as stored.
  /// When the two textures (kTextureBytesPerSample per sample) would exceed textureBudgetBytes,
  /// they hold every 2nd (4th, ...) sample along each axis instead, placed as the volume is: a
  /// 1024^3 scan is drawn from 512^3 textures (docs/volumes.md "Fields by brick"); the particles
  /// still follow the full-resolution fields. The textures are filled slab by slab of slices,
  /// stagingBytes at a time: nothing the size of the textures is held here besides the driver's.
  VolumePass(const ScalarVolume& volume, const TransferFunction& tf, const VolumeFields* fields = nullptr,
             size_t textureBudgetBytes = kDefaultTextureBudget, size_t stagingBytes = kDefaultStagingBytes);
  static constexpr size_t kTextureBytesPerSample = 6;  ///< 16-bit value + RGBA8 normal
  static constexpr size_t kDefaultTextureBudget = size_t(2) << 30;
  static constexpr size_t kDefaultStagingBytes = size_t(32) << 20;
  /// The texture stride VolumePass takes for a volume of `dims` samples: the smallest power of
  /// two whose textures fit the budget (1 when they fit as they are).
  static int textureStride(const Vec3i& dims, size_t textureBudgetBytes = kDefaultTextureBudget);
  /// The stride this pass took.
  int textureStride() const { return stride_; }
  ~VolumePass();
  VolumePass(const VolumePass&) = delete;
  VolumePass& operator=(const VolumePass&) = delete;

  /// Replaces the transfer function.
  void setTransferFunction(const TransferFunction& tf);
  /// Shows a volume particle texture: `texture3d` is an R8 3-D texture (linear filtering) of
  /// grid.dims texels spanning grid.textureBox() in world units; 0 hides particles. The caller
  /// owns the texture and may rewrite its contents between draws (only the handle is kept);
  /// samples outside the box count as 0 whatever its wrap mode. The first call builds the shader.
  /// `splatRadiusVoxels`: the radius the particles were splatted with (grid voxels), for how far
  /// ahead of tissue the particle layer is read (docs/volumes.md "Compositing").
  void setParticleVolume(GLuint texture3d, const ParticleVolumeGrid& grid, float splatRadiusVoxels);
  /// Replaces the particle TF (absolute scalars), uploaded as a 256-entry table over the volume's
  /// value range: particles show where it is > 0, with that weight (Sec. V-B). No re-bake needed.
  /// Until it is called the PTF is all zero, so no particles show.
  void setParticleTransferFunction(const ParticleTransferFunction& ptf);
  /// Composites the volume over the bound framebuffer (width x height of `view`), stopping each
  /// ray at the depth already there. Leaves depth untouched.
  void draw(const CameraView& view, const VolumeStyle& style);

  /// Work one draw did, counted on the GPU while setCountWork(true) (tests and measurements:
  /// that empty-space skipping and ray clipping save samples; a separate shader variant, so
  /// drawing without counting costs nothing more).
  struct Work {
    uint64_t rays = 0;     ///< pixels whose ray met the occupied bricks and was marched
    uint64_t samples = 0;  ///< volume texture samples those rays took
  };
  void setCountWork(bool on) { countWork_ = on; }
  /// What the last draw() counted (zeros unless counting was on then).
  Work lastWork() const { return lastWork_; }

 private:
  int stride_ = 1;
  void uploadBrickOccupancy();
  void uploadPreintegration(float opacityScale);

  // One program per combination of the particle layer and shading, compiled on first use:
  // llvmpipe runs both sides of a branch on a uniform, so an option off must cost nothing.
  const GlProgram& program(bool particles, bool shading, bool count);
  std::array<std::unique_ptr<GlProgram>, 8> programs_;
  bool countWork_ = false;
  GLuint workBuffer_ = 0;  // two uints (rays, samples), only once counting is on
  Work lastWork_;
  static constexpr int kPreint = 2048;  // entries of the pre-integration table
  TransferFunction tfAbs_;             // the TF with absolute scalars
  float preintScale_ = -1;              // opacity scale the table was built for (< 0: none yet)
  GLuint preintS_ = 0;                  // the table's scalar-weighted extinction (R32F)
  GLuint vao_ = 0, volume_ = 0, tf_ = 0, bricks_ = 0, normals_ = 0;
  DepthCopy depth_;  // what is drawn already: the rays stop there
  GLuint ptf_ = 0;             // 256-entry R8 particle TF table (owned)
  GLuint particleTex_ = 0;     // the caller's particle texture, 0 = none (not owned)
  float particleVoxel_ = 0;    // its voxel size, world units
  float particleReach_ = 0;    // world units a splat reaches before its centre
  Mat4f particleTexFromVolumeTex_ = Mat4f::Identity();
  std::vector<uint8_t> tfAlpha_, ptfTable_;  // opacity / weight tables, for brick occupancy
  static constexpr int kBrick = 8;             // voxels per brick edge (empty-space skipping)
  Vec3i brickDims_{1, 1, 1};
  static constexpr int kMacro = 4;  // bricks per block edge (the second skipping level)
  Vec3i macroDims_{1, 1, 1};
  GLuint macro_ = 0;
  std::vector<uint16_t> brickMin_, brickMax_;  // normalised value range of each brick (+1 voxel)
  Vec3f dims_{1, 1, 1};
  Vec3f occupiedLo_{0, 0, 0}, occupiedHi_{1, 1, 1};  // texture-space box of the occupied bricks
  Mat4f texFromWorld_;
  float minSpacing_ = 1, lo_ = 0, hi_ = 1;
  float refSpacing_ = 1;  // the volume's smallest spacing: what TF opacities are per
};

}  // namespace kinvis
