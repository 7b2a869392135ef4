// `prism3d view`: the studio in a GLFW window (or, with --backend egl|osmesa, N headless frames).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>

#include "app/commands/commands.hpp"
#include "app/commands/init_options.hpp"
#include "app/commands/train_options.hpp"
#include "app/context/gl_context.hpp"
#include "app/context/glfw_window.hpp"
#include "app/context/window_settings.hpp"
#include "app/context/open_scene.hpp"
#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "ui/frame_stats.hpp"
#include "ui/headless.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/studio.hpp"

#include <glad/gl.h>

namespace prism3d::app {
namespace {

// `--state-log FILE`: one line per change of what a scripted test checks, flushed at once:
//   rect NAME X Y W H                       where a control was drawn (window pixels)
//   state S iteration I image K u U playing P selected N
class StateLog {
 public:
  explicit StateLog(const std::string& path) {
    if (path.empty()) return;
    out_.open(path, std::ios::trunc);
    if (!out_) throw Error(path + ": cannot write the state log");
  }
  void frame(const train::Snapshot& snap, const ui::StudioState& st) {
    if (!out_.is_open()) return;
    bool wrote = false;
    for (const auto& [name, r] : st.widget_rects) {
      auto it = rects_.find(name);
      if (it != rects_.end() && it->second == r) continue;
      rects_[name] = r;
      out_ << "rect " << name << ' ' << r.x << ' ' << r.y << ' ' << r.w << ' ' << r.h << '\n';
      wrote = true;
    }
    if (wrote) out_.flush();
    size_t selected = 0;
    for (auto v : st.selected) selected += v;
    char line[192];
    std::snprintf(line, sizeof line, "state %s iteration %d image %d u %.3f playing %d selected %zu",
                  train::to_string(snap.state), snap.iteration, st.selected_image, st.u, int(st.playing), selected);
    // The iteration alone changes every few frames while training: log it only with a change
    // of something else, so the file stays small.
    char key[128];
    std::snprintf(key, sizeof key, "%s %d %.3f %d %zu", train::to_string(snap.state), st.selected_image, st.u,
                  int(st.playing), selected);
    if (key != last_) {
      last_ = key;
      out_ << line << std::endl;
    }
  }

 private:
  std::ofstream out_;
  std::map<std::string, ui::WidgetRect> rects_;
  std::string last_;
};

struct WindowOptions {
  std::optional<WindowSize> size;  // --size; otherwise the remembered size fitted to the screen
  float ui_scale = 0;              // --ui-scale; 0: the window's content scale
  int frames = 0;
  std::string screenshot, state_log;
  bool start = false, frame_stats = false;
  double viewport_budget_ms = 40;
};

int run_window(const std::string& in, const train::TrainConfig& tc, const WindowOptions& o) {
  // Without --size: the size the studio had when it was last closed, fitted to this screen.
  const std::filesystem::path settings = o.size ? std::filesystem::path() : studio_settings_path();
  GlfwWindow window("PRISM3D Studio", o.size, read_window_size(settings));
  auto source = open_scene_source(in, &tc);
  ui::ImGuiLayer layer;
  layer.set_scale(o.ui_scale > 0 ? o.ui_scale : window.content_scale());
  window.init_imgui();
  ui::Studio studio(source);
  StateLog log(o.state_log);
  std::printf("studio: %s\n", window.description().c_str());
  std::fflush(stdout);
  // --start: as soon as the trainer is ready (loading the scene may take longer than a frame).
  bool start_pending = o.start;
  studio.viewport().set_timed(o.frame_stats);
  // A window screenshot must not depend on how fast the frames before it were.
  studio.viewport().set_adaptive(o.screenshot.empty() ? o.viewport_budget_ms : 0.0);
  std::vector<double> frame_ms, viewport_ms;
  size_t gaussians_lo = ~size_t(0), gaussians_hi = 0;
  double scale_lo = 1.0;
  auto last = std::chrono::steady_clock::now();
  for (int f = 0; !window.should_close(); ++f) {
    if (start_pending && source->can_start()) source->start(), start_pending = false;
    window.begin_frame();
    layer.begin_frame();
    studio.frame();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const int fw = window.framebuffer_width(), fh = window.framebuffer_height();
    layer.end_frame(fw, fh);
    const auto snap = source->snapshot();
    log.frame(*snap, studio.state());
    if (studio.state().quit_requested) window.request_close();
    if (o.frames > 0 && f + 1 >= o.frames) {
      if (!o.screenshot.empty()) {  // the back buffer before the swap: deterministic, no X tools needed
        std::vector<unsigned char> px(size_t(fw) * fh * 4);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
        std::vector<unsigned char> flipped(px.size());
        for (int y = 0; y < fh; ++y)
          std::copy_n(&px[size_t(fh - 1 - y) * fw * 4], size_t(fw) * 4, &flipped[size_t(y) * fw * 4]);
        io::write_image(o.screenshot, ui::image_from_rgba8(flipped, fw, fh));
        std::printf("wrote %s\n", o.screenshot.c_str());
      }
      window.request_close();
    }
    window.swap();
    // Frame time = start of one frame to the next (events, ImGui, viewport, strip, swap).
    const auto now = std::chrono::steady_clock::now();
    if (o.frame_stats && snap->state == train::TrainerState::kRunning && f > 0) {
      frame_ms.push_back(std::chrono::duration<double, std::milli>(now - last).count());
      viewport_ms.push_back(studio.viewport().last_render_ms());
      scale_lo = std::min(scale_lo, studio.viewport().render_scale());
      const size_t n = snap->gaussians ? snap->gaussians->size() : 0;
      gaussians_lo = std::min(gaussians_lo, n);
      gaussians_hi = std::max(gaussians_hi, n);
    }
    last = now;
  }
  if (o.frame_stats) {
    if (frame_ms.empty()) {
      std::printf("frame stats: no frames were drawn while training ran (press Start or pass --start)\n");
    } else {
      std::printf("frame time while training, window %dx%d: %s\n", window.size().width, window.size().height,
                  ui::describe(ui::summarize_frame_times(frame_ms)).c_str());
      std::printf("frame time while training, viewport %dx%d: %s; %zu..%zu Gaussians; resolution scale >= %.2f\n",
                  studio.viewport().width(), studio.viewport().height(),
                  ui::describe(ui::summarize_frame_times(viewport_ms)).c_str(), gaussians_lo, gaussians_hi, scale_lo);
    }
  }
  if (!settings.empty()) {
    try {
      write_window_size(settings, window.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "studio: the window size is not remembered: %s\n", e.what());
    }
  }
  window.shutdown_imgui();
  return 0;
}

int run_view(Args& a) {
  const std::string in = a.positionals().empty() ? "" : a.positional(0, "SCENE, RUN or PLY");
  Backend backend = a.get_choice("backend", Backend::kAuto);
  const auto size_text = a.get("size");
  const auto [w, h] = parse_size(size_text.value_or("1280x800"));
  const int frames = a.get_int("frames", 0);
  const std::string shot = a.get_or("screenshot", "");
  const double ui_scale = a.get_double("ui-scale", 0);
  if (ui_scale < 0 || ui_scale > 4) throw UsageError("--ui-scale: expected 0 (the screen's) or 0.5..4");
  WindowOptions wo;
  if (size_text) wo.size = WindowSize{w, h};
  wo.ui_scale = float(ui_scale);
  wo.frames = frames;
  wo.screenshot = shot;
  wo.state_log = a.get_or("state-log", "");
  wo.start = a.flag("start");
  wo.frame_stats = a.flag("frame-stats");
  wo.viewport_budget_ms = a.get_double("viewport-budget", 40.0);
  train::TrainConfig tc = parse_train_options(a, train::TrainConfig{}, {"backend"});
  add_training_init_options(a, tc, false);
  a.finish();
  if (backend == Backend::kAuto) {
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((display && *display) || (wayland && *wayland)) {
      backend = Backend::kWindow;
    } else {
      std::fprintf(stderr,
                   "view: no display (DISPLAY unset); rendering headless frames instead "
                   "(use `prism3d screenshot ... --panel studio` for a picture)\n");
    }
  }
  if (backend == Backend::kWindow) return run_window(in, tc, wo);

  auto context = create_offscreen_context(backend);
  context->make_current();
  auto source = open_scene_source(in, &tc);
  const int n = frames > 0 ? frames : 3;
  const auto t0 = std::chrono::steady_clock::now();
  const io::Image img = ui::render_studio_image(source, w, h, n, -1, 0.5f, ui_scale > 0 ? float(ui_scale) : 1.0f);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("studio: %d headless frames on %s in %.2f s\n", n, context->description().c_str(), s);
  if (!shot.empty()) io::write_image(shot, img);
  return 0;
}

}  // namespace

int view_command(Args& a) { return run_view(a); }
std::string view_usage() {
  return "usage: prism3d view [SCENE|RUN|PLY] [--backend window|egl|osmesa|auto] [--size WxH]\n"
         "         [--ui-scale S] [--frames N] [--screenshot PNG] [--start] [--frame-stats]\n"
         "         [--state-log FILE]\n"
         "         [train and init options for a SCENE folder, e.g. --init gt-oracle --iters N, --events]\n"
         "  window: a GLFW window (GL 3.3 core); auto picks it when DISPLAY is set. Without\n"
         "  --size it opens at the size it had when last closed ($XDG_CONFIG_HOME/prism3d/\n"
         "  studio.json, else ~/.config/prism3d/), first 1280x800 times the screen's content\n"
         "  scale, shrunk to fit the monitor's work area; --size is used as given and not\n"
         "  remembered. --ui-scale: text and panel size (default: the window's content\n"
         "  scale, 2 on a 200 % HiDPI screen; headless: 1).\n"
         "  --frames N closes after N frames (with --screenshot: saves the last one).\n"
         "  --start starts training at once; --frame-stats prints frame times (median,\n"
         "  p95) measured while training ran; --state-log FILE logs state changes and\n"
         "  control positions (for scripted input tests). Keys: Space start/pause/resume,\n"
         "  Left/Right exposure u -/+ 0.1, Escape quit.\n"
         "  Scene > Video: a fly-through of the scene from the viewport. Add keyframe\n"
         "  takes the current view (Render video: a smooth path of `frames` frames\n"
         "  through them); Record samples the view at `fps` while you navigate, Stop\n"
         "  ends it (the video replays it in real time). Rendered on a background\n"
         "  thread (CPU rasterizer, crop box applied) to the `video` file: .mp4/.avi/\n"
         "  .mkv/.mov, a PNG sequence when no codec opens, a folder of PNGs otherwise.\n"
         "  --viewport-budget MS: the viewport lowers its resolution (to 1/4) to keep\n"
         "  its frames near MS while slow (40; 0: always full resolution).\n"
         "  egl|osmesa: renders N headless studio frames (a smoke test).";
}

}  // namespace prism3d::app
