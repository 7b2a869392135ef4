// `prism3d view`: the studio in a GLFW window (or, with --backend egl|osmesa, N headless frames).
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "app/command.hpp"
#include "app/context/gl_context.hpp"
#include "app/context/glfw_window.hpp"
#include "app/context/open_scene.hpp"
#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "ui/headless.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/studio.hpp"

#include <glad/gl.h>

namespace prism3d::app {
namespace {

int run_window(const std::string& in, int w, int h, int frames, const std::string& shot) {
  GlfwWindow window("PRISM3D Studio", w, h);
  auto source = open_scene_source(in);
  ui::ImGuiLayer layer;
  window.init_imgui();
  ui::Studio studio(source);
  std::printf("studio: %s\n", window.description().c_str());
  for (int f = 0; !window.should_close(); ++f) {
    window.begin_frame();
    layer.begin_frame();
    studio.frame();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const int fw = window.framebuffer_width(), fh = window.framebuffer_height();
    layer.end_frame(fw, fh);
    if (frames > 0 && f + 1 >= frames) {
      if (!shot.empty()) {  // the back buffer before the swap: deterministic, no X tools needed
        std::vector<unsigned char> px(size_t(fw) * fh * 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
        std::vector<unsigned char> flipped(px.size());
        for (int y = 0; y < fh; ++y)
          std::copy_n(&px[size_t(fh - 1 - y) * fw * 4], size_t(fw) * 4, &flipped[size_t(y) * fw * 4]);
        io::write_image(shot, ui::image_from_rgba8(flipped, fw, fh));
        std::printf("wrote %s\n", shot.c_str());
      }
      window.request_close();
    }
    window.swap();
  }
  window.shutdown_imgui();
  return 0;
}

int run_view(Args& a) {
  const std::string in = a.positionals().empty() ? "" : a.positional(0, "SCENE, RUN or PLY");
  std::string backend_name = a.get_or("backend", "auto");
  const auto [w, h] = parse_size(a.get_or("size", "1280x800"));
  const int frames = a.get_int("frames", 0);
  const std::string shot = a.get_or("screenshot", "");
  a.finish();
  Backend backend = parse_backend(backend_name);
  if (backend == Backend::kAuto) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((display && *display) || (wayland && *wayland)) {
      backend = Backend::kWindow;
    } else {
      std::fprintf(stderr, "view: no display (DISPLAY unset); rendering headless frames instead "
                           "(use `prism3d screenshot ... --panel studio` for a picture)\n");
    }
  }
  if (backend == Backend::kWindow) return run_window(in, w, h, frames, shot);

  auto context = create_offscreen_context(backend);
  context->make_current();
  auto source = open_scene_source(in);
  const int n = frames > 0 ? frames : 3;
  const auto t0 = std::chrono::steady_clock::now();
  const io::Image img = ui::render_studio_image(source, w, h, n);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("studio: %d headless frames on %s in %.2f s\n", n, context->description().c_str(), s);
  if (!shot.empty()) io::write_image(shot, img);
  return 0;
}

}  // namespace

// Registered directly: PRISM3D_COMMAND({...}) expands to Command{{...}}, which does not compile.
const CommandRegistrar kViewCommand(Command{"view", "the studio (GUI): a scene folder, a finished run or any 3DGS PLY",
                 "usage: prism3d view [SCENE|RUN|PLY] [--backend window|egl|osmesa|auto] [--size WxH]\n"
                 "         [--frames N] [--screenshot PNG]\n"
                 "  window: a GLFW window (GL 3.3 core); auto picks it when DISPLAY is set.\n"
                 "  --frames N closes after N frames (with --screenshot: saves the last one).\n"
                 "  egl|osmesa: renders N headless studio frames (a smoke test).",
                 run_view});

}  // namespace prism3d::app
