#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/render/gaussian_rows.hpp"
#include "ui/panels/panels.hpp"

namespace prism3d::ui {
namespace {

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }
float log10_max_scale(const render::Gaussians& g, size_t i) {
  const float m = std::max({g.log_scales[3 * i], g.log_scales[3 * i + 1], g.log_scales[3 * i + 2]});
  return m / std::log(10.0f);
}

std::vector<float> histogram(const std::vector<float>& v, float lo, float hi, int bins) {
  std::vector<float> h(bins, 0.0f);
  for (float x : v) {
    const int b = std::clamp(int((x - lo) / (hi - lo) * bins), 0, bins - 1);
    h[b] += 1;
  }
  return h;
}

}  // namespace

void draw_edit_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state) {
  if (!snap.gaussians) return;
  const auto& g = *snap.gaussians;
  const size_t n = g.size();

  ImGui::TextUnformatted("Crop box (non-destructive, applied on export)");
  const CropBox before = state.crop;
  if (ImGui::Checkbox("crop", &state.crop.enabled) && state.crop.enabled && n > 0 &&
      state.crop.min == Eigen::Vector3f::Constant(-1) && state.crop.max == Eigen::Vector3f::Constant(1)) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f m(g.means[3 * i], g.means[3 * i + 1], g.means[3 * i + 2]);
      lo = lo.cwiseMin(m);
      hi = hi.cwiseMax(m);
    }
    state.crop.min = lo;
    state.crop.max = hi;
  }
  // One undo entry per drag or toggle, holding the box as it was before it.
  const bool toggled = before.enabled != state.crop.enabled;
  if (toggled) state.crop_undo.push_back(before);
  bool edited = ImGui::DragFloat3("min", state.crop.min.data(), 0.01f);
  if (ImGui::IsItemActivated()) state.crop_undo.push_back(before);
  edited |= ImGui::DragFloat3("max", state.crop.max.data(), 0.01f);
  if (ImGui::IsItemActivated()) state.crop_undo.push_back(before);
  if (edited || toggled) ++state.edit_serial;
  ImGui::BeginDisabled(state.crop_undo.empty());
  if (ImGui::Button("Undo crop")) {
    state.crop = state.crop_undo.back();
    state.crop_undo.pop_back();
    ++state.edit_serial;
  }
  ImGui::EndDisabled();

  ImGui::Separator();
  ImGui::TextUnformatted("Select by opacity / scale");
  ImGui::TextDisabled("or Shift+drag in the viewport (Ctrl+Shift adds)");
  std::vector<float> opac(n), scale(n);
  for (size_t i = 0; i < n; ++i) {
    opac[i] = sigmoid(g.opacity_logits[i]);
    scale[i] = log10_max_scale(g, i);
  }
  const auto h_opac = histogram(opac, 0, 1, 32);
  const auto h_scale = histogram(scale, -4, 1, 32);
  // ImGui 1.86's PlotEx takes the frame size literally (no "negative = fill" rule as for other
  // widgets), so a negative width drew nothing: give it the width that is left for the label.
  const ImVec2 hist_size(plot_width(100.0f), 40 * ui_scale());
  ImGui::PlotHistogram("opacity", h_opac.data(), 32, 0, "0 .. 1", 0, FLT_MAX, hist_size);
  ImGui::SliderFloat("opacity <", &state.select_max_opacity, 0.0f, 1.0f, "%.3f");
  ImGui::PlotHistogram("log10 scale", h_scale.data(), 32, 0, "-4 .. 1", 0, FLT_MAX, hist_size);
  ImGui::SliderFloat("scale > 10^", &state.select_min_log10_scale, -4.0f, 3.0f, "%.2f");
  if (ImGui::Button("Select")) {
    state.selected.assign(n, 0);
    for (size_t i = 0; i < n; ++i)
      state.selected[i] = opac[i] < state.select_max_opacity || scale[i] > state.select_min_log10_scale;
    state.selected_on = snap.gaussians;
    ++state.edit_serial;
  }
  // Counted (and deleted) on the Gaussians the selection was made on: training may have moved
  // rows since, so the delete names their ids.
  const bool have_sel = state.selected_on && state.selected.size() == state.selected_on->size();
  size_t count = 0;
  if (have_sel)
    for (auto s : state.selected) count += s;
  ImGui::SameLine();
  ImGui::Text("%zu selected", count);
  if (ImGui::Checkbox("hide selected", &state.hide_selected)) ++state.edit_serial;
  ImGui::BeginDisabled(count == 0);
  if (ImGui::Button("Delete selected")) {
    source.delete_gaussians(render::ids_of_rows(*state.selected_on, state.selected));
    state.selected.clear();
    state.selected_on.reset();
    ++state.edit_serial;
    state.status = "deleted " + std::to_string(count) + " Gaussians";
  }
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(snap.undo_depth == 0);
  char undo_label[48];
  std::snprintf(undo_label, sizeof undo_label, "Undo delete (%d)###undo_delete", snap.undo_depth);
  if (ImGui::Button(undo_label)) {
    source.undo_delete();
    state.selected.clear();  // restored rows come back at the end
    state.selected_on.reset();
    ++state.edit_serial;
    state.status = "restored the latest deleted Gaussians";
  }
  ImGui::EndDisabled();

  ImGui::Separator();
  ImGui::BeginDisabled(!source.trainable() || state.selected_image < 0);
  if (ImGui::Button("Reset trajectory of selected image")) source.reset_trajectory(state.selected_image);
  ImGui::EndDisabled();
}

}  // namespace prism3d::ui
