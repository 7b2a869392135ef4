#include "core/train/loss.hpp"

#include <cmath>
#include <stdexcept>

namespace prism3d::train {

PhotometricLossResult PhotometricLoss::compute(int width, int height, const float* rendered, const float* target) {
  PhotometricLossResult out;
  compute_into(width, height, rendered, target, out);
  return out;
}

void PhotometricLoss::compute_into(int width, int height, const float* rendered, const float* target,
                                   PhotometricLossResult& out) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("PhotometricLoss: empty image");
  const std::size_t n = std::size_t(width) * height * 3;
  out.d_image.assign(n, 0.0f);
  const float w_l1 = (1.0f - lambda_) / static_cast<float>(n);
  double l1 = 0.0;
  float* __restrict d = out.d_image.data();
  for (std::size_t i = 0; i < n; ++i) {
    const float diff = rendered[i] - target[i];
    l1 += std::fabs(diff);
    // d|t|/dt = sign(t), with 0 at t = 0 (PyTorch's convention).
    d[i] = diff > 0.0f ? w_l1 : (diff < 0.0f ? -w_l1 : 0.0f);
  }
  out.l1 = l1 / static_cast<double>(n);
  out.ssim = ssim_.compute(width, height, 3, rendered, target, d, -lambda_);
  out.value = (1.0 - lambda_) * out.l1 + lambda_ * (1.0 - out.ssim);
}

RegulariserResult add_mcmc_regularisers(const render::Gaussians& g, float opacity_reg, float scale_reg,
                                        render::GaussianGrads& grads) {
  RegulariserResult out;
  const std::size_t n = g.size();
  if (n == 0) return out;
  if (grads.size() != n || grads.log_scales.size() != g.log_scales.size())
    throw std::invalid_argument("add_mcmc_regularisers: grads do not match the Gaussians");
  double sum_o = 0.0;
  const float wo = opacity_reg / static_cast<float>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double o = 1.0 / (1.0 + std::exp(-double(g.opacity_logits[i])));
    sum_o += o;
    grads.opacity_logits[i] += wo * static_cast<float>(o * (1.0 - o));
  }
  double sum_s = 0.0;
  const std::size_t ns = g.log_scales.size();
  const float ws = scale_reg / static_cast<float>(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const float s = std::exp(g.log_scales[i]);
    sum_s += s;
    grads.log_scales[i] += ws * s;
  }
  out.opacity = sum_o / double(n);
  out.scale = sum_s / double(ns);
  out.value = opacity_reg * out.opacity + scale_reg * out.scale;
  return out;
}

}  // namespace prism3d::train
