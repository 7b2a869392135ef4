#include "ui/views/viewport.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/math/camera_path.hpp"
#include "ui/headless.hpp"
#include "ui/panels/panels.hpp"
#include "ui/render/projection.hpp"
#include "ui/scene/box_select.hpp"
#include "ui/scene/exposure_pose.hpp"

namespace prism3d::ui {
namespace {

const Eigen::Vector4f kFrustumColor(0.55f, 0.6f, 0.7f, 0.8f);
const Eigen::Vector4f kSelectedColor(1.0f, 0.75f, 0.1f, 1.0f);
const Eigen::Vector4f kPathColor(0.2f, 0.9f, 0.4f, 1.0f);
const Eigen::Vector4f kKnotColor(1.0f, 0.3f, 0.3f, 1.0f);
const Eigen::Vector4f kGtColor(0.3f, 0.6f, 1.0f, 1.0f);

bool inside(const CropBox& b, const float* m) {
  return m[0] >= b.min.x() && m[1] >= b.min.y() && m[2] >= b.min.z() && m[0] <= b.max.x() && m[1] <= b.max.y() &&
         m[2] <= b.max.z();
}

std::vector<Eigen::Matrix4d> view_poses(const train::Snapshot& snap) {
  std::vector<Eigen::Matrix4d> poses;
  for (const auto& tr : snap.trajectories) poses.push_back(tr.init_pose);
  return poses;
}

}  // namespace

Viewport::Viewport() = default;

void Viewport::open_view(const train::Snapshot& snap) {
  if (snap.gaussians) nav_.frame(snap.gaussians->means);
  if (snap.trajectories.empty()) return;
  const auto poses = view_poses(snap);
  const auto means = snap.gaussians ? std::span<const float>(snap.gaussians->means) : std::span<const float>();
  const math::CameraRig rig = math::analyse_cameras(poses, means);
  nav_.set_up(rig.up);
  // Through the first view at mid-exposure (what its deblurred image shows), with its field of
  // view, orbiting the point ahead of it nearest the rig's centre.
  const auto& first = snap.trajectories[0];
  const Eigen::Matrix4d T = first.virtual_poses.empty() ? first.init_pose : pose_at(first, 0.5);
  if (snap.intrinsics.fy > 0 && snap.intrinsics.height > 0)
    nav_.vertical_fov_deg = float(2.0 * std::atan(0.5 * snap.intrinsics.height / snap.intrinsics.fy) * 180.0 / M_PI);
  const double ahead = (rig.centre - T.block<3, 1>(0, 3)).dot(T.block<3, 1>(0, 2));
  nav_.look_through(T, ahead > 1e-3 * nav_.scale() ? ahead : 0.5 * nav_.scale());
}

void Viewport::frame_scene(const train::Snapshot& snap) {
  if (!snap.gaussians) return;
  nav_.frame(snap.gaussians->means);
  if (snap.trajectories.empty()) return;
  const auto poses = view_poses(snap);
  const math::CameraRig rig = math::analyse_cameras(poses, snap.gaussians->means);
  nav_.set_up(rig.up);
  const Eigen::Vector3d f0 = poses[0].block<3, 1>(0, 2);
  if (rig.layout == math::CameraLayout::kInside) {
    // A room seen from outside is its walls' backs and the floaters beyond them: stand at the
    // cameras' centre instead, looking the way the first view looks, turning about a point near.
    const Eigen::Vector3d level = f0 - f0.dot(rig.up) * rig.up;
    const Eigen::Vector3d dir = level.norm() > 1e-6 ? level.normalized() : f0;
    nav_.look_through(math::look_at_pose(rig.centre, rig.centre + dir, rig.up), 0.25 * rig.camera_radius);
  } else {
    nav_.face(f0);  // from outside, from the side the first view saw
  }
}

void Viewport::update(const train::Snapshot& snap, const StudioState& state) {
  if (snap.gaussians && snap.gaussians_version != uploaded_version_) {
    splats_.upload(*snap.gaussians);
    uploaded_version_ = snap.gaussians_version;
    mask_key_ = ~0ull;
    if (!framed_) {
      open_view(snap);
      framed_ = true;
    }
  }
  const std::uint64_t key = state.edit_serial * 1000003ull + uploaded_version_;
  if (key == mask_key_ || !snap.gaussians) return;
  mask_key_ = key;
  const auto& g = *snap.gaussians;
  const std::vector<std::uint8_t> sel =
      state.hide_selected ? carry_selection(state.selected, state.selected_on.get(), g) : std::vector<std::uint8_t>{};
  const bool use_sel = sel.size() == g.size() && !sel.empty();
  if (!state.crop.enabled && !use_sel) {
    splats_.set_visibility({});
    return;
  }
  std::vector<std::uint8_t> vis(g.size(), 1);
  for (size_t i = 0; i < g.size(); ++i) {
    if (state.crop.enabled && !inside(state.crop, &g.means[3 * i])) vis[i] = 0;
    if (use_sel && sel[i]) vis[i] = 0;
  }
  splats_.set_visibility(std::move(vis));
}

render::Camera Viewport::current_camera(const train::Snapshot& snap, const StudioState& state, int w, int h) const {
  const bool valid = state.selected_image >= 0 && state.selected_image < int(snap.trajectories.size());
  if (state.look_through && valid) {
    const auto& traj = snap.trajectories[state.selected_image];
    return camera_from_pose(pose_at(traj, state.u), fit_intrinsics(snap.intrinsics, w, h));
  }
  return nav_.camera(w, h);
}

void Viewport::build_overlay(const train::Snapshot& snap, const StudioState& state) {
  overlay_.clear();
  if (state.show_points)
    for (size_t i = 0; i < snap.sfm_points.size(); ++i) {
      const auto& c =
          i < snap.sfm_colors.size() ? snap.sfm_colors[i] : Eigen::Matrix<unsigned char, 3, 1>(200, 200, 200);
      overlay_.point(snap.sfm_points[i].cast<double>(), Eigen::Vector4f(c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1));
    }
  const double size = 0.04 * nav_.scale();
  const Eigen::Vector3d eye = nav_.eye();
  for (size_t k = 0; k < snap.trajectories.size(); ++k) {
    const auto& tr = snap.trajectories[k];
    const bool sel = int(k) == state.selected_image;
    // The view the eye stands in (as when a run opens): its frustum and path would fill the screen.
    if (!state.look_through && (tr.init_pose.block<3, 1>(0, 3) - eye).norm() < 0.05 * nav_.scale()) continue;
    if (state.show_frusta && !(sel && state.look_through))
      overlay_.frustum(sel ? pose_at(tr, state.u) : tr.init_pose, snap.intrinsics, sel ? 2 * size : size,
                       sel ? kSelectedColor : kFrustumColor);
    if (!state.show_paths || (sel && state.look_through)) continue;
    for (size_t i = 0; i + 1 < tr.virtual_poses.size(); ++i)
      overlay_.line(tr.virtual_poses[i].block<3, 1>(0, 3), tr.virtual_poses[i + 1].block<3, 1>(0, 3), kPathColor);
    if (sel) {
      for (const auto& p : tr.virtual_poses) overlay_.frustum(p, snap.intrinsics, 0.4 * size, kPathColor);
      for (const auto& p : tr.knots) overlay_.point(p.block<3, 1>(0, 3), kKnotColor, true);
      for (size_t i = 0; i + 1 < tr.gt_subframes.size(); ++i)
        overlay_.line(tr.gt_subframes[i].block<3, 1>(0, 3), tr.gt_subframes[i + 1].block<3, 1>(0, 3), kGtColor);
      for (const auto& p : tr.gt_subframes) overlay_.point(p.block<3, 1>(0, 3), kGtColor);
    }
  }
}

GLuint Viewport::render(const train::Snapshot& snap, const StudioState& state, int width, int height) {
  const bool timed = timed_ || adaptive_budget_ms_ > 0;
  requested_w_ = width, requested_h_ = height;
  if (adaptive_budget_ms_ <= 0) scale_ = 1.0;
  width = std::max(int(std::lround(width * scale_)), 8);
  height = std::max(int(std::lround(height * scale_)), 8);
  if (timed) glFinish();
  const auto t0 = std::chrono::steady_clock::now();
  update(snap, state);
  const render::Camera cam = current_camera(snap, state, width, height);
  gl::FramebufferScope keep;
  SplatStyle style = state.style;
  style.sh_degree = std::min(style.sh_degree, snap.sh_degree);
  if (state.show_splats) {
    splats_.render(cam, style, accum_, display_);
  } else {
    display_.resize(width, height);
    display_.bind();
    glClearColor(style.background.x(), style.background.y(), style.background.z(), 1);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  build_overlay(snap, state);
  display_.bind();
  overlay_renderer_.draw(overlay_, cam, 0.01f * float(nav_.scale()), 1000.0f * float(nav_.scale()));
  if (timed) {
    glFinish();
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (adaptive_budget_ms_ > 0) {
    // The cost is about proportional to the pixel count (fill-bound), so the scale moves by the
    // square root of the overrun of a smoothed time (one slow upload frame must not drop it),
    // and upward in small steps, so it does not oscillate.
    smoothed_ms_ = smoothed_ms_ <= 0 ? last_render_ms_ : 0.75 * smoothed_ms_ + 0.25 * last_render_ms_;
    const double over = smoothed_ms_ / adaptive_budget_ms_;
    if (over > 1.2)
      scale_ *= std::clamp(std::sqrt(1.0 / over), 0.6, 0.95);
    else if (over < 0.5)
      scale_ *= 1.08;
    scale_ = std::clamp(scale_, 0.25, 1.0);
  }
  return display_.texture();
}

void Viewport::finish_box_select(const train::Snapshot& snap, StudioState& state, const Eigen::Vector2f& a,
                                 const Eigen::Vector2f& b, float shown_w, float shown_h, bool add) {
  const auto& g = *snap.gaussians;
  // The render may be at a reduced resolution (adaptive): widget pixels -> render pixels.
  const float sx = float(display_.width()) / shown_w, sy = float(display_.height()) / shown_h;
  const render::Camera cam = current_camera(snap, state, display_.width(), display_.height());
  std::vector<std::uint8_t> selectable;
  if (state.crop.enabled) {
    selectable.assign(g.size(), 1);
    for (size_t i = 0; i < g.size(); ++i) selectable[i] = inside(state.crop, &g.means[3 * i]);
  }
  state.selected =
      select_in_rect(g, cam, PixelRect{a.x() * sx, a.y() * sy, b.x() * sx, b.y() * sy}, selectable,
                     carry_selection(state.selected, state.selected_on.get(), g), add, state.style.near_plane);
  state.selected_on = snap.gaussians;
  size_t count = 0;
  for (auto v : state.selected) count += v;
  state.status = "box: " + std::to_string(count) + " Gaussians selected";
  ++state.edit_serial;
}

io::Image Viewport::capture_full(const train::Snapshot& snap, const StudioState& state) {
  const double budget = adaptive_budget_ms_, scale = scale_, smoothed = smoothed_ms_;
  adaptive_budget_ms_ = 0;  // render() at scale 1
  render(snap, state, requested_w_, requested_h_);
  io::Image img = read_image();
  adaptive_budget_ms_ = budget, scale_ = scale, smoothed_ms_ = smoothed;
  return img;
}

io::Image Viewport::read_image() const {
  glFinish();
  return image_from_rgba8(display_.read_rgba8(), display_.width(), display_.height());
}

void Viewport::draw_widget(const train::Snapshot& snap, StudioState& state) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const GLuint tex = render(snap, state, int(avail.x), int(avail.y));
  // GL textures start at the bottom row; a reduced-resolution render is shown stretched.
  const float shown_w = scale_ < 1.0 ? std::max(avail.x, 8.0f) : float(display_.width());
  const float shown_h = scale_ < 1.0 ? std::max(avail.y, 8.0f) : float(display_.height());
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex)), ImVec2(shown_w, shown_h), ImVec2(0, 1),
               ImVec2(1, 0));
  remember_item_rect(state, "viewport");
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 origin = ImGui::GetItemRectMin();
  const Eigen::Vector2f mouse(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
  // Shift + left drag: box selection (Ctrl adds to the selection), instead of orbiting.
  if (!box_active_ && ImGui::IsItemHovered() && io.KeyShift && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    box_active_ = true;
    box_from_ = mouse;
  }
  if (box_active_) {
    const Eigen::Vector2f to = mouse.cwiseMax(Eigen::Vector2f::Zero()).cwiseMin(Eigen::Vector2f(shown_w, shown_h));
    ImGui::GetWindowDrawList()->AddRect(
        ImVec2(origin.x + std::min(box_from_.x(), to.x()), origin.y + std::min(box_from_.y(), to.y())),
        ImVec2(origin.x + std::max(box_from_.x(), to.x()), origin.y + std::max(box_from_.y(), to.y())),
        IM_COL32(255, 200, 40, 255), 0.0f, 0, 1.5f);
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      box_active_ = false;
      if (snap.gaussians) finish_box_select(snap, state, box_from_, to, shown_w, shown_h, io.KeyCtrl);
    }
    return;
  }
  if (!ImGui::IsItemHovered()) return;
  const bool fly = nav_.mode == NavCamera::Mode::kFly;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    state.look_through = false;
    nav_.orbit(io.MouseDelta.x, io.MouseDelta.y);
  }
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) || ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
    nav_.pan(io.MouseDelta.x, io.MouseDelta.y);
  if (io.MouseWheel != 0) nav_.zoom(io.MouseWheel);
  // ImGui 1.86 has no named letter keys; the GLFW backend indexes KeysDown by GLFW key codes,
  // which are the upper-case ASCII letters.
  if (fly) {
    const float step = 0.6f * io.DeltaTime;
    Eigen::Vector3f m = Eigen::Vector3f::Zero();
    if (ImGui::IsKeyDown('W')) m.z() += step;
    if (ImGui::IsKeyDown('S')) m.z() -= step;
    if (ImGui::IsKeyDown('D')) m.x() += step;
    if (ImGui::IsKeyDown('A')) m.x() -= step;
    if (ImGui::IsKeyDown('E')) m.y() -= step;
    if (ImGui::IsKeyDown('Q')) m.y() += step;
    if (!m.isZero()) nav_.fly(m);
  }
}

}  // namespace prism3d::ui
