#pragma once
// The studio: viewport, exposure scrubber + image strip, per-image loss table, training, scene,
// edit and export panels, laid out over the whole display. Draws with ImGui into whatever GL
// context is current; reads the newest snapshot of its SceneSource every frame.
#include <memory>

#include "core/io/image.hpp"
#include "ui/scene/flythrough_job.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio_state.hpp"
#include "ui/views/exposure_strip.hpp"
#include "ui/views/viewport.hpp"

namespace prism3d::ui {

class Studio {
 public:
  explicit Studio(std::shared_ptr<SceneSource> source);  // needs a current GL context
  // Builds one ImGui frame (between ImGuiLayer::begin_frame and end_frame).
  // Keys (outside text fields): Space start/pause/resume, Left/Right move u by 0.1, Escape
  // sets state().quit_requested.
  void frame();
  StudioState& state() { return state_; }
  Viewport& viewport() { return viewport_; }
  SceneSource& source() { return *source_; }
  FlythroughJob& video_job() { return video_job_; }

 private:
  void handle_keys(const train::Snapshot& snap);

  std::shared_ptr<SceneSource> source_;
  StudioState state_;
  Viewport viewport_;
  ExposureStrip strip_;
  FlythroughJob video_job_;  // last member: destroyed (cancelled and joined) first
};

// Headless picture of the whole studio: `frames` ImGui frames (layout settles after the first)
// rendered into an RGBA8 target of width x height in the current context, at a HiDPI `scale`
// (ImGuiLayer::set_scale).
io::Image render_studio_image(std::shared_ptr<SceneSource> source, int width, int height, int frames = 3,
                              int selected_image = -1, float u = 0.5f, float scale = 1.0f);

// Headless picture of the exposure panel alone (scrubber + image strip) for image
// `selected_image` at u, filling width x height.
io::Image render_exposure_image(std::shared_ptr<SceneSource> source, int width, int height, int selected_image,
                                float u);

// Headless picture of the viewport alone (splats + overlays) from the default view, or through
// image `selected_image` at exposure time u when it is >= 0.
io::Image render_viewport_image(SceneSource& source, int width, int height, int selected_image = -1, float u = 0.5f,
                                RenderMode mode = RenderMode::kColor);

}  // namespace prism3d::ui
