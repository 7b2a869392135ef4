#pragma once
// Densification strategies (docs/method.md#densification): the interface the trainer calls once per iteration, after
// the optimiser step (gsplat HEAD order), plus the row operations on Gaussians they share.
// A strategy edits the Gaussians and the optimiser state together so their rows stay aligned;
// the trainer must resize its gradient buffers to g.size() afterwards (see topology_changed).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/render/gaussians.hpp"
#include "core/render/rasterizer.hpp"
#include "core/render/gaussian_rows.hpp"
#include "core/train/adam.hpp"
#include "core/train/init_gaussians.hpp"
#include "core/train/rng.hpp"

namespace prism3d::train {

struct StrategyContext {
  float means_lr = 0.0f;     // current means learning rate (scene-scaled and decayed)
  float scene_scale = 1.0f;  // docs/method.md#scene-scale; the "extent" of classic ADC
  int total_iterations = 0;
  Rng* rng = nullptr;     // required
  int virtual_views = 1;  // ADC divides its gradient threshold by this
  int image_width = 0;    // ADC converts pixel gradients to Inria's NDC units with these
  int image_height = 0;
};

struct StrategyStepResult {
  std::size_t relocated = 0;   // MCMC: dead Gaussians moved onto live ones
  std::size_t added = 0;       // MCMC: new Gaussians appended
  std::size_t cloned = 0;      // ADC
  std::size_t split = 0;       // ADC: originals split (each becomes two)
  std::size_t pruned = 0;      // ADC
  bool noise_applied = false;  // MCMC SGLD position noise
  bool opacity_reset = false;  // ADC
  bool refined = false;        // a refine (relocate/add or clone/split/prune) step ran
  bool capped = false;         // ADC: growth was cut to stay within max_gaussians
  // True when rows were added, removed or overwritten: gradients of this iteration no longer
  // line up with the parameters.
  bool topology_changed() const { return relocated || added || cloned || split || pruned; }
};

// Everything in which the densification strategies differ lives behind this interface (the
// pattern of gsplat's strategy/): the trainer calls initial_gaussians() before the first
// Gaussians exist, reset_state() whenever rows are replaced wholesale (start, resume, an edit),
// add_regularisers() and screen_stats() before/while the backward runs, and step() after the
// optimiser step.
class Strategy {
 public:
  virtual ~Strategy();
  // Opacity and scale of the Gaussians made from the initial points.
  virtual InitOptions initial_gaussians() const = 0;
  // Forgets per-Gaussian state and sizes it for n Gaussians.
  virtual void reset_state(std::size_t n) { (void)n; }
  // Adds the strategy's regulariser gradients into grads and returns its loss value.
  virtual double add_regularisers(const render::Gaussians& g, render::GaussianGrads& grads) {
    (void)g, (void)grads;
    return 0.0;
  }
  // Statistics the rasterizer's backward must accumulate for step(), or null.
  virtual render::ScreenStats* screen_stats() { return nullptr; }
  virtual StrategyStepResult step(int iteration, render::Gaussians& g, GaussianAdam& opt,
                                  const StrategyContext& ctx) = 0;
  virtual std::string name() const = 0;
};

// The row operations live in core/render/gaussian_rows.hpp; strategies use them unqualified.
using render::append_gaussian_rows;
using render::append_gaussians;
using render::copy_gaussian_rows;
using render::remove_gaussian_rows;
using render::take_gaussian_rows;

inline float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }
inline float logit(float p) { return std::log(p / (1.0f - p)); }

}  // namespace prism3d::train
