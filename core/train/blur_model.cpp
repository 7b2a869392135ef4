#include "core/train/blur_model.hpp"

#include <stdexcept>

namespace prism3d::train {

BlurRender render_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                          std::span<const render::Camera> views, const render::RenderOptions& opt) {
  if (views.empty()) throw std::invalid_argument("render_blurred: no virtual views");
  BlurRender out;
  out.views = rasterizer.forward_batch(g, views, opt);
  out.width = out.views.front().width;
  out.height = out.views.front().height;
  out.blurred.assign(static_cast<size_t>(out.width) * out.height * 3, 0.0f);
  const float inv_n = 1.0f / static_cast<float>(views.size());
  for (const auto& v : out.views) {
    const float* c = v.color.data();
    float* b = out.blurred.data();
    for (size_t i = 0; i < out.blurred.size(); ++i) b[i] += c[i] * inv_n;
  }
  return out;
}

BlurBackward backward_blurred(render::Rasterizer& rasterizer, const render::Gaussians& g,
                              std::span<const render::Camera> views,
                              const render::RenderOptions& opt, const BlurRender& fwd,
                              std::span<const float> d_blurred, render::GaussianGrads& grads,
                              render::ScreenStats* stats) {
  if (d_blurred.size() != fwd.blurred.size())
    throw std::invalid_argument("backward_blurred: gradient size does not match the image");
  const float inv_n = 1.0f / static_cast<float>(views.size());
  std::vector<float> d_view(d_blurred.size());
  for (size_t i = 0; i < d_view.size(); ++i) d_view[i] = d_blurred[i] * inv_n;
  BlurBackward out;
  out.d_pose.reserve(views.size());
  for (size_t k = 0; k < views.size(); ++k) {
    render::RenderGradIn in;
    in.d_color = d_view.data();
    auto r = rasterizer.backward(g, views[k], opt, fwd.views[k], in, grads, stats);
    out.d_pose.push_back(r.d_pose);
    out.d_background += r.d_background;
  }
  return out;
}

}  // namespace prism3d::train
