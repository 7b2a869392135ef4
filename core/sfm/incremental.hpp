#pragma once
// Incremental reconstruction from tracks: best initial pair (inliers x median triangulation
// angle), essential matrix + cheirality, PnP-RANSAC registration, triangulation, and rounds of
// bundle adjustment with reprojection filtering (4 px, then 2 px) until stable.
#include <functional>
#include <string>
#include <vector>

#include "core/sfm/bundle_adjustment.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct IncrementalOptions {
  double min_init_angle_deg = 3.0;  // preferred median angle of the initial pair
  double max_init_angle_deg = 8.0;  // larger median angles do not raise a pair's score
  double min_init_inlier_ratio = 0.7;
  double min_tri_angle_deg = 1.5;
  double essential_px = 1.0;  // RANSAC threshold of the essential matrix
  double pnp_px = 4.0;
  int min_pnp_inliers = 15;
  double min_pnp_inlier_ratio = 0.5;  // of the image's 2D-3D matches: fewer means wrong tracks
  // Views still out once a model is stable get this lower ratio, then the model is refined again
  // (0: none). On the object orbit's periodic floor right poses can agree with only 45 % of
  // their matches, but wrong ones get in at such a ratio too: the builtin SfM takes it only for
  // its last refit, from the poses of a finished model.
  double last_resort_pnp_inlier_ratio = 0;
  int min_init_inliers = 30;
  std::vector<double> filter_px{4.0, 2.0};
  int max_refine_rounds = 4;
  // A camera whose centre is farther than this many times the median nearest-neighbour spacing
  // from every other registered camera is a failed PnP (degenerate points near infinity), not a
  // view: it is refused, or deregistered after bundle adjustment and tried again (0: off).
  double max_centre_jump = 8.0;
  BundleOptions bundle;
  std::function<void(const std::string&)> log;  // progress lines; may be empty
};

struct IncrementalReport {
  int init_a = -1, init_b = -1;
  int init_inliers = 0;
  double init_median_angle_deg = 0;
  int registered = 0;
  int points = 0;
  int observations = 0;
  double mean_error_px = 0;
  double rms_error_px = 0;
};

// state.camera and state.tracks must be filled; poses are sized to the image count. Throws
// prism3d::Error when no initial pair can be found.
IncrementalReport reconstruct_incremental(SfmState& state, const IncrementalOptions& options);

// Replaces state's tracks by `tracks` (same images, e.g. from more precise flow), triangulates them
// at the current poses and refines the model with them as reconstruct_incremental's last stage does.
IncrementalReport refit_with_tracks(SfmState& state, std::vector<SfmTrack> tracks, const IncrementalOptions& options);

// Adds `tracks` to state's own (which keep their points and inlier flags), triangulates the new
// ones at the current poses and refines the model as reconstruct_incremental's last stage does.
// Unlike refit_with_tracks it keeps the points the incremental stage built up view by view:
// triangulated all at once from the final poses, flow tracks under heavy blur keep a third of them.
IncrementalReport extend_with_tracks(SfmState& state, std::vector<SfmTrack> tracks, const IncrementalOptions& options);

// Focal length (px, working resolution) that lets the essential matrices of the `pairs` pairs
// with most common tracks explain the most correspondences within px: without EXIF, a default
// focal length far from the truth sends the initial two-view geometry into a wrong minimum
// that bundle adjustment does not leave. The candidates are scored `threads` at a time.
double estimate_focal(const SfmState& state, int pairs = 6, double px = 0.5, int threads = 1);

// Registered images (other than the gauge and scale images) whose distance to the nearest other
// registered camera exceeds factor x the median of that distance; empty with fewer than 4.
std::vector<int> far_cameras(const SfmState& state, double factor);

// Drops observations with reprojection error above max_px and points left with fewer than two
// observations or a largest ray angle below min_angle_deg. Returns the observations dropped.
int filter_reprojection(SfmState& state, double max_px, double min_angle_deg);

}  // namespace prism3d::sfm
