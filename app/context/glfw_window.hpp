#pragma once
// A GLFW window with a GL 3.3 core context and ImGui's GLFW platform backend, for `prism3d view`.
#include <memory>
#include <string>

struct GLFWwindow;

namespace prism3d::app {

class GlfwWindow {
 public:
  // Throws prism3d::Error when there is no display or no GL 3.3 core context. Current on return.
  GlfwWindow(const std::string& title, int width, int height);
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
  std::string description() const;

 private:
  GLFWwindow* window_ = nullptr;
  bool imgui_ = false;
};

}  // namespace prism3d::app
