#include "core/sfm/heavy_blur_policy.hpp"

namespace prism3d::sfm {

HeavyBlurDecision heavy_blur_policy(const PassSummary& best, const InitOptions& options) {
  HeavyBlurDecision d;
  const auto& heavy = options.heavy_blur;
  // heavy_blur.presmooth_px 0 (or not above the first pass's sigma) turns the pass off.
  if (!(heavy.presmooth_px > best.presmooth_px)) return d;
  d.working_error_px = best.have_model ? best.mean_error_px * best.working_side_px / best.full_side_px : 0.0;
  d.heavy = best.have_model && d.working_error_px > heavy.error_px;
  d.missing = !best.have_model || best.registered < best.views;
  // A first pass already on estimated paths is what the path pass would redo.
  const bool repeat = d.heavy && !d.missing && heavy.pass == HeavyPass::kBlurPaths && options.flow.estimate_blur_paths;
  if (!(d.heavy || d.missing) || repeat) return d;
  // Blur paths need a model of every view to be worth it; where views are missing the low-pass
  // runs (it registers more), and must register more views to be kept.
  if (d.heavy && !d.missing && heavy.pass == HeavyPass::kBlurPaths) {
    d.action = HeavyBlurAction::kBlurPaths;
    d.keep_on_tie = true;
  } else if (best.have_model) {
    d.action = HeavyBlurAction::kPresmooth;
    d.keep_on_tie = d.heavy;
  } else {
    d.action = HeavyBlurAction::kPresmoothRetries;
  }
  return d;
}

bool replaces_best(int registered, const PassSummary& best, bool on_tie) {
  const int best_registered = best.have_model ? best.registered : -1;
  return registered > best_registered || (on_tie && registered == best_registered);
}

}  // namespace prism3d::sfm
