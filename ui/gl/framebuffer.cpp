#include "ui/gl/framebuffer.hpp"

#include <cstring>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::ui::gl {

bool Framebuffer::resize(int width, int height) {
  if (width < 1 || height < 1)
    throw Error("framebuffer: invalid size " + std::to_string(width) + "x" + std::to_string(height));
  if (fbo_ && width == width_ && height == height_) return false;
  width_ = width;
  height_ = height;
  color_ = make_texture();
  glBindTexture(GL_TEXTURE_2D, color_.id());
  if (format_ == Format::kRgba32f)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
  else
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  // Float targets are resolved with texelFetch; linear filtering is only for display.
  const GLint filter = format_ == Format::kRgba32f ? GL_NEAREST : GL_LINEAR;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  GLuint rb = 0;
  glGenRenderbuffers(1, &rb);
  depth_ = RenderbufferHandle(rb);
  glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  GLuint fb = 0;
  glGenFramebuffers(1, &fb);
  fbo_ = FramebufferHandle(fb);
  GLint prev = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_.id(), 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(prev));
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw Error("framebuffer: incomplete (status 0x" + std::to_string(status) + ")");
  return true;
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glViewport(0, 0, width_, height_);
}

std::vector<float> Framebuffer::read_rgba_float() const {
  std::vector<float> px(static_cast<size_t>(width_) * height_ * 4);
  GLint prev = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prev);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, px.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(prev));
  // GL rows start at the bottom; images start at the top.
  const size_t row = static_cast<size_t>(width_) * 4;
  std::vector<float> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    float* a = px.data() + y * row;
    float* b = px.data() + (height_ - 1 - y) * row;
    std::memcpy(tmp.data(), a, row * sizeof(float));
    std::memcpy(a, b, row * sizeof(float));
    std::memcpy(b, tmp.data(), row * sizeof(float));
  }
  return px;
}

std::vector<unsigned char> Framebuffer::read_rgba8() const {
  std::vector<unsigned char> px(static_cast<size_t>(width_) * height_ * 4);
  GLint prev = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &prev);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(prev));
  const size_t row = static_cast<size_t>(width_) * 4;
  std::vector<unsigned char> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    unsigned char* a = px.data() + y * row;
    unsigned char* b = px.data() + (height_ - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return px;
}

FramebufferScope::FramebufferScope() {
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo_);
  glGetIntegerv(GL_VIEWPORT, viewport_);
}

FramebufferScope::~FramebufferScope() {
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(fbo_));
  glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
}

}  // namespace prism3d::ui::gl
