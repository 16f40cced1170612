#include "kinvis/render/framebuffer.hpp"

#include <cstring>

#include "kinvis/core/error.hpp"

namespace kinvis {

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width < 1 || height < 1 || width > maxSize || height > maxSize)
    throw InputError("--size", "", "image size " + std::to_string(width) + "x" +
                                       std::to_string(height) + " is outside 1.." +
                                       std::to_string(maxSize) + " pixels");
  glCreateFramebuffers(1, &fbo_);
  glCreateRenderbuffers(1, &color_);
  glNamedRenderbufferStorage(color_, GL_RGBA8, width, height);
  glCreateRenderbuffers(1, &depth_);
  glNamedRenderbufferStorage(depth_, GL_DEPTH_COMPONENT24, width, height);
  glNamedFramebufferRenderbuffer(fbo_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_);
  glNamedFramebufferRenderbuffer(fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  KINVIS_CHECK(glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE,
               "framebuffer incomplete");
}

Framebuffer::~Framebuffer() {
  glDeleteFramebuffers(1, &fbo_);
  glDeleteRenderbuffers(1, &color_);
  glDeleteRenderbuffers(1, &depth_);
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
}

void Framebuffer::read(Image& image) const {
  image.width = width_;
  image.height = height_;
  const size_t w = size_t(width_), h = size_t(height_);
  image.rgb.resize(w * h * 3);
  rows_.resize(w * h * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // RGBA matches the attachment, so the driver copies rows as they are (asking for RGB sends
  // Mesa through its per-pixel conversion path); dropping alpha and flipping is one cheap loop.
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rows_.data());
  for (size_t y = 0; y < h; ++y) {
    const uint8_t* src = &rows_[(h - 1 - y) * w * 4];
    uint8_t* dst = &image.rgb[y * w * 3];
    for (size_t x = 0; x < w; ++x) dst[3 * x] = src[4 * x], dst[3 * x + 1] = src[4 * x + 1], dst[3 * x + 2] = src[4 * x + 2];
  }
}

}  // namespace kinvis
