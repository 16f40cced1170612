#pragma once
// The farthest depth of what is drawn, per tile of 8 x 8 pixels: a particle nearer to the eye
// than nothing in the tiles its sprite covers is hidden there entirely, so the particle pass can
// drop it before the rasteriser sees it (the picture is the same; software rasterisers pay per
// triangle, hidden or not).
#include <epoxy/gl.h>

#include <memory>

#include "kinvis/render/framebuffer.hpp"
#include "kinvis/render/gl_program.hpp"

namespace kinvis {

/// Tiles of the depth buffer bound for drawing; needs a current OpenGL 4.5 context.
class OcclusionTiles {
 public:
  static constexpr int kTile = 8;  ///< pixels per tile edge

  OcclusionTiles();
  ~OcclusionTiles();
  OcclusionTiles(const OcclusionTiles&) = delete;
  OcclusionTiles& operator=(const OcclusionTiles&) = delete;

  /// Reduces the bound draw framebuffer's depth (width x height pixels, window depth in [0, 1])
  /// to the maximum of each tile, for texture(): the result is ready for the next draw.
  void build(int width, int height);
  /// R32F texture, ceil(width / kTile) x ceil(height / kTile): the farthest depth in each tile.
  GLuint texture() const { return tiles_; }

 private:
  std::unique_ptr<GlProgram> reduce_;
  DepthCopy depth_;
  GLuint tiles_ = 0;
  int tilesW_ = 0, tilesH_ = 0;
};

}  // namespace kinvis
