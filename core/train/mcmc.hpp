#pragma once
// 3DGS-MCMC densification (docs/method.md#mcmc): SGLD position noise every iteration, relocation of dead
// Gaussians onto live ones sampled by opacity, and 5 % growth per refine up to cap_max.
//
// Choices where the reference code bases differ (docs/method.md#mcmc):
// - o' = 1 - (1 - o)^(1/N) is clamped to [min_opacity, 1 - FLT_EPSILON] *before* s' is computed
//   (gsplat HEAD); the formula is evaluated in double (gsplat uses float).
// - Adam moments are zeroed for the sources and, unlike both code bases, also for the dead
//   slots that receive copies (their stale moments belong to a different Gaussian).
// - Default window is PRISM3D's for 7k iterations: refine every 100 for 500 < it < 6000, noise
//   while it < total_iterations - 500.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/train/strategy.hpp"

namespace prism3d::train {

struct McmcOptions {
  std::size_t cap_max = 250000;
  float noise_lr = 5e5f;
  int refine_start = 500;  // refine when refine_start < it < refine_stop ...
  int refine_stop = 6000;
  int refine_every = 100;           // ... and it % refine_every == 0
  int noise_stop_before_end = 500;  // noise while it < total_iterations - this (<0: always)
  float min_opacity = 0.005f;       // dead threshold and lower clamp of o'
  double growth = 0.05;             // n_target = min(cap_max, floor((1 + growth) N))
  float gate_k = 100.0f;            // noise gate sigmoid(-k (o - t))
  float gate_t = 0.005f;
  int n_max = 51;  // binomial table size; N is clamped to [1, n_max]
  bool reset_dead_slot_moments = true;
  float opacity_reg = 0.01f;  // loss weight of mean sigmoid(opacity logit)
  float scale_reg = 0.01f;    // loss weight of mean exp(log scale)
};

// New opacity and scale factor for a Gaussian of opacity o shared among `copies` Gaussians
// (MCMC paper Eq. 9): opacity = 1 - (1 - o)^(1/N) clamped to [min_opacity, 1 - FLT_EPSILON],
// scale_factor = o / sum_{i=1..N} sum_{k=0..i-1} C(i-1,k) (-1)^k opacity^(k+1) / sqrt(k+1).
struct RelocatedValues {
  double opacity = 0.0;
  double scale_factor = 1.0;
};
RelocatedValues mcmc_relocation_values(double o, int copies, double min_opacity, bool clamp = true);

class McmcStrategy final : public Strategy {
 public:
  explicit McmcStrategy(McmcOptions options = {});

  // gsplat's MCMC preset: opacity 0.5, scale 0.1 of the neighbour distance.
  InitOptions initial_gaussians() const override { return {0.5f, 0.1f}; }
  // The opacity and scale terms of 3DGS-MCMC (docs/method.md#losses).
  double add_regularisers(const render::Gaussians& g, render::GaussianGrads& grads) override;
  StrategyStepResult step(int iteration, render::Gaussians& g, GaussianAdam& opt, const StrategyContext& ctx) override;
  std::string name() const override { return "mcmc"; }

  const McmcOptions& options() const { return options_; }

  // The three parts of step(), public for tests and for callers that schedule them themselves.
  std::size_t relocate_dead(render::Gaussians& g, GaussianAdam& opt, Rng& rng);
  std::size_t add_new(render::Gaussians& g, GaussianAdam& opt, Rng& rng);
  void inject_noise(render::Gaussians& g, float means_lr, Rng& rng) const;

  bool is_refine_iteration(int iteration) const;
  bool is_noise_iteration(int iteration, int total_iterations) const;

 private:
  // Writes (o', s') with N = (times drawn) + 1 into each distinct source; returns the sources.
  std::vector<std::size_t> update_sources(render::Gaussians& g, std::span<const std::size_t> sampled) const;

  McmcOptions options_;
  mutable std::vector<double> noise_;  // inject_noise's normals, kept so no call allocates
};

}  // namespace prism3d::train
