#pragma once
// The only place that makes OpenGL contexts: an offscreen one (EGL device/surfaceless or OSMesa)
// for headless screenshots and tests, and a GLFW window (glfw_window.hpp) for `prism3d view`.
// Making a context current also (re)loads glad's function pointers for it.
#include <memory>
#include <string>

#include "core/common/enum_names.hpp"

namespace prism3d::app {

// The GL context of view and screenshot (--backend).
enum class Backend { kAuto, kWindow, kEgl, kOsmesa };
PRISM3D_ENUM_NAMES(Backend, {Backend::kAuto, "auto"}, {Backend::kWindow, "window"}, {Backend::kEgl, "egl"},
                   {Backend::kOsmesa, "osmesa"})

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
