#pragma once
// The Appearance stage of DESIGN.md: particle state + view -> per-particle colour, size and
// orientation (Sec. IV-E, IV-F). No OpenGL: the output is a compact array the renderer uploads.
#include <cstdint>
#include <span>
#include <vector>

#include "kinvis/core/types.hpp"
#include "kinvis/look/id_index.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/particles/particle_set.hpp"

namespace kinvis {

/// What appearance needs to know about the view, all in the world frame.
struct ViewInfo {
  Vec3f eye{0, 0, 1};           ///< camera position
  Vec3f lightDir{0, 0, 1};      ///< unit vector toward the particles' light
  float worldPerPixel = 0.01f;  ///< world size of one pixel at the camera's target distance
  /// +1 or -1 when the particles lie on a closed surface whose far side is hidden by its near
  /// side (SceneRenderer::hiddenSideSign): particles whose normal, times this sign, faces away
  /// from the eye (n . toEye < -kHiddenSideCos) are left out. 0 keeps every particle.
  float hiddenSide = 0;
};

/// Cosine past which a particle counts as on the hidden side: well beyond the silhouette, so that
/// particles just behind it, whose sprites still show past the outline, are drawn as before.
inline constexpr float kHiddenSideCos = 0.25f;

/// One particle as the particle pass draws it (32 bytes, uploaded every frame).
struct ParticleInstance {
  float x, y, z;  ///< world position
  float size;     ///< diameter: pixels (point, density, stroke) or world units (perspective, disc)
  float ax, ay, az;  ///< disc: unit normal facing the eye; stroke: world position of the tail
  uint32_t rgba;     ///< colour, 8 bits per channel, red in the low byte, alpha 255
};
static_assert(sizeof(ParticleInstance) == 32);

/// Packs a colour in [0,1]^3 as ParticleInstance::rgba.
uint32_t packRgba(const Vec3f& color);
/// Unpacks ParticleInstance::rgba to [0,1]^3.
Vec3f unpackRgba(uint32_t rgba);

/// What appearance reads of each particle: arrays of one length, in slot order, viewed and not
/// copied. A simulation's state gives them (appearanceInput), and so do a played bake's tracks,
/// which have no surface location, age or lifetime to make up.
struct AppearanceInput {
  std::span<const float> px, py, pz;  ///< world position
  std::span<const float> dx, dy, dz;  ///< unit direction of motion
  std::span<const uint32_t> id;       ///< stable id: colour history follows it across slots
  std::span<const float> nx, ny, nz;  ///< unit normal; empty: every particle faces the eye
  std::span<const float> k1, k2;      ///< principal curvatures; empty: 0 (curvature colouring)
  std::span<const float> gradientMagnitude;  ///< |grad f|; empty: 0 (gradient colouring)
  std::span<const float> density;     ///< e.g. NeighborSums::density; empty: no density size

  /// Number of particles.
  size_t size() const { return px.size(); }
  /// Position of particle i.
  Vec3f position(size_t i) const { return {px[i], py[i], pz[i]}; }
  /// Direction of particle i.
  Vec3f direction(size_t i) const { return {dx[i], dy[i], dz[i]}; }
};

/// A simulation's particles and frames as appearance input (frames may be empty; density, when
/// given, holds one value per particle).
AppearanceInput appearanceInput(const ParticleSet& particles, const LocalFrames& frames,
                                const float* density = nullptr);

/// Per-particle appearance with history keyed by particle id (slots are reordered every step).
class Appearance {
 public:
  /// Starts with no history.
  explicit Appearance(ParticleStyle style = {});

  /// The style in force.
  const ParticleStyle& style() const { return style_; }
  /// Changes the style; history is kept so colours still blend smoothly.
  void setStyle(const ParticleStyle& style) { style_ = style; }
  /// Forgets all history (the next frame starts fresh).
  void reset();

  /// Computes one instance per slot, in slot order, less those on the hidden side of a closed
  /// surface (ViewInfo::hiddenSide; only where normals are given). New colours are averaged with
  /// each particle's previous colour (no flicker, Sec. IV-E).
  void update(const AppearanceInput& particles, const ViewInfo& view, std::vector<ParticleInstance>& out);
  /// update(appearanceInput(particles, frames, density), view, out).
  void update(const ParticleSet& particles, const LocalFrames& frames, const ViewInfo& view,
              std::vector<ParticleInstance>& out, const float* density = nullptr) {
    update(appearanceInput(particles, frames, density), view, out);
  }

  /// Top of the scalar colour-map range in use (0 until the first frame with a scalar mode).
  float scalarMax() const { return scalarMax_; }

 private:
  float scalarOf(const AppearanceInput& particles, size_t i) const;

  ParticleStyle style_;
  float scalarMax_ = 0;
  IdIndex previous_;
  std::vector<Vec3f> prevColor_, prevTail_, color_, tail_;
  std::vector<uint8_t> hidden_;  ///< per slot, this frame: on the hidden side
};

}  // namespace kinvis
