#pragma once
// Lines and points over the splats: camera frusta, exposure paths, knots, SfM points.
#include <Eigen/Core>
#include <vector>

#include "core/render/camera.hpp"
#include "ui/gl/handle.hpp"
#include "ui/gl/program.hpp"

namespace prism3d::ui {

struct OverlayVertex {
  float x, y, z;
  float r, g, b, a;
};

struct OverlayBatch {
  std::vector<OverlayVertex> lines;  // pairs
  std::vector<OverlayVertex> points;
  std::vector<OverlayVertex> big_points;  // knots

  void line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& c);
  void point(const Eigen::Vector3d& p, const Eigen::Vector4f& c, bool big = false);
  // A pyramid from the camera centre to the image corners at `depth` (world units).
  void frustum(const Eigen::Matrix4d& T_wc, const render::Camera& intrinsics, double depth, const Eigen::Vector4f& c);
  void clear() {
    lines.clear();
    points.clear();
    big_points.clear();
  }
};

class OverlayRenderer {
 public:
  OverlayRenderer();
  // Draws into the bound framebuffer with depth testing among the overlay primitives.
  void draw(const OverlayBatch& batch, const render::Camera& cam, float near_plane, float far_plane);

 private:
  void draw_vertices(const std::vector<OverlayVertex>& v, GLenum mode, float point_size);
  gl::Program program_;
  gl::VertexArrayHandle vao_;
  gl::BufferHandle vbo_;
};

}  // namespace prism3d::ui
