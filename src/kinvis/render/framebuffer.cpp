#include "kinvis/render/framebuffer.hpp"

#include <cstring>

#include "kinvis/core/error.hpp"

namespace kinvis {

Framebuffer::Framebuffer(int width, int height) : width_(width), height_(height) {
  GLint maxSize = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width < 1 || height < 1 || width > maxSize || height > maxSize)
    throw ParameterError("size", "", "image size " + std::to_string(width) + "x" +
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
  const size_t row = size_t(width_) * 3;
  image.rgb.resize(row * size_t(height_));
  rows_.resize(image.rgb.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rows_.data());
  for (int y = 0; y < height_; ++y)
    std::memcpy(&image.rgb[size_t(y) * row], &rows_[size_t(height_ - 1 - y) * row], row);
}

DepthCopy::~DepthCopy() {
  if (texture_) glDeleteTextures(1, &texture_);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
}

void DepthCopy::copyFromBound(int width, int height) {
  if (!texture_ || width != width_ || height != height_) {
    if (texture_) glDeleteTextures(1, &texture_);
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
    glTextureStorage2D(texture_, 1, GL_DEPTH_COMPONENT24, width, height);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateFramebuffers(1, &fbo_);
    glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, texture_, 0);
    width_ = width, height_ = height;
  }
  GLint bound = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  glBlitNamedFramebuffer(GLuint(bound), fbo_, 0, 0, width, height, 0, 0, width, height,
                         GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

}  // namespace kinvis
