#pragma once
// An offscreen render target with colour and depth, read back for the sinks.
#include <epoxy/gl.h>

#include "kinvis/render/image.hpp"

namespace kinvis {

/// Framebuffer object: RGBA8 colour + 24-bit depth, width x height pixels.
class Framebuffer {
 public:
  /// Allocates the attachments; throws ParameterError("size", ...) for sizes GL cannot hold.
  Framebuffer(int width, int height);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  /// Binds it for drawing and sets the viewport to the whole target.
  void bind() const;
  /// Reads the colour attachment into `image` (top row first: GL's rows are bottom-up).
  void read(Image& image) const;
  /// Width in pixels.
  int width() const { return width_; }
  /// Height in pixels.
  int height() const { return height_; }

 private:
  int width_, height_;
  GLuint fbo_ = 0, color_ = 0, depth_ = 0;
  mutable std::vector<uint8_t> rows_;
};

/// A depth texture that copies the bound draw framebuffer's depth, for shaders to read (the ray
/// caster stops its rays there; occlusion tiles reduce it).
class DepthCopy {
 public:
  DepthCopy() = default;
  ~DepthCopy();
  DepthCopy(const DepthCopy&) = delete;
  DepthCopy& operator=(const DepthCopy&) = delete;

  /// Copies width x height pixels of depth from the bound draw framebuffer (reallocating when the
  /// size changes).
  void copyFromBound(int width, int height);
  /// GL_DEPTH_COMPONENT24 texture, nearest filtering.
  GLuint texture() const { return texture_; }

 private:
  GLuint texture_ = 0, fbo_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace kinvis
