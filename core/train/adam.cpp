#include "core/train/adam.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::train {

AdamGroup::AdamGroup(std::size_t row_width, AdamConfig config) : width_(row_width), config_(config) {
  if (row_width == 0) throw std::invalid_argument("AdamGroup: row width must be positive");
}

template <typename P>
void AdamGroup::step_impl(std::span<P> params, std::span<const P> grads) {
  if (params.size() != m_.size() || grads.size() != m_.size())
    throw std::invalid_argument("AdamGroup::step: parameter/gradient/state sizes differ");
  ++step_;
  const double bc1 = 1.0 - std::pow(double(config_.beta1), double(step_));
  const double bc2 = 1.0 - std::pow(double(config_.beta2), double(step_));
  // PyTorch: p -= lr / bc1 * m / (sqrt(v) / sqrt(bc2) + eps).
  const P step_size = static_cast<P>(config_.lr / bc1);
  const float inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bc2));
  const float b1 = config_.beta1, b2 = config_.beta2, eps = config_.eps;
  const P wd = config_.weight_decay;
  P* __restrict p = params.data();
  const P* __restrict g = grads.data();
  float* __restrict m = m_.data();
  float* __restrict v = v_.data();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(m_.size());
  // Element-wise, so threads cannot change the result.
#pragma omp parallel for schedule(static) if (n > (1 << 16))
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const float gi = static_cast<float>(wd != P(0) ? g[i] + wd * p[i] : g[i]);
    m[i] = b1 * m[i] + (1.0f - b1) * gi;
    v[i] = b2 * v[i] + (1.0f - b2) * gi * gi;
    p[i] -= step_size * static_cast<P>(m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + eps));
  }
}

void AdamGroup::step(std::span<float> params, std::span<const float> grads) { step_impl<float>(params, grads); }
void AdamGroup::step(std::span<double> params, std::span<const double> grads) { step_impl<double>(params, grads); }

void AdamGroup::set_state(std::int64_t step, std::span<const float> m, std::span<const float> v) {
  if (step < 0 || m.size() != v.size() || m.size() % width_ != 0)
    throw Error("Adam state: expected step >= 0 and two moment arrays of equal size, a multiple of " +
                std::to_string(width_) + " (got step " + std::to_string(step) + ", sizes " + std::to_string(m.size()) +
                " and " + std::to_string(v.size()) + ")");
  step_ = step;
  m_.assign(m.begin(), m.end());
  v_.assign(v.begin(), v.end());
}

void AdamGroup::resize_rows(std::size_t rows) {
  m_.resize(rows * width_, 0.0f);
  v_.resize(rows * width_, 0.0f);
}

void AdamGroup::reset_rows(std::span<const std::size_t> rows) {
  const std::size_t n = this->rows();
  for (std::size_t r : rows) {
    if (r >= n) throw std::out_of_range("AdamGroup::reset_rows: row index out of range");
    std::fill_n(m_.begin() + r * width_, width_, 0.0f);
    std::fill_n(v_.begin() + r * width_, width_, 0.0f);
  }
}

void AdamGroup::reset_all() {
  std::fill(m_.begin(), m_.end(), 0.0f);
  std::fill(v_.begin(), v_.end(), 0.0f);
}

void AdamGroup::append_rows(std::size_t count) { resize_rows(rows() + count); }

void AdamGroup::remove_rows(std::span<const std::uint8_t> remove) {
  const std::size_t n = rows();
  if (remove.size() != n) throw std::invalid_argument("AdamGroup::remove_rows: mask size differs");
  std::size_t out = 0;
  for (std::size_t r = 0; r < n; ++r) {
    if (remove[r]) continue;
    if (out != r) {
      std::copy_n(m_.begin() + r * width_, width_, m_.begin() + out * width_);
      std::copy_n(v_.begin() + r * width_, width_, v_.begin() + out * width_);
    }
    ++out;
  }
  resize_rows(out);
}

void AdamGroup::copy_rows(std::span<const std::size_t> src, std::span<const std::size_t> dst) {
  if (src.size() != dst.size()) throw std::invalid_argument("AdamGroup::copy_rows: size mismatch");
  const std::size_t n = rows();
  for (std::size_t k = 0; k < src.size(); ++k) {
    if (src[k] >= n || dst[k] >= n) throw std::out_of_range("AdamGroup::copy_rows: row index out of range");
    std::copy_n(m_.begin() + src[k] * width_, width_, m_.begin() + dst[k] * width_);
    std::copy_n(v_.begin() + src[k] * width_, width_, v_.begin() + dst[k] * width_);
  }
}

namespace {
AdamConfig gaussian_config(float lr) {
  AdamConfig c;
  c.lr = lr;
  return c;
}
}  // namespace

GaussianAdam::GaussianAdam(std::size_t n, const GaussianLearningRates& lrs, float scene_scale)
    : groups_{AdamGroup(3, gaussian_config(lrs.means * scene_scale)),
              AdamGroup(4, gaussian_config(lrs.quats)),
              AdamGroup(3, gaussian_config(lrs.log_scales)),
              AdamGroup(1, gaussian_config(lrs.opacities)),
              AdamGroup(3, gaussian_config(lrs.sh0)),
              AdamGroup(std::size_t(render::kShRestCoeffs) * 3, gaussian_config(lrs.sh_rest))} {
  resize(n);
}

void GaussianAdam::step(render::Gaussians& g, const render::GaussianGrads& grads) {
  if (g.size() != size() || grads.size() != size())
    throw std::invalid_argument("GaussianAdam::step: Gaussians, grads and state sizes differ");
  group(GaussianParam::kMeans).step(g.means, grads.means);
  group(GaussianParam::kQuats).step(g.quats, grads.quats);
  group(GaussianParam::kLogScales).step(g.log_scales, grads.log_scales);
  group(GaussianParam::kOpacities).step(g.opacity_logits, grads.opacity_logits);
  group(GaussianParam::kSh0).step(g.sh0, grads.sh0);
  group(GaussianParam::kShRest).step(g.sh_rest, grads.sh_rest);
}

void GaussianAdam::resize(std::size_t n) {
  for (auto& gr : groups_) gr.resize_rows(n);
}
void GaussianAdam::reset_rows(std::span<const std::size_t> rows) {
  for (auto& gr : groups_) gr.reset_rows(rows);
}
void GaussianAdam::append_rows(std::size_t count) {
  for (auto& gr : groups_) gr.append_rows(count);
}
void GaussianAdam::remove_rows(std::span<const std::uint8_t> remove) {
  for (auto& gr : groups_) gr.remove_rows(remove);
}
void GaussianAdam::copy_rows(std::span<const std::size_t> src, std::span<const std::size_t> dst) {
  for (auto& gr : groups_) gr.copy_rows(src, dst);
}

}  // namespace prism3d::train
