#include "ui/studio_live.hpp"

#include <glad/gl.h>

#include <chrono>

#include "core/common/error.hpp"
#include "ui/gl/framebuffer.hpp"
#include "ui/headless.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/studio.hpp"

namespace prism3d::ui {

LiveCapture render_studio_live(std::shared_ptr<SceneSource> source, const LiveCaptureOptions& o) {
  if (!source->trainable())
    throw Error("live capture: " + source->label() + " is not a scene folder a trainer can train on");
  const auto first = source->snapshot();
  if (first->state == train::TrainerState::kError)
    throw Error("live capture: trainer failed on " + source->label() + ": " + first->error_message);
  ImGuiLayer layer;
  Studio studio(source);
  studio.state().selected_image = o.selected_image;
  studio.state().u = o.u;
  studio.viewport().set_timed(true);
  gl::Framebuffer target(gl::Framebuffer::Format::kRgba8);
  target.resize(o.width, o.height);
  source->start();

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = start;
  LiveCapture out;
  int settle = -1;  // frames left to draw once the target iteration is reached
  // Finish with two frames: the first recomputes the strip from the newest snapshot, the second
  // shows it (the strip otherwise refreshes at most twice a second).
  while (settle != 0) {
    const auto now = Clock::now();
    const float dt = std::max(1e-4f, std::chrono::duration<float>(now - last).count());
    last = now;
    const auto snap = source->snapshot();
    if (snap->state == train::TrainerState::kError) throw Error("live capture: trainer failed: " + snap->error_message);
    const bool done = snap->state == train::TrainerState::kCompleted;
    if (settle < 0 && (snap->iteration >= o.until_iteration || done)) {
      settle = 2;
      studio.state().refresh_strip = true;
    }
    if (settle < 0 && std::chrono::duration<double>(now - start).count() > o.timeout_s)
      throw Error("live capture: training reached iteration " + std::to_string(snap->iteration) + " of " +
                  std::to_string(o.until_iteration) + " in " + std::to_string(int(o.timeout_s)) + " s");
    const auto f0 = Clock::now();
    ImGuiLayer::set_headless_input(o.width, o.height, dt);
    layer.begin_frame();
    studio.frame();
    target.bind();
    layer.end_frame(o.width, o.height);
    glFinish();
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - f0).count();
    if (snap->state == train::TrainerState::kRunning) {
      out.frame_ms.push_back(ms);
      out.viewport_ms.push_back(studio.viewport().last_render_ms());
    }
    if (settle > 0) --settle;
    if (settle == 0) {
      out.iteration = snap->iteration;
      out.state = snap->state;
      out.gaussians = snap->gaussians ? snap->gaussians->size() : 0;
    }
  }
  out.image = image_from_rgba8(target.read_rgba8(), o.width, o.height);
  out.viewport_width = studio.viewport().width();
  out.viewport_height = studio.viewport().height();
  source->stop();
  return out;
}

}  // namespace prism3d::ui
