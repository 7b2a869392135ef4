#include "ui/render/overlay_renderer.hpp"

#include <cstddef>

#include "ui/render/projection.hpp"

namespace prism3d::ui {

void OverlayBatch::line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector4f& c) {
  lines.push_back({float(a.x()), float(a.y()), float(a.z()), c[0], c[1], c[2], c[3]});
  lines.push_back({float(b.x()), float(b.y()), float(b.z()), c[0], c[1], c[2], c[3]});
}

void OverlayBatch::point(const Eigen::Vector3d& p, const Eigen::Vector4f& c, bool big) {
  (big ? big_points : points).push_back({float(p.x()), float(p.y()), float(p.z()), c[0], c[1], c[2], c[3]});
}

void OverlayBatch::frustum(const Eigen::Matrix4d& T_wc, const render::Camera& k, double depth,
                           const Eigen::Vector4f& c) {
  const Eigen::Vector3d o = T_wc.block<3, 1>(0, 3);
  const double w = k.width > 0 ? k.width : 4, h = k.height > 0 ? k.height : 3;
  const double fx = k.fx > 0 ? k.fx : w, fy = k.fy > 0 ? k.fy : w;
  const double cx = k.fx > 0 ? k.cx : w / 2, cy = k.fy > 0 ? k.cy : h / 2;
  Eigen::Vector3d corner[4];
  const double px[4] = {0, w, w, 0}, py[4] = {0, 0, h, h};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d ray((px[i] - cx) / fx * depth, (py[i] - cy) / fy * depth, depth);
    corner[i] = T_wc.topLeftCorner<3, 3>() * ray + o;
  }
  for (int i = 0; i < 4; ++i) {
    line(o, corner[i], c);
    line(corner[i], corner[(i + 1) % 4], c);
  }
  // A tick on the top edge shows which way is up in the image.
  line(0.5 * (corner[0] + corner[1]), 0.5 * (corner[0] + corner[1]) + 0.15 * (corner[0] - corner[3]), c);
}

OverlayRenderer::OverlayRenderer() : program_("lines.vert", "lines.frag") {
  vao_ = gl::make_vertex_array();
  vbo_ = gl::make_buffer();
  glBindVertexArray(vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex),
                        reinterpret_cast<void*>(offsetof(OverlayVertex, r)));
  glBindVertexArray(0);
}

void OverlayRenderer::draw_vertices(const std::vector<OverlayVertex>& v, GLenum mode, float point_size) {
  if (v.empty()) return;
  program_.set("u_point_size", point_size);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_.id());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(OverlayVertex)), v.data(), GL_STREAM_DRAW);
  glDrawArrays(mode, 0, static_cast<GLsizei>(v.size()));
}

void OverlayRenderer::draw(const OverlayBatch& batch, const render::Camera& cam, float n, float f) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_PROGRAM_POINT_SIZE);
  program_.use();
  program_.set("u_view_proj", view_projection(cam, n, f));
  glBindVertexArray(vao_.id());
  draw_vertices(batch.points, GL_POINTS, 2.0f);
  draw_vertices(batch.lines, GL_LINES, 1.0f);
  draw_vertices(batch.big_points, GL_POINTS, 6.0f);
  glBindVertexArray(0);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
}

}  // namespace prism3d::ui
