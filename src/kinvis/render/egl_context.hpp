#pragma once
// A headless OpenGL 4.5 core context through EGL (no window, no display server): Mesa llvmpipe on
// machines without a GPU, the GPU driver elsewhere. Used by batch rendering, tests and benchmarks;
// the viewer makes its own GLFW context and runs the same passes.
#include <string>

namespace kinvis {

/// Owns an EGL display and a current OpenGL 4.5 core context without any surface.
class EglContext {
 public:
  /// Creates the context and makes it current on this thread. Throws InputError("OpenGL", ...)
  /// with what to install when no EGL driver or no OpenGL 4.5 is available.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes the context current on the calling thread.
  void makeCurrent();
  /// Makes no context current on the calling thread, so that another thread may make this one
  /// current.
  void release();
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace kinvis
