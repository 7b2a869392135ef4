#pragma once
// The physical blur model (docs/method.md#blur-model): a blurry image is the mean of n sharp renders along
// the exposure trajectory, each composited over the same background. Backward sends (1/n)·dL/dI
// to every virtual view and returns each view's pose gradient.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/render/rasterizer.hpp"

namespace prism3d::train {

struct BlurRender {
  int width = 0;
  int height = 0;
  std::vector<float> blurred;         // [H][W][3] mean of the n renders
  std::vector<render::Render> views;  // kept for backward
};

struct BlurBackward {
  // dL/d(delta) of each view's world-to-camera left perturbation (rasterizer convention).
  std::vector<Eigen::Matrix<double, 6, 1>> d_pose;
  Eigen::Vector3f d_background = Eigen::Vector3f::Zero();
};

BlurRender render_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                          std::span<const render::Camera> views, const render::RenderOptions& opt);
// Sets out.blurred (and the size) to the mean of out.views: render_blurred's second half.
void average_views(BlurRender& out);

// Adds the Gaussian gradients of all views into `grads`; `stats` may be null. Each view's image
// gets (1/n)·d_blurred, plus d_views[k] when per-view terms are given (the event loss).
BlurBackward backward_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                              std::span<const render::Camera> views, const render::RenderOptions& opt,
                              const BlurRender& fwd, std::span<const float> d_blurred, render::GaussianGrads& grads,
                              render::ScreenStats* stats, std::span<const std::vector<float>> d_views = {});

}  // namespace prism3d::train
