#include <imgui.h>

#include <cstring>

#include "core/common/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "ui/panels/panels.hpp"
#include "ui/studio_export.hpp"
#include "ui/views/viewport.hpp"

namespace prism3d::ui {
namespace {

bool input_path(const char* label, std::string& path) {
  char buf[512];
  std::strncpy(buf, path.c_str(), sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  const bool changed = ImGui::InputText(label, buf, sizeof buf);
  if (changed) path = buf;
  return changed;
}

}  // namespace

void draw_export_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport) {
  input_path("PLY", state.export_path);
  if (ImGui::Button("Export PLY") && snap.gaussians) {
    try {
      const render::Gaussians g = apply_crop(*snap.gaussians, state.crop);
      io::write_gaussian_ply(state.export_path, g);
      state.status = "wrote " + std::to_string(g.size()) + " Gaussians to " + state.export_path;
    } catch (const std::exception& e) {
      state.status = e.what();
    }
  }
  input_path("folder", state.deblurred_dir);
  ImGui::BeginDisabled(snap.trajectories.empty() || !snap.gaussians);
  if (ImGui::Button("Export deblurred images")) {
    try {
      const int n = export_deblurred(snap, state.crop, state.deblurred_dir);
      state.status = "wrote " + std::to_string(n) + " mid-exposure renders (iteration " +
                     std::to_string(snap.iteration) + (state.crop.enabled ? ", cropped" : "") + ") to " +
                     state.deblurred_dir;
    } catch (const std::exception& e) {
      state.status = e.what();
    }
  }
  ImGui::EndDisabled();
  input_path("TUM", state.tum_path);
  ImGui::BeginDisabled(snap.trajectories.empty());
  if (ImGui::Button("Export trajectories")) {
    try {
      io::write_file_atomic(state.tum_path, trajectories_tum(snap));
      state.status =
          "wrote " + std::to_string(snap.trajectories.size()) + " exposure trajectories to " + state.tum_path;
    } catch (const std::exception& e) {
      state.status = e.what();
    }
  }
  ImGui::EndDisabled();
  input_path("PNG", state.screenshot_path);
  if (ImGui::Button("Save viewport screenshot")) {
    try {
      io::write_image(state.screenshot_path, viewport.capture_full(snap, state));
      state.status = "wrote " + state.screenshot_path;
    } catch (const std::exception& e) {
      state.status = e.what();
    }
  }
  if (!state.status.empty()) ImGui::TextWrapped("%s", state.status.c_str());
}

}  // namespace prism3d::ui
