#pragma once
// Each view's blur path from the blurry images alone, for blur-equalised flow (cross_blur.hpp).
//
// Per view, a cubic path in time (linear, quadratic, cubic terms: 6 parameters) is fitted to the
// cross-relation a * k_b = warped b * k_a of its view-graph pairs, normalised by the gradient
// energy of the two sides. Two things make it work (docs/benchmarks.md#the-builtin-sfms-rules):
// - the normalisation: the plain residual falls when both kernels grow, because longer kernels
//   smooth the pair's misalignment away, and a plain fit runs off to paths twice the true length;
// - the alignment: each pair is aligned by the flow between the two images already blurred
//   along each other's current paths, and re-aligned after every sweep over the views. Aligned by
//   raw flow, the cost at the true paths is barely lower than at a straight guess.
// One view at a time (Nelder-Mead on its 6 parameters, the others held), all views per sweep.
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "core/sfm/cross_blur.hpp"

namespace prism3d::sfm {

struct BlurPathEstimationOptions {
  int samples = 11;               // instants per path
  int sweeps = 8;                 // over all views, each followed by a re-alignment
  int simplex_iterations = 60;    // Nelder-Mead steps per view and sweep
  double initial_length_px = 10;  // start: straight, along the view's weakest gradient direction
  double simplex_step_px = 3;
  int stride = 3;                // px between the pixels the cost is evaluated on
  double fb_threshold_px = 1.0;  // alignment flow: pixels with larger forward-backward error
  int erode_px = 9;              // ... and this close to them are left out
  int threads = 1;               // pairs aligned at a time (the paths are the same for any count)
};

struct BlurPathEstimate {
  std::vector<BlurPath> paths;          // one per image, px of the images given
  double cost_start = 0, cost_end = 0;  // normalised cross-relation cost, all pairs
};

// grey: CV_8U images of one size; edges: the pairs whose cross-relations constrain the paths.
BlurPathEstimate estimate_blur_paths(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& edges,
                                     const BlurPathEstimationOptions& options = {});

}  // namespace prism3d::sfm
