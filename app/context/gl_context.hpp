#pragma once
// The only place that makes OpenGL contexts: an offscreen one (EGL device/surfaceless or OSMesa)
// for headless screenshots and tests, and a GLFW window (glfw_window.hpp) for `prism3d view`.
// Making a context current also (re)loads glad's function pointers for it.
#include <memory>
#include <string>

namespace prism3d::app {

enum class Backend { kAuto, kWindow, kEgl, kOsmesa };
// "auto" | "window" | "egl" | "osmesa"; throws prism3d::Error naming the flag otherwise.
Backend parse_backend(const std::string& name);
const char* to_string(Backend b);

class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  // Makes this context current on the calling thread and loads glad for it.
  virtual void make_current() = 0;
  // e.g. "egl device 0 (NVIDIA ...)", "osmesa"; plus GL_RENDERER / GL_VERSION once current.
  virtual std::string description() const = 0;
  Backend backend() const { return backend_; }

 protected:
  explicit OffscreenContext(Backend b) : backend_(b) {}

 private:
  Backend backend_;
};

// kEgl: devices via EGL_EXT_device_enumeration, a hardware device (without
// EGL_MESA_device_software) first, then Mesa's, then the surfaceless platform.
// kOsmesa: OSMesa core profile. kAuto: EGL, then OSMesa. Throws prism3d::Error when none works.
// The context is current when this returns.
std::unique_ptr<OffscreenContext> create_offscreen_context(Backend backend);

std::unique_ptr<OffscreenContext> create_egl_context();
std::unique_ptr<OffscreenContext> create_osmesa_context();

// "GL_RENDERER | GL_VERSION" of the current context.
std::string current_gl_description();

}  // namespace prism3d::app
