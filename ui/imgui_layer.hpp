#pragma once
// One Dear ImGui context plus its OpenGL3 renderer (the glad-built backend), in the current GL
// context. The platform side (window input or headless display size) is the app's business.
#include <string>

namespace prism3d::ui {

class ImGuiLayer {
 public:
  ImGuiLayer();  // needs a current GL 3.3 context
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Headless frames have no platform backend: a fixed display size, no mouse, 60 Hz.
  static void set_headless_input(int width, int height, float dt = 1.0f / 60.0f);
  void begin_frame();
  // Renders the frame into the bound framebuffer (cleared first) of size width x height.
  void end_frame(int width, int height);
};

}  // namespace prism3d::ui
