#include "core/train/mcmc.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>

#include "core/train/loss.hpp"

namespace prism3d::train {

namespace {

constexpr int kBinomTableSize = 64;

// Pascal's triangle in double: exact for every entry we use (C(63, 31) < 2^53).
const std::vector<std::vector<double>>& binomial_table() {
  static const std::vector<std::vector<double>> table = [] {
    std::vector<std::vector<double>> t(kBinomTableSize, std::vector<double>(kBinomTableSize, 0.0));
    for (int n = 0; n < kBinomTableSize; ++n) {
      t[n][0] = 1.0;
      for (int k = 1; k <= n; ++k) t[n][k] = t[n - 1][k - 1] + (k < n ? t[n - 1][k] : 0.0);
    }
    return t;
  }();
  return table;
}

// Activated opacity; non-finite parameters count as dead / weight 0 so one NaN cannot stop
// the sampler.
float opacity_or_zero(float logit_value) {
  const float o = sigmoid(logit_value);
  return std::isfinite(o) ? o : 0.0f;
}

}  // namespace

RelocatedValues mcmc_relocation_values(double o, int copies, double min_opacity, bool clamp) {
  if (copies < 1 || copies > kBinomTableSize)
    throw std::invalid_argument("mcmc_relocation_values: copies must be in [1, 64]");
  RelocatedValues out;
  double op = 1.0 - std::pow(1.0 - o, 1.0 / copies);
  if (clamp) op = std::clamp(op, min_opacity, 1.0 - double(FLT_EPSILON));
  const auto& c = binomial_table();
  double denom = 0.0;
  for (int i = 1; i <= copies; ++i) {
    double inner = 0.0;
    double op_pow = op;  // op^(k+1)
    for (int k = 0; k < i; ++k) {
      const double sign = (k % 2 == 0) ? 1.0 : -1.0;
      inner += c[i - 1][k] * sign * op_pow / std::sqrt(double(k + 1));
      op_pow *= op;
    }
    denom += inner;
  }
  out.opacity = op;
  out.scale_factor = o / denom;
  return out;
}

McmcStrategy::McmcStrategy(McmcOptions options) : options_(options) {
  if (options_.n_max < 1 || options_.n_max > kBinomTableSize)
    throw std::invalid_argument("McmcOptions: n_max must be in [1, 64]");
  if (options_.refine_every <= 0) throw std::invalid_argument("McmcOptions: refine_every <= 0");
}

bool McmcStrategy::is_refine_iteration(int it) const {
  return it > options_.refine_start && it < options_.refine_stop && it % options_.refine_every == 0;
}

bool McmcStrategy::is_noise_iteration(int it, int total_iterations) const {
  if (options_.noise_stop_before_end < 0 || total_iterations <= 0) return true;
  return it < total_iterations - options_.noise_stop_before_end;
}

std::vector<std::size_t> McmcStrategy::update_sources(render::Gaussians& g,
                                                      std::span<const std::size_t> sampled) const {
  std::vector<std::size_t> sources(sampled.begin(), sampled.end());
  std::sort(sources.begin(), sources.end());
  std::vector<std::size_t> unique;
  for (std::size_t a = 0; a < sources.size();) {
    std::size_t b = a;
    while (b < sources.size() && sources[b] == sources[a]) ++b;
    const std::size_t j = sources[a];
    const int copies = static_cast<int>(std::min<std::size_t>(b - a + 1, options_.n_max));
    const double o = sigmoid(g.opacity_logits[j]);
    const auto v = mcmc_relocation_values(o, copies, options_.min_opacity);
    g.opacity_logits[j] = static_cast<float>(std::log(v.opacity / (1.0 - v.opacity)));
    const float log_factor = static_cast<float>(std::log(v.scale_factor));
    for (int k = 0; k < 3; ++k) g.log_scales[j * 3 + k] += log_factor;
    unique.push_back(j);
    a = b;
  }
  return unique;
}

std::size_t McmcStrategy::relocate_dead(render::Gaussians& g, GaussianAdam& opt, Rng& rng) {
  const std::size_t n = g.size();
  std::vector<std::size_t> dead, alive;
  std::vector<float> weights;
  for (std::size_t i = 0; i < n; ++i) {
    const float o = opacity_or_zero(g.opacity_logits[i]);
    if (o <= options_.min_opacity) {
      dead.push_back(i);
    } else {
      alive.push_back(i);
      weights.push_back(o);
    }
  }
  if (dead.empty() || alive.empty()) return 0;
  auto sampled = rng.sample_weighted(weights, dead.size());
  for (auto& s : sampled) s = alive[s];
  const auto sources = update_sources(g, sampled);
  copy_gaussian_rows(g, sampled, dead);
  opt.reset_rows(sources);
  if (options_.reset_dead_slot_moments) opt.reset_rows(dead);
  return dead.size();
}

std::size_t McmcStrategy::add_new(render::Gaussians& g, GaussianAdam& opt, Rng& rng) {
  const std::size_t n = g.size();
  const auto grown = static_cast<std::size_t>(std::floor((1.0 + options_.growth) * double(n)));
  const std::size_t target = std::min(options_.cap_max, grown);
  if (target <= n) return 0;
  const std::size_t n_new = target - n;
  std::vector<float> weights(n);
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    weights[i] = opacity_or_zero(g.opacity_logits[i]);
    any = any || weights[i] > 0.0f;
  }
  if (!any) return 0;
  const auto sampled = rng.sample_weighted(weights, n_new);
  const auto sources = update_sources(g, sampled);
  append_gaussian_rows(g, sampled);
  opt.reset_rows(sources);
  opt.append_rows(n_new);
  return n_new;
}

void McmcStrategy::inject_noise(render::Gaussians& g, float means_lr, Rng& rng) const {
  const std::size_t n = g.size();
  const double scaler = double(options_.noise_lr) * double(means_lr);
  // The normals are drawn in Gaussian order, so the parallel loop gives the sequential result.
  noise_.resize(3 * n);
  rng.normals(noise_);
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > 2048)
  for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
    const std::size_t i = std::size_t(ii);
    // Draws 3i, 3i+1, 3i+2 fill z, y, x: the order seeded runs have always had (GCC evaluated
    // the former `eps(rng.normal(), rng.normal(), rng.normal())` right to left).
    const Eigen::Vector3d eps(noise_[3 * i + 2], noise_[3 * i + 1], noise_[3 * i]);
    const double o = sigmoid(g.opacity_logits[i]);
    // sigmoid(-k (o - t)); written as 1 / (1 + exp(k (o - t))) it cannot overflow to NaN.
    const double gate = 1.0 / (1.0 + std::exp(double(options_.gate_k) * (o - options_.gate_t)));
    const double amount = gate * scaler;
    if (!(amount > 0.0)) continue;
    Eigen::Quaterniond q(g.quats[i * 4], g.quats[i * 4 + 1], g.quats[i * 4 + 2], g.quats[i * 4 + 3]);
    const double qn = q.norm();
    const Eigen::Matrix3d R =
        qn > 0.0 ? Eigen::Matrix3d(Eigen::Quaterniond(q.coeffs() / qn)) : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d s2(std::exp(2.0 * g.log_scales[i * 3]), std::exp(2.0 * g.log_scales[i * 3 + 1]),
                             std::exp(2.0 * g.log_scales[i * 3 + 2]));
    // Sigma * eps with Sigma = R diag(s^2) R^T (the full covariance, as in gsplat).
    const Eigen::Vector3d d = R * (s2.asDiagonal() * (R.transpose() * eps)) * amount;
    if (!d.allFinite()) continue;
    for (int k = 0; k < 3; ++k) g.means[i * 3 + k] += static_cast<float>(d[k]);
  }
}

double McmcStrategy::add_regularisers(const render::Gaussians& g, render::GaussianGrads& grads) {
  return add_mcmc_regularisers(g, options_.opacity_reg, options_.scale_reg, grads).value;
}

StrategyStepResult McmcStrategy::step(int iteration, render::Gaussians& g, GaussianAdam& opt,
                                      const StrategyContext& ctx) {
  if (!ctx.rng) throw std::invalid_argument("McmcStrategy::step: StrategyContext.rng is null");
  if (opt.size() != g.size()) throw std::invalid_argument("McmcStrategy::step: optimiser and Gaussians sizes differ");
  StrategyStepResult r;
  if (is_refine_iteration(iteration)) {
    r.refined = true;
    r.relocated = relocate_dead(g, opt, *ctx.rng);
    r.added = add_new(g, opt, *ctx.rng);
  }
  if (is_noise_iteration(iteration, ctx.total_iterations)) {
    inject_noise(g, ctx.means_lr, *ctx.rng);
    r.noise_applied = true;
  }
  return r;
}

}  // namespace prism3d::train
