#pragma once
// Move-only ownership of one GL object name; the deleter runs only while a context is current,
// which is the caller's contract (ui objects never outlive the context they were made in).
#include <glad/gl.h>

#include <utility>

namespace prism3d::ui::gl {

template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

inline void delete_buffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void delete_texture(GLuint id) { glDeleteTextures(1, &id); }
inline void delete_framebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void delete_renderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void delete_vertex_array(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void delete_program(GLuint id) { glDeleteProgram(id); }

using BufferHandle = Handle<delete_buffer>;
using TextureHandle = Handle<delete_texture>;
using FramebufferHandle = Handle<delete_framebuffer>;
using RenderbufferHandle = Handle<delete_renderbuffer>;
using VertexArrayHandle = Handle<delete_vertex_array>;
using ProgramHandle = Handle<delete_program>;

inline BufferHandle make_buffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return BufferHandle(id);
}
inline TextureHandle make_texture() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return TextureHandle(id);
}
inline VertexArrayHandle make_vertex_array() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return VertexArrayHandle(id);
}

}  // namespace prism3d::ui::gl
