#pragma once
// When the builtin SfM runs its heavy-blur pass and which pass's model it keeps: a pure function
// of the numbers the passes so far produced (errors, registered views) and the options, so that
// the decision is testable without images.
#include "core/sfm/init_options.hpp"

namespace prism3d::sfm {

// The best model of the passes so far, in numbers.
struct PassSummary {
  bool have_model = false;   // some pass gave a model
  int registered = 0;        // its registered views
  int views = 0;             // all views
  double mean_error_px = 0;  // its mean reprojection error (full-resolution px)
  int working_side_px = 0;   // its working resolution (longest side)
  int full_side_px = 0;      // the images' longest side
  double presmooth_px = 0;   // its low-pass sigma (working px)
};

enum class HeavyBlurAction {
  kNone,              // the model stands
  kBlurPaths,         // again at its working side, on estimated blur paths and blur-equalised flow
  kPresmooth,         // again at its working side, on images low-passed by heavy_blur.presmooth_px
  kPresmoothRetries,  // no model at all: the resolution retries again at that sigma
};

struct HeavyBlurDecision {
  HeavyBlurAction action = HeavyBlurAction::kNone;
  bool heavy = false;           // the model's error says heavy blur
  bool missing = false;         // some view is unregistered, or there is no model
  double working_error_px = 0;  // the model's mean error at its working resolution
  bool keep_on_tie = false;     // the pass's model replaces one that registers as many views
};

// Heavy blur makes flow between differently blurred images lock onto each kernel's details; the
// model's mean reprojection error tells it from light blur without GT (docs/method.md).
HeavyBlurDecision heavy_blur_policy(const PassSummary& best, const InitOptions& options);

// Whether a pass's model with `registered` views replaces `best`: more views, or as many on_tie.
bool replaces_best(int registered, const PassSummary& best, bool on_tie);

}  // namespace prism3d::sfm
