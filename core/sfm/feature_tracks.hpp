#pragma once
// Tracks from SIFT features matched between image pairs, the correspondence COLMAP uses. Flow
// tracks cover the whole image but, under blur, every image's smear pulls them one way; a
// feature's scale-space peak lies nearer the centre of its smear. Used beside the flow tracks
// (builtin_stages.cpp decides where), not instead of them: at heavy blur too few features survive
// to register every view.
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct FeatureOptions {
  int max_features = 4000;           // per image
  double contrast_threshold = 0.01;  // OpenCV's 0.04 keeps few features on blurred, low-contrast images
  double ratio = 0.8;                // Lowe's ratio test
  bool cross_check = true;           // a match must be mutual
  double ransac_px = 2.0;            // fundamental-matrix RANSAC threshold
  int min_inliers = 15;              // pairs with fewer verified matches are dropped
  // A keypoint's localisation error grows with its scale, and blur leaves only the coarse ones
  // (median diameter of the matched keypoints on the synth scenes: 2.6-2.9 px sharp, 5.5 at
  // blur level 7, 6.7-7.9 at level 11): an observation's weight is min(1, (this / diameter)^2).
  double full_weight_size = 3.0;
};

struct FeatureTrackResult {
  std::vector<SfmTrack> tracks;  // COLMAP pixel convention; weights by keypoint scale
  std::vector<int> keypoints;    // per image
  int pairs_verified = 0;        // pairs with at least min_inliers verified matches
  int matches = 0;               // verified matches over all pairs
  int conflicting_tracks = 0;    // dropped: two features of one image joined
};

// grey: 8-bit single-channel images of one size. pairs: image pairs to match (a != b).
FeatureTrackResult feature_tracks(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& pairs,
                                  const FeatureOptions& options = {});

}  // namespace prism3d::sfm
