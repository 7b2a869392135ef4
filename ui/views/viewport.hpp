#pragma once
// The 3-D viewport: splats, SfM points, frusta of the training views, exposure paths (virtual
// centres, small frusta, knots, GT sub-frames); orbit/fly navigation; look through an image.
#include <cstdint>
#include <memory>

#include "core/io/image.hpp"
#include "core/train/snapshot.hpp"
#include "ui/gl/framebuffer.hpp"
#include "ui/render/overlay_renderer.hpp"
#include "ui/render/splat_renderer.hpp"
#include "ui/studio_state.hpp"
#include "ui/views/nav_camera.hpp"

namespace prism3d::ui {

class Viewport {
 public:
  Viewport();

  // Uploads Gaussians only when snapshot.gaussians_version changed; refreshes the visibility
  // mask (crop box, hidden selection) when the state asks for it.
  void update(const train::Snapshot& snap, const StudioState& state);
  // Renders a width x height view into the display target and returns its GL texture.
  GLuint render(const train::Snapshot& snap, const StudioState& state, int width, int height);
  // The ImGui widget: image + mouse navigation. Call inside a window.
  void draw_widget(const train::Snapshot& snap, StudioState& state);
  io::Image read_image() const;
  // The current view at the full widget size, whatever the adaptive resolution is (screenshots).
  io::Image capture_full(const train::Snapshot& snap, const StudioState& state);
  // With timing on, render() brackets itself with glFinish and records its wall time (ms): the
  // cost of one viewport frame (upload when changed, sort, splats, overlays) for frame stats.
  void set_timed(bool on) { timed_ = on; }
  double last_render_ms() const { return last_render_ms_; }
  // Window mode on a slow GL (llvmpipe, or a million splats): keep each viewport frame near
  // budget_ms by rendering at a lower resolution (down to 1/4 per axis), shown stretched, and
  // back to full resolution when there is time. Off (0) for screenshots and goldens.
  void set_adaptive(double budget_ms) { adaptive_budget_ms_ = budget_ms; }
  double render_scale() const { return scale_; }
  int width() const { return display_.width(); }
  int height() const { return display_.height(); }

  NavCamera& nav() { return nav_; }
  // What a newly opened scene shows: through its first training view (mid-exposure pose, its
  // field of view), else the framed Gaussians. update() calls it once, for the first Gaussians.
  void open_view(const train::Snapshot& snap);
  // "Frame scene": the Gaussians from outside, or, when the training cameras are inside the
  // scene (a room, math::analyse_cameras), from the cameras' centre looking like the first view.
  void frame_scene(const train::Snapshot& snap);
  render::Camera current_camera(const train::Snapshot& snap, const StudioState& state, int w, int h) const;

 private:
  void build_overlay(const train::Snapshot& snap, const StudioState& state);
  void finish_box_select(const train::Snapshot& snap, StudioState& state, const Eigen::Vector2f& a,
                         const Eigen::Vector2f& b, float shown_w, float shown_h, bool add);

  SplatRenderer splats_;
  OverlayRenderer overlay_renderer_;
  OverlayBatch overlay_;
  gl::Framebuffer accum_{gl::Framebuffer::Format::kRgba32f};
  gl::Framebuffer display_{gl::Framebuffer::Format::kRgba8};
  NavCamera nav_;
  std::uint64_t uploaded_version_ = 0;
  bool framed_ = false;
  std::uint64_t mask_key_ = ~0ull;
  bool timed_ = false;
  double last_render_ms_ = 0;
  double adaptive_budget_ms_ = 0;
  double scale_ = 1.0, smoothed_ms_ = 0;
  int requested_w_ = 8, requested_h_ = 8;  // widget size of the last render() (before scaling)
  bool box_active_ = false;                // a Shift-drag box selection is in progress
  Eigen::Vector2f box_from_ = Eigen::Vector2f::Zero();
};

}  // namespace prism3d::ui
