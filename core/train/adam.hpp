#pragma once
// Adam (PyTorch semantics: bias-corrected moments, L2 weight decay added to the gradient) for
// row-structured parameter arrays, with the row operations densification needs (reset, append,
// remove, copy). One AdamGroup per parameter array; GaussianAdam bundles the six Gaussian groups.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/render/gaussians.hpp"

namespace prism3d::train {

struct AdamConfig {
  float lr = 1e-3f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-15f;
  float weight_decay = 0.0f;  // torch.optim.Adam style: g += weight_decay * p
};

// State for one parameter array of `rows` x `row_width` floats. The step counter is shared by
// all rows (as in PyTorch, where densification keeps the tensor's `step`).
class AdamGroup {
 public:
  AdamGroup(std::size_t row_width, AdamConfig config);

  // One Adam update of params (rows() * row_width values) with grads of the same size.
  void step(std::span<float> params, std::span<const float> grads);
  // The same update for double parameters (e.g. trajectory knots); moments stay float.
  void step(std::span<double> params, std::span<const double> grads);

  void set_lr(float lr) { config_.lr = lr; }
  float lr() const { return config_.lr; }
  const AdamConfig& config() const { return config_; }
  std::int64_t step_count() const { return step_; }
  std::size_t row_width() const { return width_; }
  std::size_t rows() const { return m_.size() / width_; }

  void resize_rows(std::size_t rows);                  // new rows get zero moments
  void reset_rows(std::span<const std::size_t> rows);  // zero the moments of these rows
  void reset_all();                                    // zero all moments (step kept)
  // Restores saved state (checkpoint resume): rows = m.size() / row_width. Throws
  // prism3d::Error when the sizes do not fit together or step < 0.
  void set_state(std::int64_t step, std::span<const float> m, std::span<const float> v);
  void append_rows(std::size_t count);                     // zero moments
  void remove_rows(std::span<const std::uint8_t> remove);  // mask of rows() entries, 1 = drop
  void copy_rows(std::span<const std::size_t> src, std::span<const std::size_t> dst);

  std::span<const float> first_moment() const { return m_; }
  std::span<const float> second_moment() const { return v_; }

 private:
  template <typename P>
  void step_impl(std::span<P> params, std::span<const P> grads);

  std::size_t width_;
  AdamConfig config_;
  std::int64_t step_ = 0;
  std::vector<float> m_;
  std::vector<float> v_;
};

enum class GaussianParam { kMeans = 0, kQuats, kLogScales, kOpacities, kSh0, kShRest };
inline constexpr int kGaussianParamCount = 6;

// Learning rates of the six groups (docs/method.md#optimiser, gsplat defaults; means is before scene scaling).
struct GaussianLearningRates {
  float means = 1.6e-4f;
  float quats = 1e-3f;
  float log_scales = 5e-3f;
  float opacities = 5e-2f;
  float sh0 = 2.5e-3f;
  float sh_rest = 2.5e-3f / 20.0f;
};

class GaussianAdam {
 public:
  // means lr is multiplied by scene_scale here; all groups use eps 1e-15 and no weight decay.
  GaussianAdam(std::size_t n, const GaussianLearningRates& lrs, float scene_scale);

  void step(render::Gaussians& g, const render::GaussianGrads& grads);

  AdamGroup& group(GaussianParam p) { return groups_[static_cast<int>(p)]; }
  const AdamGroup& group(GaussianParam p) const { return groups_[static_cast<int>(p)]; }
  void set_lr(GaussianParam p, float lr) { group(p).set_lr(lr); }
  float lr(GaussianParam p) const { return group(p).lr(); }
  std::size_t size() const { return groups_[0].rows(); }

  // Row operations applied to every group, keeping them the same length as the Gaussians.
  void resize(std::size_t n);
  void reset_rows(std::span<const std::size_t> rows);
  void append_rows(std::size_t count);
  void remove_rows(std::span<const std::uint8_t> remove);
  void copy_rows(std::span<const std::size_t> src, std::span<const std::size_t> dst);

 private:
  std::array<AdamGroup, kGaussianParamCount> groups_;
};

}  // namespace prism3d::train
