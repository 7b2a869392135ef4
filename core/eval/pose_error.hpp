#pragma once
// Pose accuracy (docs/method.md#pose-errors): APE of camera centres after Umeyama alignment (RMSE,
// mean, median, max), rotation error in degrees, relative APE (÷ GT scene radius), and the
// both-time-directions comparison of exposure sub-frame poses (docs/method.md#time-direction).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/eval/align.hpp"

namespace prism3d::eval {

// Geodesic angle between two rotations, acos((tr(R1 R2ᵀ) − 1)/2) in degrees (evaluated as an
// atan2 of the same sine and cosine, so it stays accurate near 0 and never gives NaN).
double rotation_error_deg(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2);

// Largest distance of the points from their mean (0 for fewer than two points).
double scene_radius(std::span<const Eigen::Vector3d> centres);

struct ErrorStats {
  double rmse = 0, mean = 0, median = 0, max = 0;
};
ErrorStats error_stats(std::span<const double> errors);

struct ApeResult {
  std::size_t count = 0;
  ErrorStats translation;   // ‖s R c_est + t − c_gt‖ after alignment
  ErrorStats rotation_deg;  // angle between R_align R_est and R_gt
  // The same angles with the rotation aligned on its own (R* = chordal mean of R_gt R_estᵀ): the
  // centres fix the rotation poorly on a nearly straight path, and wrong centres turn every camera
  // with them (docs/benchmarks.md#measurements-behind-the-codes-choices).
  ErrorStats rotation_aligned_deg;
  Similarity3 alignment;     // est → gt
  double gt_radius = 0;      // scene_radius of the GT centres
  double relative_rmse = 0;  // translation.rmse / gt_radius (NaN when the radius is 0)
};

// est and gt are camera-to-world poses, index-matched. Throws prism3d::Error on size mismatch.
ApeResult compute_ape(std::span<const Eigen::Matrix4d> est_T_wc, std::span<const Eigen::Matrix4d> gt_T_wc,
                      AlignMode mode = AlignMode::kSim3);

// Similarity est → gt from whole poses: the rotation from the orientations (chordal mean of
// R_gt R_estᵀ), then scale and translation fitting the centres under it. Unlike the centres' Umeyama
// it is fixed on a straight or short path; for mapping poses (novel views) between the frames.
// Throws prism3d::Error on size mismatch or no poses.
Similarity3 align_poses(std::span<const Eigen::Matrix4d> est_T_wc, std::span<const Eigen::Matrix4d> gt_T_wc);

struct DirectionalApeResult {
  ApeResult ape;               // over all sub-frames, with the chosen direction of each exposure
  std::vector<bool> reversed;  // per exposure: estimated sub-frames compared in reverse order
};

// est_subframes[i] and gt_subframes[i] are the n_i sub-frame poses of exposure i at matching
// normalised times. A blurry image does not know its direction of time, so each exposure is
// compared forward and reversed and the better kept: per_exposure = true chooses per image
// (alignment from direction-free exposure centroids first, then refined), false one global choice.
DirectionalApeResult compute_ape_both_directions(const std::vector<std::vector<Eigen::Matrix4d>>& est_subframes,
                                                 const std::vector<std::vector<Eigen::Matrix4d>>& gt_subframes,
                                                 AlignMode mode = AlignMode::kSim3, bool per_exposure = true);

// Mean of camera-to-world poses: mean centre and chordal mean rotation (the rotation nearest to
// the sum of the rotation matrices). For the sub-frames of one exposure this is the pose a blurry
// image shows, its intensities being the exposure's average. Throws prism3d::Error when empty.
Eigen::Matrix4d mean_pose(std::span<const Eigen::Matrix4d> T_wc);

}  // namespace prism3d::eval
