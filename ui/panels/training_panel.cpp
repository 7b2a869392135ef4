#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "ui/panels/panels.hpp"

namespace prism3d::ui {

void remember_item_rect(StudioState& state, const char* name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  state.widget_rects[name] = WidgetRect{a.x, a.y, b.x - a.x, b.y - a.y};
}

float ui_scale() { return ImGui::GetFontSize() / 13.0f; }

float plot_width(float label_room) {
  return std::max(40.0f * ui_scale(), ImGui::GetContentRegionAvail().x - label_room * ui_scale());
}

namespace {

// Closed by default. Each field applies on Enter (the trainer takes it between iterations) and
// shows the trainer's value otherwise, so what is displayed is what it uses.
void draw_settings(SceneSource& source, const train::Snapshot& snap) {
  if (!source.trainable() || !ImGui::CollapsingHeader("Settings")) return;
  const train::TrainSettings& s = snap.settings;
  ImGui::Text("%s trajectory, %d knots, %s", to_string(s.traj), s.control_points, to_string(s.densify));
  constexpr ImGuiInputTextFlags kEnter = ImGuiInputTextFlags_EnterReturnsTrue;
  ImGui::SetNextItemWidth(plot_width(110.0f));
  int iterations = s.iterations;
  if (ImGui::InputInt("iterations", &iterations, 0, 0, kEnter)) source.set_parameter("iterations", iterations);
  ImGui::SetNextItemWidth(plot_width(110.0f));
  int views = s.virtual_views;
  if (ImGui::InputInt("virtual views", &views, 0, 0, kEnter)) source.set_parameter("virtual_views", views);
  ImGui::SetNextItemWidth(plot_width(110.0f));
  double lr = s.pose_lr;
  if (ImGui::InputDouble("pose lr", &lr, 0, 0, "%.2e", kEnter)) source.set_parameter("pose_lr", lr);
  ImGui::SetNextItemWidth(plot_width(110.0f));
  int degree = s.sh_degree;
  if (ImGui::InputInt("max SH degree", &degree, 0, 0, kEnter)) source.set_parameter("sh_degree", degree);
}

}  // namespace

void draw_training_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state) {
  ImGui::Text("state: %s", source.trainable() ? train::to_string(snap.state) : "static scene (no trainer)");
  if (snap.state == train::TrainerState::kError)
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", snap.error_message.c_str());
  if (source.trainable()) {
    const bool paused = snap.state == train::TrainerState::kPaused;
    ImGui::BeginDisabled(!source.can_start() && !paused);
    if (ImGui::Button(paused ? "Resume" : "Start")) paused ? source.resume() : source.start();
    ImGui::EndDisabled();
    remember_item_rect(state, "start");
    ImGui::SameLine();
    ImGui::BeginDisabled(!source.can_pause());
    if (ImGui::Button("Pause")) source.pause();
    ImGui::EndDisabled();
    remember_item_rect(state, "pause");
    ImGui::SameLine();
    if (ImGui::Button("Step")) source.step(1);
    remember_item_rect(state, "step");
    ImGui::SameLine();
    if (ImGui::Button("Stop")) source.stop();
    remember_item_rect(state, "stop");
  }
  const float frac = snap.total_iterations > 0 ? float(snap.iteration) / float(snap.total_iterations) : 0.0f;
  char overlay[96];
  std::snprintf(overlay, sizeof overlay, "%d / %d  ETA %.0f s", snap.iteration, snap.total_iterations,
                snap.eta_seconds);
  ImGui::ProgressBar(frac, ImVec2(-1, 0), overlay);
  const size_t n_g = snap.gaussians ? snap.gaussians->size() : 0;
  ImGui::Text("Gaussians: %zu   SH degree: %d", n_g, snap.sh_degree);
  if (snap.nan_steps_skipped) ImGui::Text("NaN steps skipped: %d", snap.nan_steps_skipped);
  if (snap.history.empty()) {
    ImGui::TextDisabled("no loss history yet");
    draw_settings(source, snap);
    return;
  }
  std::vector<float> loss, psnr, count, speed;
  // A non-finite sample (it/s of a zero-length interval, the PSNR of a perfect fit) makes ImGui's
  // auto-scaled plot emit NaN/inf vertices, on which llvmpipe stalls for minutes: hold the last
  // finite value instead.
  auto push = [](std::vector<float>& v, double x) {
    v.push_back(std::isfinite(x) ? float(x) : (v.empty() ? 0.0f : v.back()));
  };
  for (const auto& p : snap.history) {
    push(loss, p.loss);
    push(psnr, p.psnr_blur);
    push(count, double(p.gaussians));
    push(speed, p.iters_per_second);
  }
  const ImVec2 size(plot_width(80.0f), 48 * ui_scale());  // PlotLines takes the size literally (see plot_width)
  char label[64];
  std::snprintf(label, sizeof label, "%.4f", loss.back());
  ImGui::PlotLines("loss", loss.data(), int(loss.size()), 0, label, FLT_MAX, FLT_MAX, size);
  std::snprintf(label, sizeof label, "%.2f dB", psnr.back());
  ImGui::PlotLines("PSNR", psnr.data(), int(psnr.size()), 0, label, FLT_MAX, FLT_MAX, size);
  std::snprintf(label, sizeof label, "%.0f", count.back());
  ImGui::PlotLines("Gaussians", count.data(), int(count.size()), 0, label, 0.0f, FLT_MAX, size);
  std::snprintf(label, sizeof label, "%.1f it/s", speed.back());
  ImGui::PlotLines("it/s", speed.data(), int(speed.size()), 0, label, 0.0f, FLT_MAX, size);
  draw_settings(source, snap);
}

}  // namespace prism3d::ui
