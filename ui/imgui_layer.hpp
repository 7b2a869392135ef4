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

  // HiDPI: fonts rasterised at 13 * scale pixels and every style size scaled (the window's
  // content scale; headless pictures may ask for one too). Call between frames.
  void set_scale(float scale);
  float scale() const { return scale_; }
  // Headless frames have no platform backend: a fixed display size, no mouse, 60 Hz.
  static void set_headless_input(int width, int height, float dt = 1.0f / 60.0f);
  void begin_frame();
  // Renders the frame into the bound framebuffer (cleared first) of size width x height.
  void end_frame(int width, int height);

 private:
  float scale_ = 1.0f;
};

}  // namespace prism3d::ui
