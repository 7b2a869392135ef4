#pragma once
// Global bundle adjustment of the builtin SfM (Ceres): poses of registered images, points of
// triangulated tracks and the shared focal length (and SIMPLE_RADIAL k1), robust reprojection
// loss. The principal point stays at the image centre.
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct BundleOptions {
  bool refine_focal = true;
  bool refine_distortion = false;  // k1 of SIMPLE_RADIAL
  double huber_px = 1.0;
  int max_iterations = 50;  // (single-threaded: see bundle_adjustment.cpp)
};

struct BundleReport {
  double initial_rms_px = 0;
  double final_rms_px = 0;
  int iterations = 0;
  int residuals = 0;
  bool converged = false;
};

// Uses the inlier observations of registered images on tracks with a point. state.gauge_image
// (fixed pose) and state.scale_image (one fixed translation coordinate) remove the similarity
// gauge; when unset the first two registered images are used.
BundleReport bundle_adjust(SfmState& state, const BundleOptions& options);

// RMS reprojection error (px) over the observations bundle_adjust uses.
double rms_reprojection_error(const SfmState& state);

}  // namespace prism3d::sfm
