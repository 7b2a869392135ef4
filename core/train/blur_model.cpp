#include "core/train/blur_model.hpp"

#include "core/common/error.hpp"

#include <stdexcept>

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

namespace {

// view_grad(k, d_view) writes view k's image gradient into d_view.
template <typename ViewGrad>
BlurBackward backward_views(render::Rasterizer& rasterizer, const render::Gaussians& g,
                            std::span<const render::Camera> views, const render::RenderOptions& opt,
                            const BlurRender& fwd, size_t pixels, render::GaussianGrads& grads,
                            render::ScreenStats* stats, ViewGrad&& view_grad) {
  std::vector<float> d_view(pixels);
  BlurBackward out;
  out.d_pose.reserve(views.size());
  for (size_t k = 0; k < views.size(); ++k) {
    view_grad(k, d_view);
    render::RenderGradIn in;
    in.d_color = d_view.data();
    auto r = rasterizer.backward(g, views[k], opt, fwd.views[k], in, grads, stats);
    out.d_pose.push_back(r.d_pose);
    out.d_background += r.d_background;
  }
  return out;
}

}  // namespace

BlurBackward backward_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                              std::span<const render::Camera> views,
                              const render::RenderOptions& opt, const BlurRender& fwd,
                              std::span<const float> d_blurred, render::GaussianGrads& grads,
                              render::ScreenStats* stats) {
  if (d_blurred.size() != fwd.blurred.size())
    throw std::invalid_argument("backward_blurred: gradient size does not match the image");
  const float inv_n = 1.0f / static_cast<float>(views.size());
  bool filled = false;  // every view gets the same (1/n)·dL/dI_blur: fill the buffer once
  return backward_views(rasterizer, g, views, opt, fwd, d_blurred.size(), grads, stats,
                        [&](size_t, std::vector<float>& d) {
                          if (filled) return;
                          for (size_t i = 0; i < d.size(); ++i) d[i] = d_blurred[i] * inv_n;
                          filled = true;
                        });
}

BlurBackward backward_blurred_with_view_grads(render::Rasterizer& rasterizer, const render::Gaussians& g,
                                              std::span<const render::Camera> views,
                                              const render::RenderOptions& opt, const BlurRender& fwd,
                                              std::span<const float> d_blurred,
                                              const std::vector<std::vector<float>>& d_views,
                                              render::GaussianGrads& grads, render::ScreenStats* stats) {
  if (d_blurred.size() != fwd.blurred.size() || d_views.size() != views.size())
    throw Error("backward_blurred_with_view_grads: gradient sizes do not match the views");
  const float inv_n = 1.0f / static_cast<float>(views.size());
  return backward_views(rasterizer, g, views, opt, fwd, d_blurred.size(), grads, stats,
                        [&](size_t k, std::vector<float>& d) {
                          if (d_views[k].size() != d.size())
                            throw Error("backward_blurred_with_view_grads: view gradient size");
                          for (size_t i = 0; i < d.size(); ++i) d[i] = d_blurred[i] * inv_n + d_views[k][i];
                        });
}

}  // namespace prism3d::train
