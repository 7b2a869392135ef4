#include "ui/gl/program.hpp"

#include <vector>

#include "core/common/error.hpp"
#include "ui/gl/shader_sources.hpp"

namespace prism3d::ui::gl {
namespace {

GLuint compile(GLenum type, const std::string& name) {
  const char* src = find_shader_source(name);
  if (!src) throw Error("shader '" + name + "': not embedded (is it in shaders/?)");
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len) + 1, '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw Error("shader '" + name + "': compile failed: " + log.data());
  }
  return s;
}

}  // namespace

Program::Program(const std::string& vertex_name, const std::string& fragment_name) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertex_name);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment_name);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::vector<char> log(static_cast<size_t>(len) + 1, '\0');
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw Error("program '" + vertex_name + "' + '" + fragment_name + "': link failed: " + log.data());
  }
  id_ = ProgramHandle(p);
}

GLint Program::location(const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  GLint loc = glGetUniformLocation(id_.id(), name);
  locations_.emplace(name, loc);
  return loc;
}

}  // namespace prism3d::ui::gl
