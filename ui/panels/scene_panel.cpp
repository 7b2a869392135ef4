#include <imgui.h>

#include <cmath>

#include "ui/panels/panels.hpp"
#include "ui/views/viewport.hpp"

namespace prism3d::ui {

void draw_scene_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport) {
  int mode = static_cast<int>(state.style.mode);
  const char* modes[] = {"colour", "depth", "alpha", "centres"};
  ImGui::Combo("render", &mode, modes, 4);
  state.style.mode = static_cast<RenderMode>(mode);
  ImGui::SliderInt("SH degree", &state.style.sh_degree, 0, 3);
  ImGui::ColorEdit3("background", state.style.background.data(), ImGuiColorEditFlags_NoInputs);
  ImGui::Checkbox("splats", &state.show_splats);
  ImGui::SameLine();
  ImGui::Checkbox("SfM points", &state.show_points);
  ImGui::Checkbox("frusta", &state.show_frusta);
  ImGui::SameLine();
  ImGui::Checkbox("exposure paths", &state.show_paths);
  int nav = viewport.nav().mode == NavCamera::Mode::kFly ? 1 : 0;
  ImGui::RadioButton("orbit", &nav, 0);
  ImGui::SameLine();
  ImGui::RadioButton("fly (WASD)", &nav, 1);
  viewport.nav().mode = nav ? NavCamera::Mode::kFly : NavCamera::Mode::kOrbit;
  if (ImGui::Button("Frame scene") && snap.gaussians) {
    state.look_through = false;
    viewport.frame_scene(snap);
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(state.selected_image < 0);
  ImGui::Checkbox("look through image", &state.look_through);
  ImGui::EndDisabled();
  if (viewport.render_scale() < 1.0)
    ImGui::TextDisabled("viewport at %d%% resolution (%.0f ms/frame)", int(std::lround(100 * viewport.render_scale())),
                        viewport.last_render_ms());
}

}  // namespace prism3d::ui
