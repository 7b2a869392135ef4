// EGL offscreen contexts without any window system: device platform first, surfaceless after.
#include <glad/gl.h>
// No X11 types: they would drag Xlib macros (None, Bool, Status) into our code.
#define EGL_NO_X11
#define MESA_EGL_NO_X11_HEADERS
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>

#include <cstring>
#include <string>
#include <vector>

#include "app/context/gl_context.hpp"
#include "core/common/error.hpp"

namespace prism3d::app {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_string() {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", eglGetError());
  return buf;
}

class EglContext : public OffscreenContext {
 public:
  EglContext(EGLDisplay dpy, EGLContext ctx, EGLSurface surface, std::string where)
      : OffscreenContext(Backend::kEgl), dpy_(dpy), ctx_(ctx), surface_(surface), where_(std::move(where)) {}
  ~EglContext() override {
    eglMakeCurrent(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(dpy_, surface_);
    eglDestroyContext(dpy_, ctx_);
    eglTerminate(dpy_);
  }
  void make_current() override {
    if (!eglMakeCurrent(dpy_, surface_, surface_, ctx_))
      throw Error("egl: eglMakeCurrent failed (" + egl_error_string() + ")");
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(eglGetProcAddress)))
      throw Error("egl: could not load OpenGL functions");
  }
  std::string description() const override { return "egl " + where_; }

 private:
  EGLDisplay dpy_;
  EGLContext ctx_;
  EGLSurface surface_;
  std::string where_;
};

// Initialises `dpy` and makes a GL 3.3 core context on it; nullptr (and a reason) on failure.
std::unique_ptr<OffscreenContext> try_display(EGLDisplay dpy, const std::string& where, std::string& why) {
  if (dpy == EGL_NO_DISPLAY) {
    why += where + ": no display; ";
    return nullptr;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    why += where + ": eglInitialize " + egl_error_string() + "; ";
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why += where + ": no desktop OpenGL; ";
    eglTerminate(dpy);
    return nullptr;
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                   EGL_PBUFFER_BIT,
                                   EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_ALPHA_SIZE,
                                   8,
                                   EGL_DEPTH_SIZE,
                                   24,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &n) || n < 1) {
    why += where + ": no RGBA8/D24 pbuffer config; ";
    eglTerminate(dpy);
    return nullptr;
  }
  const EGLint ctx_attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
  if (ctx == EGL_NO_CONTEXT) {
    why += where + ": eglCreateContext " + egl_error_string() + "; ";
    eglTerminate(dpy);
    return nullptr;
  }
  // We always render into our own FBOs; a 1x1 pbuffer only where surfaceless is not offered.
  EGLSurface surface = EGL_NO_SURFACE;
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    const EGLint pb[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
    surface = eglCreatePbufferSurface(dpy, config, pb);
    if (surface == EGL_NO_SURFACE) {
      why += where + ": neither surfaceless nor pbuffer; ";
      eglDestroyContext(dpy, ctx);
      eglTerminate(dpy);
      return nullptr;
    }
  }
  auto context = std::make_unique<EglContext>(dpy, ctx, surface, where);
  try {
    context->make_current();
  } catch (const Error& e) {
    why += where + ": " + e.what() + "; ";
    return nullptr;
  }
  return context;
}

}  // namespace

std::unique_ptr<OffscreenContext> create_egl_context() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) throw Error("egl: eglGetPlatformDisplayEXT is not available");
  std::string why;

  if (has_extension(client, "EGL_EXT_device_enumeration") && has_extension(client, "EGL_EXT_platform_device")) {
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto query_device_string =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    EGLint count = 0;
    if (query_devices && query_devices(0, nullptr, &count) && count > 0) {
      std::vector<EGLDeviceEXT> devices(count);
      query_devices(count, devices.data(), &count);
      std::vector<int> order;  // hardware devices first, software (llvmpipe) after
      for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < count; ++i) {
          const char* ext = query_device_string ? query_device_string(devices[i], EGL_EXTENSIONS) : nullptr;
          const bool software = has_extension(ext, "EGL_MESA_device_software");
          if (software == (pass == 1)) order.push_back(i);
        }
      for (int i : order) {
        EGLDisplay dpy = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (auto c = try_display(dpy, "device " + std::to_string(i), why)) return c;
      }
    }
  }
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (auto c = try_display(dpy, "surfaceless", why)) return c;
  }
  throw Error("egl: no usable display (" + why + ")");
}

}  // namespace prism3d::app
