// `prism3d screenshot`: a headless (EGL/OSMesa) picture of the studio or of its viewport.
#include <chrono>
#include <cstdio>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/commands/train_options.hpp"
#include "app/context/gl_context.hpp"
#include "app/context/open_scene.hpp"
#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "ui/frame_stats.hpp"
#include "ui/studio.hpp"
#include "ui/studio_live.hpp"

namespace prism3d::app {
namespace {

int find_image(const train::Snapshot& snap, const std::string& name) {
  for (size_t k = 0; k < snap.trajectories.size(); ++k)
    if (snap.trajectories[k].name == name) return int(k);
  char* end = nullptr;
  const long k = std::strtol(name.c_str(), &end, 10);
  if (end && *end == '\0' && k >= 0 && k < long(snap.trajectories.size())) return int(k);
  throw Error("--image: no training view named '" + name + "' (" + std::to_string(snap.trajectories.size()) +
              " views in this scene)");
}

enum class Panel { kViewport, kStudio, kExposure };
PRISM3D_ENUM_NAMES(Panel, {Panel::kViewport, "viewport"}, {Panel::kStudio, "studio"}, {Panel::kExposure, "exposure"})

int run_screenshot(Args& a) {
  const std::string in = a.positional(0, "RUN, SCENE or PLY");
  const auto out = a.get("out");
  const Backend backend = a.get_choice("backend", Backend::kAuto);
  const Panel panel = a.get_choice("panel", Panel::kViewport);
  const auto [w, h] = parse_size(a.get_or("size", panel == Panel::kStudio     ? "1280x800"
                                                  : panel == Panel::kExposure ? "1000x280"
                                                                              : "800x600"));
  const auto image = a.get("image");
  const double u = a.get_double("u", 0.5);
  const ui::RenderMode mode = a.get_choice("mode", ui::RenderMode::kColor);
  const bool quiet = a.flag("quiet");
  const int live = a.get_int("live-train", 0);
  const double ui_scale = a.get_double("ui-scale", 1.0);
  train::TrainConfig tc;
  tc.iterations = 3000;
  tc.init = train::InitSource::kGtOracle;
  tc = parse_train_options(a, tc, {"backend"});
  tc.out = "";  // --out is the PNG here: a live capture writes no run folder
  a.finish();
  if (!out) throw UsageError("--out PNG is required");
  if (u < 0 || u > 1) throw Error("--u: expected a value in [0,1]");
  if (live < 0) throw UsageError("--live-train: expected an iteration >= 1");
  if (live > 0 && panel != Panel::kStudio) throw UsageError("--live-train needs --panel studio");
  if (ui_scale < 0.5 || ui_scale > 4) throw UsageError("--ui-scale: expected 0.5..4");

  auto context = create_offscreen_context(backend);
  context->make_current();
  auto source = open_scene_source(in, &tc);
  // A trainer loads its scene on its own thread: its views are known once it leaves Idle.
  for (int i = 0; i < 12000 && source->trainable() && source->snapshot()->state == train::TrainerState::kIdle; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const int selected =
      image ? find_image(*source->snapshot(), *image) : (live > 0 || panel == Panel::kExposure ? 0 : -1);
  const auto t0 = std::chrono::steady_clock::now();
  io::Image img;
  if (live > 0) {
    ui::LiveCaptureOptions lo;
    lo.width = w;
    lo.height = h;
    lo.until_iteration = live;
    lo.selected_image = selected;
    lo.u = float(u);
    const ui::LiveCapture cap = ui::render_studio_live(source, lo);
    img = cap.image;
    const ui::FrameStats all = ui::summarize_frame_times(cap.frame_ms);
    const ui::FrameStats vp = ui::summarize_frame_times(cap.viewport_ms);
    std::printf("captured at iteration %d (%s), %zu Gaussians\n", cap.iteration, train::to_string(cap.state),
                cap.gaussians);
    std::printf("frame time while training, studio %dx%d: %s\n", w, h, ui::describe(all).c_str());
    std::printf("frame time while training, viewport %dx%d: %s\n", cap.viewport_width, cap.viewport_height,
                ui::describe(vp).c_str());
  } else if (panel == Panel::kStudio) {
    img = ui::render_studio_image(source, w, h, 3, selected, float(u), float(ui_scale));
  } else if (panel == Panel::kExposure) {
    img = ui::render_exposure_image(source, w, h, selected, float(u));
  } else {
    img = ui::render_viewport_image(*source, w, h, selected, float(u), mode);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  io::write_image(*out, img);
  if (!quiet)
    std::printf("wrote %s (%dx%d, %s, %s, %.0f ms)\n", out->c_str(), w, h, to_string(panel),
                (context->description() + ": " + current_gl_description()).c_str(), ms);
  return 0;
}

}  // namespace

int screenshot_command(Args& a) { return run_screenshot(a); }
std::string screenshot_usage() {
  return "usage: prism3d screenshot RUN|SCENE|PLY --out PNG [--backend egl|osmesa|auto]\n"
         "         [--panel viewport|studio|exposure] [--size WxH] [--image NAME --u 0.5]\n"
         "         [--mode colour|depth|alpha|centres] [--ui-scale 1] [--quiet]\n"
         "         [--live-train ITER [train options, e.g. --iters N --init gt-oracle]]\n"
         "  viewport: the 3-D view alone (default 800x600); with --image, through that\n"
         "  training view at exposure time u. studio: the whole UI (default 1280x800;\n"
         "  --ui-scale 2 draws it as a 200 % HiDPI screen would, e.g. with --size 2560x1600).\n"
         "  exposure: the exposure scrubber and image strip alone (input, its EDI image\n"
         "  in a run made with --events, re-blurred, sharp at u, GT, error) of --image\n"
         "  (default: the first view).\n"
         "  --live-train ITER (SCENE folder, --panel studio): trains on the scene while\n"
         "  drawing the studio, saves the frame at iteration ITER (still training) and\n"
         "  prints the frame times measured meanwhile. Defaults: --init gt-oracle --iters 3000.";
}

}  // namespace prism3d::app
