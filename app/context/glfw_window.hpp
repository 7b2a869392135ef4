#pragma once
// A GLFW window with a GL 3.3 core context and ImGui's GLFW platform backend, for `prism3d view`.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/context/window_settings.hpp"

struct GLFWwindow;

namespace prism3d::app {

class GlfwWindow {
 public:
  // Throws prism3d::Error when there is no display or no GL 3.3 core context. Current on return.
  // `exact`: that client size. Otherwise `remembered` (or kDefaultWindowSize times the
  // monitor's content scale) fitted into the primary monitor's work area, centred in it.
  GlfwWindow(const std::string& title, std::optional<WindowSize> exact, std::optional<WindowSize> remembered = {});
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  // Call once an ImGui context exists (after ui::ImGuiLayer is made).
  void init_imgui();
  // Before the ImGui context is destroyed (ui::ImGuiLayer's destructor).
  void shutdown_imgui();
  bool should_close() const;
  void request_close();
  // Polls events and starts the ImGui platform frame (display size, mouse, keys, time).
  void begin_frame();
  void swap();
  int framebuffer_width() const;
  int framebuffer_height() const;
  // The client size in screen coordinates (what to remember for the next start).
  WindowSize size() const;
  // The window's content scale (HiDPI: 2 on a 200 % display), for ImGuiLayer::set_scale.
  float content_scale() const;
  std::string description() const;

 private:
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);

  GLFWwindow* window_ = nullptr;
  WorkArea work_area_;
  bool imgui_ = false;
  // ImGui 1.86's GLFW backend sets KeysDown from press/release callbacks, so a key pressed and
  // released within one poll (a quick tap, xdotool) never reaches a frame: such keys are held
  // down for one frame, as the backend already does for mouse buttons.
  std::vector<int> pressed_this_poll_, held_for_a_frame_;
};

}  // namespace prism3d::app
