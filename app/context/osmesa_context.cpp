// OSMesa: Mesa's software renderer without any display, core profile.
#include <glad/gl.h>  // first: its guard keeps GL/gl.h (pulled by osmesa.h) out
#include <GL/osmesa.h>

#include <vector>

#include "app/context/gl_context.hpp"
#include "core/common/error.hpp"

namespace prism3d::app {
namespace {

class OsmesaContext : public OffscreenContext {
 public:
  explicit OsmesaContext(OSMesaContext ctx) : OffscreenContext(Backend::kOsmesa), ctx_(ctx), buffer_(16 * 16 * 4) {}
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  void make_current() override {
    // The default framebuffer is never drawn to (we render into FBOs), so a tiny buffer suffices.
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw Error("osmesa: OSMesaMakeCurrent failed");
    if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(OSMesaGetProcAddress)))
      throw Error("osmesa: could not load OpenGL functions");
  }
  std::string description() const override { return "osmesa"; }

 private:
  OSMesaContext ctx_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<OffscreenContext> create_osmesa_context() {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) throw Error("osmesa: could not create a GL 3.3 core context");
  auto c = std::make_unique<OsmesaContext>(ctx);
  c->make_current();
  return c;
}

}  // namespace prism3d::app
