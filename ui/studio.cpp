#include "ui/studio.hpp"

#include <imgui.h>

#include <algorithm>

#include "ui/gl/framebuffer.hpp"
#include "ui/headless.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/panels/panels.hpp"

namespace prism3d::ui {
namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings;

void place(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
}

}  // namespace

Studio::Studio(std::shared_ptr<SceneSource> source) : source_(std::move(source)) {}

void Studio::handle_keys(const train::Snapshot& snap) {
  if (ImGui::GetIO().WantTextInput) return;
  // ImGui 1.86: keys are indices into KeysDown set by the platform backend; -1 (headless) is never down.
  auto pressed = [](ImGuiKey k, bool repeat) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(k), repeat); };
  if (pressed(ImGuiKey_Escape, false)) state_.quit_requested = true;
  if (pressed(ImGuiKey_Space, false) && source_->trainable()) {
    if (snap.state == train::TrainerState::kRunning) {
      source_->pause();
    } else if (snap.state == train::TrainerState::kPaused) {
      source_->resume();
    } else if (source_->can_start()) {
      source_->start();
    }
  }
  if (pressed(ImGuiKey_LeftArrow, true)) state_.u = std::max(0.0f, state_.u - 0.1f);
  if (pressed(ImGuiKey_RightArrow, true)) state_.u = std::min(1.0f, state_.u + 0.1f);
}

void Studio::frame() {
  const std::shared_ptr<const train::Snapshot> snap = source_->snapshot();
  handle_keys(*snap);
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  const float s = ui_scale();  // HiDPI: the panels' limits grow with the font
  const float left = std::min(std::clamp(0.27f * d.x, 240.0f * s, 380.0f * s), 0.45f * d.x);
  const float right = std::min(std::clamp(0.18f * d.x, 160.0f * s, 300.0f * s), 0.3f * d.x);
  const float strip = std::min(std::clamp(0.30f * d.y, 150.0f * s, 320.0f * s), 0.45f * d.y);
  const float centre = std::max(100.0f, d.x - left - right);

  place(0, 0, left, 0.42f * d.y);
  ImGui::Begin("Training", nullptr, kPanelFlags);
  ImGui::TextWrapped("%s", source_->label().c_str());
  draw_training_panel(*source_, *snap, state_);
  ImGui::End();

  place(0, 0.42f * d.y, left, 0.58f * d.y);
  ImGui::Begin("Scene", nullptr, kPanelFlags);
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) draw_scene_panel(*snap, state_, viewport_);
  if (ImGui::CollapsingHeader("Edit", ImGuiTreeNodeFlags_DefaultOpen)) draw_edit_panel(*source_, *snap, state_);
  if (ImGui::CollapsingHeader("Export", ImGuiTreeNodeFlags_DefaultOpen)) draw_export_panel(*snap, state_, viewport_);
  if (ImGui::CollapsingHeader("Video")) draw_video_panel(*snap, state_, viewport_, video_job_);
  ImGui::End();

  place(left, 0, centre, d.y - strip);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("Viewport", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar);
  viewport_.draw_widget(*snap, state_);
  // A recording follows the view the user sees, whether or not the Video panel is open.
  if (state_.camera_path.recording())
    state_.camera_path.sample(
        viewport_.current_camera(*snap, state_, std::max(2, viewport_.width()), std::max(2, viewport_.height())),
        studio_clock_s());
  ImGui::End();
  ImGui::PopStyleVar();

  place(left, d.y - strip, centre, strip);
  ImGui::Begin("Exposure", nullptr, kPanelFlags);
  strip_.draw(*snap, state_, source_->scene_dir(), source_->run_dir());
  ImGui::End();

  place(left + centre, 0, right, d.y);
  ImGui::Begin("Images", nullptr, kPanelFlags);
  draw_loss_table(*snap, source_->view_scores(), state_);
  ImGui::End();
}

io::Image render_studio_image(std::shared_ptr<SceneSource> source, int width, int height, int frames,
                              int selected_image, float u, float scale) {
  ImGuiLayer layer;
  layer.set_scale(scale);
  Studio studio(std::move(source));
  studio.state().selected_image = selected_image;
  studio.state().u = u;
  studio.state().look_through = false;
  gl::Framebuffer target(gl::Framebuffer::Format::kRgba8);
  target.resize(width, height);
  for (int f = 0; f < std::max(1, frames); ++f) {
    ImGuiLayer::set_headless_input(width, height);
    layer.begin_frame();
    studio.frame();
    target.bind();
    layer.end_frame(width, height);
  }
  glFinish();
  return image_from_rgba8(target.read_rgba8(), width, height);
}

io::Image render_exposure_image(std::shared_ptr<SceneSource> source, int width, int height, int selected_image,
                                float u) {
  ImGuiLayer layer;
  StudioState state;
  state.selected_image = selected_image;
  state.u = u;
  ExposureStrip strip;
  gl::Framebuffer target(gl::Framebuffer::Format::kRgba8);
  target.resize(width, height);
  const auto snap = source->snapshot();
  for (int f = 0; f < 3; ++f) {
    ImGuiLayer::set_headless_input(width, height);
    layer.begin_frame();
    place(0, 0, float(width), float(height));
    ImGui::Begin("Exposure", nullptr, kPanelFlags);
    strip.draw(*snap, state, source->scene_dir(), source->run_dir());
    ImGui::End();
    target.bind();
    layer.end_frame(width, height);
  }
  glFinish();
  return image_from_rgba8(target.read_rgba8(), width, height);
}

io::Image render_viewport_image(SceneSource& source, int width, int height, int selected_image, float u,
                                RenderMode mode) {
  const auto snap = source.snapshot();
  Viewport viewport;
  StudioState state;
  state.selected_image = selected_image;
  state.u = u;
  state.look_through = selected_image >= 0;
  state.style.mode = mode;
  viewport.render(*snap, state, width, height);
  return viewport.read_image();
}

}  // namespace prism3d::ui
