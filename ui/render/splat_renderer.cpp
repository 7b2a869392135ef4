#include "ui/render/splat_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "ui/render/depth_sort.hpp"
#include "ui/render/projection.hpp"

namespace prism3d::ui {
namespace {

constexpr int kTexelsPerGaussian = 15;

float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }

}  // namespace

SplatRenderer::SplatRenderer()
    : splat_("splat.vert", "splat.frag"),
      resolve_("fullscreen.vert", "resolve.frag"),
      centers_("centers.vert", "lines.frag") {
  vao_ = gl::make_vertex_array();
  empty_vao_ = gl::make_vertex_array();
  index_buffer_ = gl::make_buffer();
  data_ = gl::make_texture();
  glBindVertexArray(vao_.id());
  glBindBuffer(GL_ARRAY_BUFFER, index_buffer_.id());
  glEnableVertexAttribArray(0);
  glVertexAttribIPointer(0, 1, GL_UNSIGNED_INT, sizeof(std::uint32_t), nullptr);
  glVertexAttribDivisor(0, 1);
  glBindVertexArray(0);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  tex_width_ = std::min(4096, std::max(1, max_size));
}

void SplatRenderer::upload(const render::Gaussians& g) {
  count_ = g.size();
  means_ = g.means;
  visible_.clear();
  order_dirty_ = true;
  const size_t texels = std::max<size_t>(1, count_ * kTexelsPerGaussian);
  const size_t rows = (texels + tex_width_ - 1) / tex_width_;
  std::vector<float> data(rows * tex_width_ * 4, 0.0f);
  const bool has_rest = g.sh_rest.size() == count_ * render::kShRestCoeffs * 3;
  for (size_t i = 0; i < count_; ++i) {
    float* d = data.data() + i * kTexelsPerGaussian * 4;
    d[0] = g.means[3 * i];
    d[1] = g.means[3 * i + 1];
    d[2] = g.means[3 * i + 2];
    d[3] = sigmoid(g.opacity_logits[i]);
    // Sigma = (R S)(R S)^T from the normalised quaternion and exp(log_scale), in double.
    Eigen::Vector4d q(g.quats[4 * i], g.quats[4 * i + 1], g.quats[4 * i + 2], g.quats[4 * i + 3]);
    const double qn = q.norm();
    q = qn > 0 ? Eigen::Vector4d(q / qn) : Eigen::Vector4d(1, 0, 0, 0);
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    Eigen::Matrix3d R;
    R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y), 2 * (x * y + w * z),
        1 - 2 * (x * x + z * z), 2 * (y * z - w * x), 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
    const Eigen::Vector3d s(std::exp(g.log_scales[3 * i]), std::exp(g.log_scales[3 * i + 1]),
                            std::exp(g.log_scales[3 * i + 2]));
    const Eigen::Matrix3d M = R * s.asDiagonal();
    const Eigen::Matrix3d S = M * M.transpose();
    d[4] = float(S(0, 0));
    d[5] = float(S(0, 1));
    d[6] = float(S(0, 2));
    d[7] = float(S(1, 1));
    d[8] = float(S(1, 2));
    d[9] = float(S(2, 2));
    float* sh = d + 12;
    for (int c = 0; c < 3; ++c) sh[c] = g.sh0[3 * i + c];
    if (has_rest) std::copy_n(g.sh_rest.data() + i * render::kShRestCoeffs * 3, render::kShRestCoeffs * 3, sh + 3);
  }
  glBindTexture(GL_TEXTURE_2D, data_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, tex_width_, static_cast<GLsizei>(rows), 0, GL_RGBA, GL_FLOAT, data.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

void SplatRenderer::set_visibility(std::vector<std::uint8_t> visible) {
  visible_ = std::move(visible);
  order_dirty_ = true;
}

void SplatRenderer::sort_if_needed(const render::Camera& cam, float near_plane) {
  if (!order_dirty_ && cam.R == sorted_R_ && cam.t == sorted_t_) return;
  DepthSortInput in;
  in.means = means_.data();
  in.count = count_;
  in.view_row_z = cam.R.row(2).transpose().cast<float>();
  in.view_t_z = static_cast<float>(cam.t.z());
  in.near_plane = near_plane;
  in.visible = visible_.size() == count_ ? visible_.data() : nullptr;
  order_ = sort_back_to_front(in);
  // Depth ramp for the depth mode: 2nd..98th percentile of the visible depths.
  if (!order_.empty()) {
    auto depth_of = [&](std::uint32_t i) {
      const float* m = means_.data() + 3 * i;
      return in.view_row_z.dot(Eigen::Vector3f(m[0], m[1], m[2])) + in.view_t_z;
    };
    const size_t n = order_.size();
    depth_range_ = Eigen::Vector2f(depth_of(order_[n - 1 - (n - 1) * 2 / 100]), depth_of(order_[(n - 1) * 2 / 100]));
  }
  glBindBuffer(GL_ARRAY_BUFFER, index_buffer_.id());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(order_.size() * sizeof(std::uint32_t)), order_.data(),
               GL_DYNAMIC_DRAW);
  sorted_R_ = cam.R;
  sorted_t_ = cam.t;
  order_dirty_ = false;
}

void SplatRenderer::render(const render::Camera& cam, const SplatStyle& style, gl::Framebuffer& accum,
                           gl::Framebuffer& display) {
  gl::FramebufferScope keep;
  accum.resize(cam.width, cam.height);
  display.resize(cam.width, cam.height);
  sort_if_needed(cam, style.near_plane);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);

  if (style.mode == RenderMode::kCenters) {
    display.bind();
    glClearColor(style.background.x(), style.background.y(), style.background.z(), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_BLEND);
    glEnable(GL_PROGRAM_POINT_SIZE);
    centers_.use();
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, data_.id());
    centers_.set("u_data", 0);
    centers_.set("u_tex_width", tex_width_);
    centers_.set("u_view_proj", view_projection(cam, style.near_plane, 1e4f));
    centers_.set("u_point_size", style.point_size);
    glBindVertexArray(vao_.id());
    glDrawArraysInstanced(GL_POINTS, 0, 1, static_cast<GLsizei>(order_.size()));
    glBindVertexArray(0);
    return;
  }

  accum.bind();
  // Colour starts as the background with alpha 0, so premultiplied back-to-front blending ends
  // at C + T_final * bg, alpha = 1 - T_final (the CPU rasterizer's outputs).
  const Eigen::Vector3f bg = style.mode == RenderMode::kColor ? style.background : Eigen::Vector3f::Zero();
  glClearColor(bg.x(), bg.y(), bg.z(), 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  splat_.use();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, data_.id());
  splat_.set("u_data", 0);
  splat_.set("u_tex_width", tex_width_);
  splat_.set("u_R", Eigen::Matrix3f(cam.R.cast<float>()));
  splat_.set("u_t", Eigen::Vector3f(cam.t.cast<float>()));
  splat_.set("u_center", Eigen::Vector3f(cam.center().cast<float>()));
  splat_.set("u_K", Eigen::Vector4f(float(cam.fx), float(cam.fy), float(cam.cx), float(cam.cy)));
  splat_.set("u_size", Eigen::Vector2f(float(cam.width), float(cam.height)));
  splat_.set("u_eps2d", style.eps2d);
  splat_.set("u_near", style.near_plane);
  splat_.set("u_sh_degree", std::clamp(style.sh_degree, 0, 3));
  splat_.set("u_mode", style.mode == RenderMode::kDepth ? 1 : 0);
  glBindVertexArray(vao_.id());
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(order_.size()));
  glDisable(GL_BLEND);

  display.bind();
  resolve_.use();
  glBindTexture(GL_TEXTURE_2D, accum.texture());
  resolve_.set("u_accum", 0);
  resolve_.set("u_mode", static_cast<int>(style.mode));
  resolve_.set("u_depth_range", depth_range_);
  resolve_.set("u_background", style.background);
  glBindVertexArray(empty_vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
}

}  // namespace prism3d::ui
