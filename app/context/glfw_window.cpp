#include "app/context/glfw_window.hpp"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/context/gl_context.hpp"
#include "core/common/error.hpp"

namespace prism3d::app {
namespace {

std::string g_last_glfw_error;  // GLFW reports errors through a C callback only

void on_glfw_error(int code, const char* text) {
  g_last_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text ? text : "");
}

}  // namespace

GlfwWindow::GlfwWindow(const std::string& title, std::optional<WindowSize> exact,
                       std::optional<WindowSize> remembered) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw Error("window: cannot initialise GLFW (" + g_last_glfw_error + ")");
  GLFWmonitor* monitor = glfwGetPrimaryMonitor();
  if (monitor) glfwGetMonitorWorkarea(monitor, &work_area_.x, &work_area_.y, &work_area_.width, &work_area_.height);
  WindowSize size;
  if (exact) {
    size = *exact;
  } else {
    float sx = 1, sy = 1;
    if (monitor) glfwGetMonitorContentScale(monitor, &sx, &sy);
    const float scale = std::clamp(std::max(sx, sy), 1.0f, 4.0f);
    const WindowSize want = remembered ? *remembered
                                       : WindowSize{int(std::lround(kDefaultWindowSize.width * scale)),
                                                    int(std::lround(kDefaultWindowSize.height * scale))};
    size = fit_window_size(want, work_area_);
  }
  const int width = size.width, height = size.height;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = g_last_glfw_error;
    glfwTerminate();
    throw Error("window: cannot open a GL 3.3 core window (" + why + ")");
  }
  if (!exact && work_area_.width > 0)  // centred in the work area (window managers may override)
    glfwSetWindowPos(window_, work_area_.x + std::max(0, (work_area_.width - width) / 2),
                     work_area_.y + std::max(0, (work_area_.height - height) / 2));
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  if (!gladLoadGL(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress))) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw Error("window: could not load OpenGL functions");
  }
}

GlfwWindow::~GlfwWindow() {
  shutdown_imgui();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::on_key(GLFWwindow* w, int key, int, int action, int) {
  auto* self = static_cast<GlfwWindow*>(glfwGetWindowUserPointer(w));
  if (self && action == GLFW_PRESS && key >= 0) self->pressed_this_poll_.push_back(key);
}

void GlfwWindow::init_imgui() {
  // Installed first: the ImGui backend chains to the callback it finds.
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, on_key);
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  imgui_ = true;
}

void GlfwWindow::shutdown_imgui() {
  // The platform backend needs the ImGui context; if it is already gone, only skip the cleanup.
  if (imgui_ && ImGui::GetCurrentContext()) ImGui_ImplGlfw_Shutdown();
  imgui_ = false;
}

bool GlfwWindow::should_close() const { return glfwWindowShouldClose(window_); }
void GlfwWindow::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

void GlfwWindow::begin_frame() {
  if (imgui_) {
    ImGuiIO& io = ImGui::GetIO();
    for (int k : held_for_a_frame_)
      if (k < int(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[k] = glfwGetKey(window_, k) == GLFW_PRESS;
  }
  held_for_a_frame_.clear();
  pressed_this_poll_.clear();
  glfwPollEvents();
  if (!imgui_) return;
  ImGui_ImplGlfw_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  for (int k : pressed_this_poll_) {
    if (k >= int(IM_ARRAYSIZE(io.KeysDown)) || io.KeysDown[k]) continue;
    io.KeysDown[k] = true;
    held_for_a_frame_.push_back(k);
  }
}

void GlfwWindow::swap() { glfwSwapBuffers(window_); }

int GlfwWindow::framebuffer_width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}
int GlfwWindow::framebuffer_height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

WindowSize GlfwWindow::size() const {
  WindowSize s;
  glfwGetWindowSize(window_, &s.width, &s.height);
  return s;
}

float GlfwWindow::content_scale() const {
  float sx = 1, sy = 1;
  glfwGetWindowContentScale(window_, &sx, &sy);
  return std::max(sx, sy);
}

std::string GlfwWindow::description() const {
  const WindowSize s = size();
  char line[160];
  std::snprintf(line, sizeof line, "window %dx%d (work area %dx%d, content scale %.2f, ", s.width, s.height,
                work_area_.width, work_area_.height, content_scale());
  return line + current_gl_description() + ")";
}

}  // namespace prism3d::app
