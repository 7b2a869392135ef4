#pragma once
// The physical blur model (docs/method.md#blur-model): a blurry image is the mean of n sharp renders along
// the exposure trajectory, each composited over the same background. Backward sends (1/n)·dL/dI
// to every virtual view and returns each view's pose gradient.
#include <Eigen/Core>
#include <algorithm>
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
// gets (1/n)·d_blurred, plus d_views[k] when per-view terms are given (the event loss). With
// `weights` (one per view), view k's gradient is scaled by weights[k] and a view of weight 0 is
// not backpropagated at all (its d_pose is zero): see stratified_view_weights().
BlurBackward backward_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                              std::span<const render::Camera> views, const render::RenderOptions& opt,
                              const BlurRender& fwd, std::span<const float> d_blurred, render::GaussianGrads& grads,
                              render::ScreenStats* stats, std::span<const std::vector<float>> d_views = {},
                              std::span<const float> weights = {});

// Weights for backpropagating `k` of `n` virtual views (docs/method.md#backward-subset): the n
// views are cut into k runs of consecutive views, one view per run is drawn uniformly with
// `draw(run_size)` (returning 0..run_size-1) and weighted by its run's size, the others get 0.
// Every view is drawn with probability 1 / run size, so the weighted sum of the drawn views'
// gradients is an unbiased estimate of the sum over all n. k <= 0 or k >= n: every weight is 1.
template <class Draw>
std::vector<float> stratified_view_weights(int n, int k, Draw&& draw) {
  std::vector<float> w(static_cast<size_t>(n), 1.0f);
  if (k <= 0 || k >= n) return w;
  std::fill(w.begin(), w.end(), 0.0f);
  for (int r = 0; r < k; ++r) {
    const int begin = n * r / k, end = n * (r + 1) / k;
    w[static_cast<size_t>(begin + draw(end - begin))] = static_cast<float>(end - begin);
  }
  return w;
}

}  // namespace prism3d::train
