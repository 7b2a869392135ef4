#pragma once
// Classic adaptive density control of Inria 3DGS (docs/method.md#adc), for the "w/o MCMC" ablation:
// clone small / split large Gaussians whose mean screen-space gradient is high, prune
// transparent (and, late, huge) ones, and reset opacities periodically.
//
// Gradient units: ScreenStats holds pixel-space |dL/d mean2d|; Inria thresholds NDC-space
// gradients (d/d ndc = d/d pixel * W/2 resp. H/2). Only the norm is accumulated, so the
// isotropic factor sqrt(W H)/2 is used (exact for square images). The threshold is divided by
// the number of virtual views (BAD-Gaussians), because each view's gradient is 1/n of the loss.
#include <cstddef>
#include <string>

#include "core/train/strategy.hpp"

namespace prism3d::train {

struct AdcOptions {
  float grad_threshold = 2e-4f;  // NDC units, before division by the virtual views
  float percent_dense = 0.01f;   // clone if max(s) <= this * extent, else split
  float prune_opacity = 0.005f;  // prune o < this
  int refine_start = 500;        // refine when refine_start < it < refine_stop ...
  int refine_stop = 15000;
  int refine_every = 100;           // ... and it % refine_every == 0
  int reset_every = 3000;           // opacity reset when it % reset_every == 0 (0 < it < stop)
  float reset_opacity = 0.01f;      // o <- min(o, this)
  float max_screen_radius = 20.0f;  // after it > reset_every: prune radius > this (pixels)
  float max_world_scale = 0.1f;     // ... or max(s) > this * extent
  int split_count = 2;              // samples per split; new scale s / (0.8 * split_count)
  std::size_t max_gaussians = 0;    // never more rows than this, even before pruning (0: none)
};

class AdcStrategy final : public Strategy {
 public:
  explicit AdcStrategy(AdcOptions options = {});

  // Classic 3DGS: opacity 0.1, scale 1 x the neighbour distance.
  InitOptions initial_gaussians() const override { return {0.1f, 1.0f}; }
  void reset_state(std::size_t n) override;
  // The statistics the backward accumulates between refines (sized like the Gaussians).
  render::ScreenStats* screen_stats() override { return &stats_; }
  // Needs screen_stats() sized g.size() and ctx.rng. Order on a refine iteration:
  // clone, split, prune; then the statistics are cleared and resized; then the opacity reset.
  StrategyStepResult step(int iteration, render::Gaussians& g, GaussianAdam& opt, const StrategyContext& ctx) override;
  std::string name() const override { return "adc"; }

  const AdcOptions& options() const { return options_; }

 private:
  AdcOptions options_;
  render::ScreenStats stats_;
};

// Clears the statistics and sizes them for n Gaussians.
void reset_screen_stats(render::ScreenStats& stats, std::size_t n);

}  // namespace prism3d::train
