#include "kinvis/render/occlusion_tiles.hpp"

#include <string>

namespace kinvis {

namespace {
const char* kReduce = R"(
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
  reduce_ = std::make_unique<GlProgram>(
      "occlusion tiles", (glslHeader({{"TILE", std::to_string(kTile)}}) + kReduce).c_str());
}

OcclusionTiles::~OcclusionTiles() {
  if (tiles_) glDeleteTextures(1, &tiles_);
}

void OcclusionTiles::build(int width, int height) {
  const int tw = (width + kTile - 1) / kTile, th = (height + kTile - 1) / kTile;
  if (!tiles_ || tw != tilesW_ || th != tilesH_) {
    if (tiles_) glDeleteTextures(1, &tiles_);
    glCreateTextures(GL_TEXTURE_2D, 1, &tiles_);
    glTextureStorage2D(tiles_, 1, GL_R32F, tw, th);
    glTextureParameteri(tiles_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tiles_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    tilesW_ = tw, tilesH_ = th;
  }
  depth_.copyFromBound(width, height);
  reduce_->use();
  glBindTextureUnit(0, depth_.texture());
  glBindImageTexture(0, tiles_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32F);
  glDispatchCompute(GLuint((tw + 7) / 8), GLuint((th + 7) / 8), 1);
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT);
}

}  // namespace kinvis
