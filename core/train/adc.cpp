#include "core/train/adc.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace prism3d::train {

void reset_screen_stats(render::ScreenStats& stats, std::size_t n) {
  stats.mean2d_grad_norm.assign(n, 0.0f);
  stats.visible_count.assign(n, 0);
  stats.max_radius.assign(n, 0.0f);
}

AdcStrategy::AdcStrategy(AdcOptions options) : options_(options) {
  if (options_.refine_every <= 0) throw std::invalid_argument("AdcOptions: refine_every <= 0");
  if (options_.split_count < 1) throw std::invalid_argument("AdcOptions: split_count < 1");
}

namespace {

float max_scale(const render::Gaussians& g, std::size_t i) {
  return std::exp(std::max({g.log_scales[i * 3], g.log_scales[i * 3 + 1], g.log_scales[i * 3 + 2]}));
}

Eigen::Matrix3d rotation_of(const render::Gaussians& g, std::size_t i) {
  Eigen::Quaterniond q(g.quats[i * 4], g.quats[i * 4 + 1], g.quats[i * 4 + 2], g.quats[i * 4 + 3]);
  const double n = q.norm();
  if (!(n > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::Matrix3d(Eigen::Quaterniond(q.coeffs() / n));
}

}  // namespace

void AdcStrategy::reset_state(std::size_t n) { reset_screen_stats(stats_, n); }

StrategyStepResult AdcStrategy::step(int it, render::Gaussians& g, GaussianAdam& opt, const StrategyContext& ctx) {
  if (!ctx.rng) throw std::invalid_argument("AdcStrategy::step: StrategyContext.rng is null");
  if (opt.size() != g.size()) throw std::invalid_argument("AdcStrategy::step: optimiser and Gaussians sizes differ");
  render::ScreenStats& st = stats_;
  const std::size_t n0 = g.size();
  if (st.mean2d_grad_norm.size() != n0 || st.visible_count.size() != n0 || st.max_radius.size() != n0)
    throw std::invalid_argument("AdcStrategy::step: screen_stats not sized like the Gaussians");

  StrategyStepResult r;
  const bool refine = it > options_.refine_start && it < options_.refine_stop && it % options_.refine_every == 0;
  if (refine) {
    r.refined = true;
    const double extent = ctx.scene_scale;
    const double ndc_factor = ctx.image_width > 0 && ctx.image_height > 0
                                  ? 0.5 * std::sqrt(double(ctx.image_width) * double(ctx.image_height))
                                  : 1.0;
    const double threshold = double(options_.grad_threshold) / std::max(1, ctx.virtual_views);
    const double dense = options_.percent_dense * extent;

    std::vector<std::size_t> clone, split;
    for (std::size_t i = 0; i < n0; ++i) {
      if (st.visible_count[i] <= 0) continue;
      const double grad = ndc_factor * st.mean2d_grad_norm[i] / st.visible_count[i];
      if (!(grad >= threshold)) continue;
      (max_scale(g, i) <= dense ? clone : split).push_back(i);
    }
    // Memory ceiling: a clone adds one row, a split split_count before its original is pruned;
    // the candidates with the largest gradients keep their place.
    const std::size_t ns_rows = std::size_t(options_.split_count);
    if (options_.max_gaussians > 0 && n0 + clone.size() + ns_rows * split.size() > options_.max_gaussians) {
      r.capped = true;
      auto grad_of = [&](std::size_t i) { return st.mean2d_grad_norm[i] / st.visible_count[i]; };
      std::vector<std::pair<std::size_t, bool>> cand;  // (index, is a split)
      for (std::size_t i : clone) cand.push_back({i, false});
      for (std::size_t i : split) cand.push_back({i, true});
      std::stable_sort(cand.begin(), cand.end(),
                       [&](const auto& a, const auto& b) { return grad_of(a.first) > grad_of(b.first); });
      clone.clear(), split.clear();
      std::size_t rows = n0;
      for (const auto& [i, is_split] : cand) {
        const std::size_t cost = is_split ? ns_rows : 1;
        if (rows + cost > options_.max_gaussians) continue;
        rows += cost;
        (is_split ? split : clone).push_back(i);
      }
      std::sort(clone.begin(), clone.end());
      std::sort(split.begin(), split.end());
    }

    // Clones: exact copies with fresh (zero) optimiser state.
    append_gaussian_rows(g, clone);
    opt.append_rows(clone.size());
    r.cloned = clone.size();

    // Splits: split_count samples mu + R (s * eps), scale s / (0.8 split_count), same
    // opacity/colour/rotation; the originals are removed below.
    const int ns = options_.split_count;
    const float log_shrink = std::log(0.8f * float(ns));
    const std::size_t n_split_start = g.size();
    std::vector<std::size_t> sources;
    sources.reserve(split.size() * ns);
    for (int s = 0; s < ns; ++s) sources.insert(sources.end(), split.begin(), split.end());
    append_gaussian_rows(g, sources);
    opt.append_rows(sources.size());
    for (std::size_t k = 0; k < sources.size(); ++k) {
      const std::size_t src = sources[k], dst = n_split_start + k;
      const Eigen::Matrix3d R = rotation_of(g, src);
      Eigen::Vector3d local;
      for (int a = 0; a < 3; ++a) local[a] = std::exp(double(g.log_scales[src * 3 + a])) * ctx.rng->normal();
      const Eigen::Vector3d offset = R * local;
      for (int a = 0; a < 3; ++a) {
        g.means[dst * 3 + a] = g.means[src * 3 + a] + static_cast<float>(offset[a]);
        g.log_scales[dst * 3 + a] = g.log_scales[src * 3 + a] - log_shrink;
      }
    }
    r.split = split.size();

    // Prune: split originals, transparent ones, and (after the first opacity reset) huge ones.
    // Radii are known for the pre-refine rows only; new rows are never pruned for size here.
    const std::size_t n1 = g.size();
    std::vector<std::uint8_t> remove(n1, 0);
    for (std::size_t i : split) remove[i] = 1;
    const bool prune_big = it > options_.reset_every;
    const double big_world = options_.max_world_scale * extent;
    std::size_t pruned = 0;
    for (std::size_t i = 0; i < n1; ++i) {
      if (remove[i]) continue;
      bool drop = !(sigmoid(g.opacity_logits[i]) >= options_.prune_opacity);
      if (prune_big && !drop) {
        const bool big_screen = i < n0 && st.max_radius[i] > options_.max_screen_radius;
        drop = big_screen || max_scale(g, i) > big_world;
      }
      if (drop) {
        remove[i] = 1;
        ++pruned;
      }
    }
    remove_gaussian_rows(g, remove);
    opt.remove_rows(remove);
    r.pruned = pruned;
    reset_screen_stats(st, g.size());
  }

  if (options_.reset_every > 0 && it > 0 && it % options_.reset_every == 0 && it < options_.refine_stop) {
    const float cap = logit(options_.reset_opacity);
    for (float& l : g.opacity_logits) l = std::min(l, cap);
    opt.group(GaussianParam::kOpacities).reset_all();
    r.opacity_reset = true;
  }
  return r;
}

}  // namespace prism3d::train
