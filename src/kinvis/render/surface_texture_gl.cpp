#include "kinvis/render/surface_texture_gl.hpp"

#include "kinvis/core/error.hpp"

namespace kinvis {

SurfaceTextureGl::SurfaceTextureGl(const std::vector<uint8_t>& texels, int size) {
  KINVIS_CHECK(size > 0 && texels.size() == size_t(size) * size_t(size),
               "surface texture of the wrong size");
  int mips = 1;
  while ((size >> mips) >= 64 && mips < 3) ++mips;  // a 4-texel gutter lasts two levels
  glCreateTextures(GL_TEXTURE_2D, 1, &id_);
  glTextureStorage2D(id_, mips, GL_R8, size, size);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(id_, 0, 0, 0, size, size, GL_RED, GL_UNSIGNED_BYTE, texels.data());
  glGenerateTextureMipmap(id_);
  glTextureParameteri(id_, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTextureParameteri(id_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

SurfaceTextureGl::~SurfaceTextureGl() {
  if (id_) glDeleteTextures(1, &id_);
}

}  // namespace kinvis
