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
#include "core/train/adam.hpp"
#include "core/train/rng.hpp"

namespace prism3d::train {

struct StrategyContext {
  float means_lr = 0.0f;       // current means learning rate (scene-scaled and decayed)
  float scene_scale = 1.0f;    // docs/method.md#scene-scale; the "extent" of classic ADC
  int total_iterations = 0;
  Rng* rng = nullptr;          // required
  // Screen-space statistics accumulated by the rasterizer's backward since the last refine
  // (ADC only; may be null for MCMC). ADC reads them, then clears and resizes them to g.size().
  render::ScreenStats* screen_stats = nullptr;
  int virtual_views = 1;       // ADC divides its gradient threshold by this
  int image_width = 0;         // ADC converts pixel gradients to Inria's NDC units with these
  int image_height = 0;
};

struct StrategyStepResult {
  std::size_t relocated = 0;  // MCMC: dead Gaussians moved onto live ones
  std::size_t added = 0;      // MCMC: new Gaussians appended
  std::size_t cloned = 0;     // ADC
  std::size_t split = 0;      // ADC: originals split (each becomes two)
  std::size_t pruned = 0;     // ADC
  bool noise_applied = false;   // MCMC SGLD position noise
  bool opacity_reset = false;   // ADC
  bool refined = false;         // a refine (relocate/add or clone/split/prune) step ran
  bool capped = false;          // ADC: growth was cut to stay within max_gaussians
  // True when rows were added, removed or overwritten: gradients of this iteration no longer
  // line up with the parameters.
  bool topology_changed() const { return relocated || added || cloned || split || pruned; }
};

class Strategy {
 public:
  virtual ~Strategy();
  virtual StrategyStepResult step(int iteration, render::Gaussians& g, GaussianAdam& opt,
                                  const StrategyContext& ctx) = 0;
  virtual std::string name() const = 0;
};

// Row operations on the SoA Gaussians (every attribute array).
// Appends copies of rows src[k] (in order) at the end.
void append_gaussian_rows(render::Gaussians& g, std::span<const std::size_t> src);
// Copies every attribute of row src[k] onto row dst[k].
void copy_gaussian_rows(render::Gaussians& g, std::span<const std::size_t> src,
                        std::span<const std::size_t> dst);
// Removes the rows whose mask entry is non-zero, keeping the order of the others.
void remove_gaussian_rows(render::Gaussians& g, std::span<const std::uint8_t> remove);
// Moves the rows whose mask entry is non-zero out of g, in order, and returns them.
render::Gaussians take_gaussian_rows(render::Gaussians& g, std::span<const std::uint8_t> take);
// Appends every row of src at the end of g.
void append_gaussians(render::Gaussians& g, const render::Gaussians& src);

inline float sigmoid(float x) { return 1.0f / (1.0f + std::exp(-x)); }
inline float logit(float p) { return std::log(p / (1.0f - p)); }

}  // namespace prism3d::train
