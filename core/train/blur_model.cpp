#include "core/train/blur_model.hpp"

#include "core/common/error.hpp"

#include <stdexcept>
#include <string>

namespace prism3d::train {

BlurRender render_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                          std::span<const render::Camera> views, const render::RenderOptions& opt) {
  if (views.empty()) throw std::invalid_argument("render_blurred: no virtual views");
  BlurRender out;
  out.views = rasterizer.forward_batch(g, views, opt);
  average_views(out);
  return out;
}

void average_views(BlurRender& out) {
  if (out.views.empty()) throw std::invalid_argument("average_views: no virtual views");
  out.width = out.views.front().width;
  out.height = out.views.front().height;
  out.blurred.assign(static_cast<size_t>(out.width) * out.height * 3, 0.0f);
  const float inv_n = 1.0f / static_cast<float>(out.views.size());
  for (const auto& v : out.views) {
    const float* c = v.color.data();
    float* b = out.blurred.data();
    for (size_t i = 0; i < out.blurred.size(); ++i) b[i] += c[i] * inv_n;
  }
}

BlurBackward backward_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                              std::span<const render::Camera> views, const render::RenderOptions& opt,
                              const BlurRender& fwd, std::span<const float> d_blurred, render::GaussianGrads& grads,
                              render::ScreenStats* stats, std::span<const std::vector<float>> d_views,
                              std::span<const float> weights) {
  if (d_blurred.size() != fwd.blurred.size())
    throw Error("backward_blurred: the image gradient does not match the blurred image's size");
  if (!d_views.empty() && d_views.size() != views.size())
    throw Error("backward_blurred: one extra gradient per virtual view expected");
  if (!weights.empty() && weights.size() != views.size())
    throw Error("backward_blurred: one weight per virtual view expected");
  const float inv_n = 1.0f / static_cast<float>(views.size());
  std::vector<float> d_view(d_blurred.size());
  // Without per-view terms or weights every view gets the same (1/n) dL/dI_blur: fill it once.
  const bool per_view = !d_views.empty() || !weights.empty();
  if (!per_view)
    for (size_t i = 0; i < d_view.size(); ++i) d_view[i] = d_blurred[i] * inv_n;
  BlurBackward out;
  out.d_pose.reserve(views.size());
  for (size_t k = 0; k < views.size(); ++k) {
    const float w = weights.empty() ? 1.0f : weights[k];
    if (w == 0.0f) {
      out.d_pose.push_back(Eigen::Matrix<double, 6, 1>::Zero());
      continue;
    }
    if (!d_views.empty() && d_views[k].size() != d_view.size())
      throw Error("backward_blurred: view gradient " + std::to_string(k) + " has the wrong size");
    if (per_view)
      for (size_t i = 0; i < d_view.size(); ++i)
        d_view[i] = w * (d_blurred[i] * inv_n + (d_views.empty() ? 0.0f : d_views[k][i]));
    render::RenderGradIn in;
    in.d_color = d_view.data();
    auto r = rasterizer.backward(g, views[k], opt, fwd.views[k], in, grads, stats);
    out.d_pose.push_back(r.d_pose);
    out.d_background += r.d_background;
  }
  return out;
}

}  // namespace prism3d::train
