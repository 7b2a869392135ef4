#include "ui/imgui_layer.hpp"

#include <glad/gl.h>
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "core/common/error.hpp"

namespace prism3d::ui {

ImGuiLayer::ImGuiLayer() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layouts are computed, nothing to persist
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;
  if (!ImGui_ImplOpenGL3_Init("#version 330")) {
    ImGui::DestroyContext();
    throw Error("imgui: OpenGL3 renderer backend failed to initialise");
  }
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::set_scale(float scale) {
  scale = std::clamp(std::isfinite(scale) ? scale : 1.0f, 0.5f, 4.0f);
  if (scale == scale_) return;
  scale_ = scale;
  ImGuiIO& io = ImGui::GetIO();
  const bool uploaded = io.Fonts->TexID != nullptr;
  if (uploaded) ImGui_ImplOpenGL3_DestroyFontsTexture();
  io.Fonts->Clear();
  ImFontConfig font;
  font.SizePixels = std::round(13.0f * scale);  // ImGui's default font, at the scaled size
  io.Fonts->AddFontDefault(&font);
  if (uploaded) ImGui_ImplOpenGL3_CreateFontsTexture();
  ImGuiStyle& style = ImGui::GetStyle();
  style = ImGuiStyle();
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 0.0f;
  style.ScaleAllSizes(scale);
}

void ImGuiLayer::set_headless_input(int width, int height, float dt) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = dt;
  io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
}

void ImGuiLayer::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame(int width, int height) {
  ImGui::Render();
  glViewport(0, 0, width, height);
  glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

}  // namespace prism3d::ui
