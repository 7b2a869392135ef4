#pragma once
// A linked GLSL program built from embedded shaders/ files, with cached uniform locations.
#include <Eigen/Core>
#include <string>
#include <unordered_map>

#include "ui/gl/handle.hpp"

namespace prism3d::ui::gl {

class Program {
 public:
  Program() = default;
  // Throws prism3d::Error with the shader name and the driver's log on a compile/link failure.
  Program(const std::string& vertex_name, const std::string& fragment_name);

  void use() const { glUseProgram(id_.id()); }
  GLuint id() const { return id_.id(); }
  GLint location(const char* name);

  void set(const char* name, int v) { glUniform1i(location(name), v); }
  void set(const char* name, float v) { glUniform1f(location(name), v); }
  void set(const char* name, const Eigen::Vector2f& v) { glUniform2f(location(name), v.x(), v.y()); }
  void set(const char* name, const Eigen::Vector3f& v) { glUniform3f(location(name), v.x(), v.y(), v.z()); }
  void set(const char* name, const Eigen::Vector4f& v) { glUniform4f(location(name), v.x(), v.y(), v.z(), v.w()); }
  // Eigen is column-major like GLSL, so no transpose.
  void set(const char* name, const Eigen::Matrix3f& m) { glUniformMatrix3fv(location(name), 1, GL_FALSE, m.data()); }
  void set(const char* name, const Eigen::Matrix4f& m) { glUniformMatrix4fv(location(name), 1, GL_FALSE, m.data()); }

 private:
  ProgramHandle id_;
  std::unordered_map<std::string, GLint> locations_;
};

}  // namespace prism3d::ui::gl
