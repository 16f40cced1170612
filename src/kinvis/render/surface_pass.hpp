#pragma once
// Surface pass: the mesh shaded conventionally (Blinn-Phong, two-sided, optional Gooch warm/cool),
// under the particles. The mesh is uploaded once; each frame only sets uniforms.
#include <epoxy/gl.h>

#include <memory>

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

/// Draws one TriMesh; needs a current OpenGL 4.5 context for its whole life.
class SurfacePass {
 public:
  /// Uploads positions, area-weighted vertex normals and triangles to GPU buffers.
  explicit SurfacePass(const TriMesh& mesh);
  ~SurfacePass();
  SurfacePass(const SurfacePass&) = delete;
  SurfacePass& operator=(const SurfacePass&) = delete;

  /// Draws the mesh with depth test and depth writes into the bound framebuffer.
  void draw(const CameraView& view, const SurfaceStyle& style) const;
  /// Number of triangles uploaded.
  int triangleCount() const { return indexCount_ / 3; }

 private:
  std::unique_ptr<GlProgram> program_;
  GLuint vao_ = 0, vbo_ = 0, ibo_ = 0;
  int indexCount_ = 0;
};

}  // namespace kinvis
