#pragma once
// A static R8 texture in atlas space on the GPU (the oriented texture of Sec. VIII), mipmapped a
// few levels only: an atlas gutter holds a few texels, so deeper levels would mix charts.
#include <epoxy/gl.h>

#include <cstdint>
#include <vector>

namespace kinvis {

/// Owns one GL_TEXTURE_2D (R8, linear mipmapped, clamped); needs a current OpenGL 4.5 context.
class SurfaceTextureGl {
 public:
  /// Uploads `texels` (size*size bytes, row-major, row j = texel row j) and builds the mipmaps.
  SurfaceTextureGl(const std::vector<uint8_t>& texels, int size);
  ~SurfaceTextureGl();
  SurfaceTextureGl(const SurfaceTextureGl&) = delete;
  SurfaceTextureGl& operator=(const SurfaceTextureGl&) = delete;
  /// The texture name.
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

}  // namespace kinvis
