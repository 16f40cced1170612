#pragma once
// Surface pass: the mesh shaded conventionally (Blinn-Phong, two-sided, optional Gooch warm/cool),
// under the particles. The mesh is uploaded once; each frame only sets uniforms. A closed mesh
// seen from outside is drawn with back faces culled (half the triangles for the rasteriser).
#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "kinvis/mesh/atlas.hpp"
#include "kinvis/mesh/tri_mesh.hpp"
#include "kinvis/render/camera.hpp"
#include "kinvis/render/gl_program.hpp"

namespace kinvis {

/// Material and shading of the surface.
struct SurfaceStyle {
  Vec3f color{0.70f, 0.72f, 0.76f};  ///< diffuse colour, linear RGB [0,1] (neutral grey)
  bool gooch = false;                ///< Gooch warm/cool tone shading instead of Blinn-Phong
  float ambient = 0.22f, diffuse = 0.72f, specular = 0.25f;
  float shininess = 40.0f;           ///< Blinn-Phong exponent
};

/// A baked particle texture sequence on the surface (Sec. V-A): a GL_TEXTURE_2D_ARRAY of R8
/// coverage layers in atlas space, owned by the caller; two layers are blended (density levels).
struct SurfaceParticleTexture {
  GLuint array = 0;         ///< the texture array; 0 = none
  int layerA = 0, layerB = 0;
  float blend = 0;          ///< 0 = layer A only, 1 = layer B only
  Vec3f color{1.0f, 0.55f, 0.10f};  ///< particle colour, lit with the surface's light
};

/// A static oriented texture on the surface (Sec. VIII, Fig. 17): a GL_TEXTURE_2D R8 in atlas
/// space, owned by the caller, that modulates the surface colour under the lighting, so the
/// shading stays and particles drawn later stay visible.
struct SurfaceOrientedTexture {
  GLuint texture = 0;     ///< 0 = none
  float strength = 1.0f;  ///< 0 = no effect; 1: colour *= 0.35 + 1.3 t (t = texel in [0,1], 128 = no change)
};

/// Draws one TriMesh; needs a current OpenGL 4.5 context for its whole life.
class SurfacePass {
 public:
  /// Uploads positions, area-weighted vertex normals and triangles to GPU buffers.
  explicit SurfacePass(const TriMesh& mesh);
  /// Uploads a mesh split along atlas seams, with its texture coordinates (for baked textures).
  explicit SurfacePass(const AtlasMesh& mesh);
  ~SurfacePass();
  SurfacePass(const SurfacePass&) = delete;
  SurfacePass& operator=(const SurfacePass&) = delete;

  /// Draws the mesh with depth test and depth writes into the bound framebuffer.
  /// `particles` (optional) lays a baked particle texture over the shading (needs an AtlasMesh).
  /// `texture` (optional) modulates the surface colour (needs an AtlasMesh).
  void draw(const CameraView& view, const SurfaceStyle& style,
            const SurfaceParticleTexture* particles = nullptr,
            const SurfaceOrientedTexture* texture = nullptr) const;
  /// Number of triangles uploaded.
  int triangleCount() const { return indexCount_ / 3; }
  /// Whether draw() culls back faces for this view: a closed mesh (findClosedSurface; its faces
  /// are uploaded wound outward) that neither the near nor the far plane cuts, so that no back
  /// face can be seen.
  bool cullsBackFaces(const CameraView& view) const;
  /// For particles on this mesh (normals from its own winding): +1 when their normals point out
  /// of the solid, -1 when in, as long as cullsBackFaces(view) holds, so the far side is hidden;
  /// otherwise 0 (ViewInfo::hiddenSide).
  float hiddenSideSign(const CameraView& view) const {
    return cullsBackFaces(view) ? float(outward_) : 0.f;
  }

  /// While on, draw() also counts the fragments the rasteriser made of the mesh, after back-face
  /// culling and before the depth test (an occlusion query over a second, invisible draw): that
  /// culling saved work. For tests and measurements; it costs a draw and a wait, so off by default.
  void setCountWork(bool on) { countWork_ = on; }
  /// Fragments the last draw() rasterised (0 unless counting was on then).
  uint64_t lastFragments() const { return lastFragments_; }

 private:
  void upload(const std::vector<Vec3f>& positions, const std::vector<Vec3f>& normals,
              const std::vector<Vec2f>& uv, const std::vector<std::array<int32_t, 3>>& triangles);

  /// The program for one combination of options, compiled on first use.
  const GlProgram& program(bool particles, bool oriented, bool gooch) const;

  mutable std::array<std::unique_ptr<GlProgram>, 8> programs_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  int indexCount_ = 0;
  bool closed_ = false;
  int outward_ = 0;  ///< closed: +1 every face wound outward, -1 every face inward, 0 mixed
  Box3 box_;
  bool countWork_ = false;
  mutable GLuint query_ = 0;
  mutable uint64_t lastFragments_ = 0;
};

}  // namespace kinvis
