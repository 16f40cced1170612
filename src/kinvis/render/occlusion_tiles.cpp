#include "kinvis/render/occlusion_tiles.hpp"

#include <string>

namespace kinvis {

namespace {
const char* kReduce = R"(#version 450 core
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_depth;
layout(r32f, binding = 0) writeonly uniform image2D u_tiles;
void main() {
  ivec2 tile = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(u_tiles);
  if (tile.x >= size.x || tile.y >= size.y) return;
  ivec2 pixels = textureSize(u_depth, 0);
  ivec2 lo = tile * TILE, hi = min(lo + TILE, pixels);
  float far = 0.0;
  for (int y = lo.y; y < hi.y; ++y)
    for (int x = lo.x; x < hi.x; ++x) far = max(far, texelFetch(u_depth, ivec2(x, y), 0).r);
  imageStore(u_tiles, tile, vec4(far));
}
)";
}  // namespace

OcclusionTiles::OcclusionTiles() {
  const std::string source = std::string(kReduce).insert(
      std::string(kReduce).find('\n') + 1, "#define TILE " + std::to_string(kTile) + "\n");
  reduce_ = std::make_unique<GlProgram>("occlusion tiles", source.c_str());
}

OcclusionTiles::~OcclusionTiles() {
  if (depth_) glDeleteTextures(1, &depth_);
  if (tiles_) glDeleteTextures(1, &tiles_);
  if (depthFbo_) glDeleteFramebuffers(1, &depthFbo_);
}

void OcclusionTiles::build(int width, int height) {
  const int tw = (width + kTile - 1) / kTile, th = (height + kTile - 1) / kTile;
  if (width != width_ || height != height_) {
    if (depth_) glDeleteTextures(1, &depth_);
    if (tiles_) glDeleteTextures(1, &tiles_);
    if (depthFbo_) glDeleteFramebuffers(1, &depthFbo_);
    glCreateTextures(GL_TEXTURE_2D, 1, &depth_);
    glTextureStorage2D(depth_, 1, GL_DEPTH_COMPONENT24, width, height);
    glTextureParameteri(depth_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(depth_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateFramebuffers(1, &depthFbo_);
    glNamedFramebufferTexture(depthFbo_, GL_DEPTH_ATTACHMENT, depth_, 0);
    glCreateTextures(GL_TEXTURE_2D, 1, &tiles_);
    glTextureStorage2D(tiles_, 1, GL_R32F, tw, th);
    glTextureParameteri(tiles_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tiles_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    width_ = width, height_ = height;
  }
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glBlitNamedFramebuffer(GLuint(target), depthFbo_, 0, 0, width, height, 0, 0, width, height,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  reduce_->use();
  glBindTextureUnit(0, depth_);
  glBindImageTexture(0, tiles_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
  glDispatchCompute(GLuint((tw + 7) / 8), GLuint((th + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
}

}  // namespace kinvis
