#pragma once
// Umeyama alignment of point sets (camera centres) for pose evaluation (docs/method.md#pose-errors): Sim(3) for
// monocular SfM (arbitrary scale), SE(3) when the scale is known.
#include <Eigen/Core>
#include <span>

namespace prism3d::eval {

// x ↦ s·R·x + t.
struct Similarity3 {
  double scale = 1.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return scale * R * x + t; }
  // A camera-to-world pose moved by the similarity: rotation R·R_wc, centre apply(c).
  Eigen::Matrix4d apply_pose(const Eigen::Matrix4d& T_wc) const;
  Eigen::Matrix4d matrix() const;  // [[sR, t], [0, 1]]
};

enum class AlignMode { kNone, kSE3, kSim3 };

// Least-squares similarity mapping src onto dst (est → gt). with_scale = false gives SE(3).
// Throws prism3d::Error for mismatched or empty inputs, or (with scale) coincident src points.
Similarity3 umeyama(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst, bool with_scale);
// kNone gives the identity (after the same input checks).
Similarity3 align_points(std::span<const Eigen::Vector3d> est, std::span<const Eigen::Vector3d> gt, AlignMode mode);

}  // namespace prism3d::eval
