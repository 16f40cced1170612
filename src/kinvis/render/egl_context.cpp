#include "kinvis/render/egl_context.hpp"

#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <vector>

#include "kinvis/core/error.hpp"
#include "kinvis/core/log.hpp"

namespace kinvis {

namespace {
const char* kInstall =
    "install an EGL driver with OpenGL 4.5 (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri)";

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t len = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + len, name))
    if ((p == list || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return true;
  return false;
}

// Candidate displays in order: Mesa's surfaceless platform, then each EGL device.
std::vector<EGLDisplay> candidateDisplays() {
  std::vector<EGLDisplay> displays;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(client, "EGL_EXT_platform_base")) return displays;
  // libepoxy's core eglGetPlatformDisplay aborts before a display exists: use the EXT entry.
  if (hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                            nullptr);
    if (d != EGL_NO_DISPLAY) displays.push_back(d);
  }
  if (hasExtension(client, "EGL_EXT_platform_device") &&
      hasExtension(client, "EGL_EXT_device_enumeration")) {
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (eglQueryDevicesEXT(16, devices, &count))
      for (EGLint k = 0; k < count; ++k) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr);
        if (d != EGL_NO_DISPLAY) displays.push_back(d);
      }
  }
  return displays;
}

EGLContext createContext(EGLDisplay display) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return EGL_NO_CONTEXT;
  if (!eglBindAPI(EGL_OPENGL_API)) return EGL_NO_CONTEXT;
  const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint numConfigs = 0;
  eglChooseConfig(display, configAttribs, &config, 1, &numConfigs);
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  if (numConfigs < 1 && !hasExtension(ext, "EGL_KHR_no_config_context")) return EGL_NO_CONTEXT;
  // 4.5 core: Mesa 22.3 refuses 4.6 on llvmpipe.
  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                   EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, numConfigs >= 1 ? config : EGL_NO_CONFIG_KHR,
                                        EGL_NO_CONTEXT, contextAttribs);
  if (context == EGL_NO_CONTEXT) return EGL_NO_CONTEXT;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    return EGL_NO_CONTEXT;
  }
  return context;
}
}  // namespace

EglContext::EglContext() {
  // libepoxy aborts the process when libEGL is missing; check first so the user gets one line.
  // The handle stays open: libepoxy loads the same library next, and unloading it here would
  // throw away what its constructors allocated (LeakSanitizer reports that as a leak).
  static void* const lib = dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL);
  if (!lib) throw InputError("OpenGL", "", std::string("no libEGL.so.1 found; ") + kInstall);
  for (EGLDisplay display : candidateDisplays()) {
    EGLContext context = createContext(display);
    if (context != EGL_NO_CONTEXT) {
      display_ = display;
      context_ = context;
      log::debug("OpenGL: " + renderer());
      return;
    }
    eglTerminate(display);
  }
  throw InputError("OpenGL", "", std::string("no headless OpenGL 4.5 core context; ") + kInstall);
}

EglContext::~EglContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // The display stays initialised until the process ends (the next context reuses it):
  // eglTerminate would unload Mesa's driver, which then loses allocations of its own.
}

void EglContext::makeCurrent() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
}

void EglContext::release() { eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }

std::string EglContext::renderer() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "unknown";
}

}  // namespace kinvis
