#include "app/context/gl_context.hpp"

#include <glad/gl.h>

#include "core/common/error.hpp"

namespace prism3d::app {

std::string current_gl_description() {
  auto str = [](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(glGetString(e));
    return std::string(s ? s : "?");
  };
  return str(GL_RENDERER) + " | " + str(GL_VERSION);
}

std::unique_ptr<OffscreenContext> create_offscreen_context(Backend backend) {
  switch (backend) {
    case Backend::kEgl: return create_egl_context();
    case Backend::kOsmesa: return create_osmesa_context();
    case Backend::kAuto: {
      try {
        return create_egl_context();
      } catch (const Error& egl_error) {
        try {
          return create_osmesa_context();
        } catch (const Error& osmesa_error) {
          throw Error(std::string("no offscreen OpenGL context: ") + egl_error.what() + "; " + osmesa_error.what());
        }
      }
    }
    case Backend::kWindow: break;
  }
  throw Error("--backend window needs a display; use egl, osmesa or auto for offscreen rendering");
}

}  // namespace prism3d::app
