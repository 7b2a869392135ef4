#pragma once
// Draws Gaussians as instanced EWA splats (shaders/splat.*) into a float accumulation target and
// resolves it for display (colour, depth, alpha) or draws their centres as points.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/common/enum_names.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "ui/gl/framebuffer.hpp"
#include "ui/gl/handle.hpp"
#include "ui/gl/program.hpp"

namespace prism3d::ui {

enum class RenderMode { kColor = 0, kDepth = 1, kAlpha = 2, kCenters = 3 };
PRISM3D_ENUM_NAMES(RenderMode, {RenderMode::kColor, "colour"}, {RenderMode::kDepth, "depth"},
                   {RenderMode::kAlpha, "alpha"}, {RenderMode::kCenters, "centres"}, {RenderMode::kColor, "color"},
                   {RenderMode::kCenters, "centers"})

struct SplatStyle {
  RenderMode mode = RenderMode::kColor;
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
  int sh_degree = 3;
  float near_plane = 0.01f;
  float eps2d = 0.3f;
  float point_size = 2.0f;
};

class SplatRenderer {
 public:
  SplatRenderer();  // needs a current GL 3.3 context

  // Copies the scene to the GPU (call only when the snapshot's gaussians_version changed).
  void upload(const render::Gaussians& g);
  // 0 hides a Gaussian (crop box preview, pending delete); empty = all visible.
  void set_visibility(std::vector<std::uint8_t> visible);
  std::size_t size() const { return count_; }
  std::size_t drawn() const { return order_.size(); }

  // Renders the view into `display` (RGBA8, colour composited over the background); `accum`
  // is the RGBA32F working target (premultiplied sum, alpha = 1 - T). Both are resized to cam.
  void render(const render::Camera& cam, const SplatStyle& style, gl::Framebuffer& accum, gl::Framebuffer& display);

 private:
  void sort_if_needed(const render::Camera& cam, float near_plane);

  gl::Program splat_, resolve_, centers_;
  gl::TextureHandle data_;
  gl::BufferHandle index_buffer_;
  gl::VertexArrayHandle vao_, empty_vao_;
  int tex_width_ = 4096;
  std::size_t count_ = 0;
  std::vector<float> means_;
  std::vector<std::uint8_t> visible_;
  std::vector<std::uint32_t> order_;
  bool order_dirty_ = true;
  Eigen::Matrix3d sorted_R_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sorted_t_ = Eigen::Vector3d::Zero();
  Eigen::Vector2f depth_range_ = Eigen::Vector2f(0, 1);
};

}  // namespace prism3d::ui
