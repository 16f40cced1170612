#pragma once
// A window with an OpenGL 4.5 core context through GLFW, for the interactive viewer. The passes
// (SceneRenderer) draw into its default framebuffer exactly as they draw into the batch FBO.
#include <string>

struct GLFWwindow;

namespace kinvis {

struct Image;

/// Owns GLFW (initialised once per process) and one window with a current GL 4.5 core context.
class WindowContext {
 public:
  /// Opens a width x height window titled `title` and makes its context current on this thread.
  /// vsync: swap interval 1 (else 0, as fast as possible). Throws InputError("display", ...)
  /// when there is no display to open a window on, or no OpenGL 4.5 for it.
  WindowContext(int width, int height, const std::string& title, bool vsync);
  ~WindowContext();
  WindowContext(const WindowContext&) = delete;
  WindowContext& operator=(const WindowContext&) = delete;

  /// Throws the same InputError as the constructor when no display is named in the environment
  /// (cheap: lets a program fail before loading its data).
  static void requireDisplay();
  /// The GLFW window (for input callbacks and the UI backend).
  GLFWwindow* window() const { return window_; }
  /// Whether the user asked to close the window (or requestClose() was called).
  bool shouldClose() const;
  /// Asks the main loop to end.
  void requestClose();
  /// Framebuffer size in pixels (differs from the window size on high-DPI screens).
  void framebufferSize(int& width, int& height) const;
  /// Reads the top-left width x height pixels of the back buffer (call before swapBuffers).
  void readBackBuffer(Image& image, int width, int height) const;
  /// Shows the frame drawn into the back buffer.
  void swapBuffers();
  /// Handles pending window and input events without waiting.
  void pollEvents();
  /// GL_RENDERER of the context.
  std::string renderer() const;

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace kinvis
