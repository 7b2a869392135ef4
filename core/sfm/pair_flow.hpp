#pragma once
// Dense flow between two possibly distant views: DIS alone only follows displacements of a few
// pixels at its coarsest pyramid level, while neighbouring views of a path around a scene can be
// a third of the image apart. So a global pre-alignment is found first (a brute-force NCC search
// for the translation of strongly low-passed thumbnails, then a RANSAC homography fitted to the
// flow after that translation), DIS runs on the pre-warped image for each hypothesis (identity,
// translation, homography), and every pixel keeps the hypothesis with the best forward-backward
// consistency (parallax makes different hypotheses right in different regions).
#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

namespace prism3d::sfm {

struct ThumbnailShift {
  cv::Point2d shift;   // b(x + shift) ≈ a(x), in pixels of the images given
  double ncc = -1;     // normalised cross-correlation over the overlap, -1..1
  double overlap = 0;  // overlap area / image area
};

// Best translation of b against a by NCC over all shifts leaving at least min_overlap of the
// image (searched on a ~48 px wide thumbnail, refined on a ~96 px one). a and b: CV_8U, one size.
ThumbnailShift thumbnail_shift(const cv::Mat& a, const cv::Mat& b, double min_overlap = 0.35);

struct PairFlow {
  cv::Mat forward, backward;       // CV_16SC2 fixed point (1/kFlowScale px): a -> b and b -> a
  int hypotheses = 0;              // pre-alignments tried (1..3)
  double consistent_fraction = 0;  // of a's pixels with FB error <= 1 px after the merge
};

constexpr float kFlowScale = 32.0f;  // 16-bit fixed point keeps long sequences in memory

// Per pixel of fwd's source (CV_32FC2 flows): the forward-backward error, inf where the flow
// leaves the image.
cv::Mat forward_backward_errors(const cv::Mat& fwd, const cv::Mat& bwd);

// a, b: CV_8U working-resolution images of one size.
PairFlow compute_pair_flow(cv::DISOpticalFlow& dis, const cv::Mat& a, const cv::Mat& b);

}  // namespace prism3d::sfm
