#pragma once
// Particle pass (Sec. IV-F): one triangle per particle, shaped in the fragment shader, so that
// every shape works: round points of constant screen size, perspective billboards, density-sized
// points, tangent-plane discs and motion-blurred strokes. Per frame only the 32-byte instances are
// uploaded; the vertex shader pulls them from a storage buffer.
#include <epoxy/gl.h>

#include <array>
#include <memory>
#include <vector>

#include "kinvis/look/appearance.hpp"
#include "kinvis/look/particle_style.hpp"
#include "kinvis/render/camera.hpp"
#include "kinvis/render/gl_program.hpp"
#include "kinvis/render/occlusion_tiles.hpp"

namespace kinvis {

/// Draws ParticleInstance arrays; needs a current OpenGL 4.5 context for its whole life.
class ParticlePass {
 public:
  /// Compiles the shaders and makes the instance buffer.
  ParticlePass();
  ~ParticlePass();
  ParticlePass(const ParticlePass&) = delete;
  ParticlePass& operator=(const ParticlePass&) = delete;

  /// Uploads `instances` and draws them over what is in the bound framebuffer, depth-tested
  /// against it so the shape hides particles behind it. depthBias: world units each particle is
  /// moved toward the eye (disc: along its normal) so it is not lost in the surface (z-fighting).
  /// `occluders` (optional): the depth drawn so far, in tiles; particles it hides entirely are
  /// dropped before rasterisation (the picture is the same). Strokes are blended and write no
  /// depth unless `strokeDepth`: then their opaque part (the younger half) writes it too, as the
  /// other shapes do, so a volume drawn after them composites in front of them only.
  void draw(const CameraView& view, ParticleShape shape,
            const std::vector<ParticleInstance>& instances, float depthBias,
            const OcclusionTiles* occluders = nullptr, bool strokeDepth = false);

 private:
  static constexpr int kShapeCount = 5;
  std::array<std::unique_ptr<GlProgram>, 2 * kShapeCount> programs_;  ///< per shape, then with occlusion
  GLuint vao_ = 0, instances_ = 0;
  size_t capacity_ = 0;  ///< bytes allocated for instances
};

}  // namespace kinvis
