#pragma once
// An offscreen render target: one colour texture (RGBA8 or RGBA32F) plus a depth renderbuffer.
// Rendering into our own FBO makes the same code work in a window, EGL and OSMesa.
#include <vector>

#include "ui/gl/handle.hpp"

namespace prism3d::ui::gl {

class Framebuffer {
 public:
  enum class Format { kRgba8, kRgba32f };

  Framebuffer() = default;
  explicit Framebuffer(Format format) : format_(format) {}

  // (Re)allocates when the size changed; returns true when it did.
  bool resize(int width, int height);
  void bind() const;  // binds and sets the viewport to the whole target
  int width() const { return width_; }
  int height() const { return height_; }
  GLuint texture() const { return color_.id(); }
  GLuint id() const { return fbo_.id(); }

  // Top row first (image order), RGBA.
  std::vector<float> read_rgba_float() const;
  std::vector<unsigned char> read_rgba8() const;

 private:
  Format format_ = Format::kRgba8;
  int width_ = 0, height_ = 0;
  FramebufferHandle fbo_;
  TextureHandle color_;
  RenderbufferHandle depth_;
};

// Saves the bound draw framebuffer and viewport and restores them on scope exit, so a view can
// render into its own target in the middle of an ImGui frame.
class FramebufferScope {
 public:
  FramebufferScope();
  ~FramebufferScope();
  FramebufferScope(const FramebufferScope&) = delete;
  FramebufferScope& operator=(const FramebufferScope&) = delete;

 private:
  GLint fbo_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
};

}  // namespace prism3d::ui::gl
