#include "kinvis/render/window_context.hpp"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/render/image.hpp"

namespace kinvis {

namespace {
// GLFW reports errors through a callback; keep the last one for the exception text.
std::string& lastGlfwError() {
  static std::string message;
  return message;
}
void onGlfwError(int, const char* description) {
  lastGlfwError() = description ? description : "";
}

const char* kBatchHint =
    "for output without a window use `kinvis render INPUT -o OUT.mp4` (or .png)";
}  // namespace

void WindowContext::requireDisplay() {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland))
    throw InputError(
        "display", "",
        std::string("no display to open a window on (DISPLAY is not set); ") + kBatchHint);
}

WindowContext::WindowContext(int width, int height, const std::string& title, bool vsync) {
  glfwSetErrorCallback(onGlfwError);
  requireDisplay();
  if (!glfwInit())
    throw InputError("display", "",
                     "cannot open a window (" + lastGlfwError() + "); " + kBatchHint);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);  // Mesa 22.3 refuses 4.6 on llvmpipe
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = lastGlfwError();
    glfwTerminate();
    throw InputError("display", "",
                     "cannot open an OpenGL 4.5 core window (" + why + "); " + kBatchHint);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(vsync ? 1 : 0);
}

WindowContext::~WindowContext() {
  // GLFW stays initialised until the process ends, as the EGL display does (egl_context.cpp):
  // glfwTerminate would unload the GL driver, which then loses allocations of its own.
  if (window_) glfwDestroyWindow(window_);
}

bool WindowContext::shouldClose() const {
  return glfwWindowShouldClose(window_);
}

void WindowContext::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}

void WindowContext::framebufferSize(int& width, int& height) const {
  glfwGetFramebufferSize(window_, &width, &height);
}

void WindowContext::readBackBuffer(Image& image, int width, int height) const {
  int fbWidth = 0, fbHeight = 0;
  framebufferSize(fbWidth, fbHeight);
  image.width = width;
  image.height = height;
  const size_t row = size_t(width) * 3;
  std::vector<uint8_t> rows(row * size_t(height));
  image.rgb.resize(rows.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, fbHeight - height, width, height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < height; ++y)  // GL rows run bottom-up, images top-down
    std::memcpy(&image.rgb[size_t(y) * row], &rows[size_t(height - 1 - y) * row], row);
}

void WindowContext::swapBuffers() {
  glfwSwapBuffers(window_);
}

void WindowContext::pollEvents() {
  glfwPollEvents();
}

std::string WindowContext::renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

}  // namespace kinvis
