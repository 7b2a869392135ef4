// Projection, undistortion and triangulation for the builtin SfM.
#include "core/sfm/geometry.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/math/so3.hpp"

namespace prism3d::sfm {

Eigen::Matrix3d pose_rotation(const SfmPose& pose) { return math::so3_exp<double>(pose.rotation); }

Eigen::Vector3d camera_centre(const SfmPose& pose) { return -pose_rotation(pose).transpose() * pose.translation; }

std::optional<Eigen::Vector2d> project(const SfmCamera& camera, const SfmPose& pose, const Eigen::Vector3d& X) {
  const Eigen::Vector3d p = pose_rotation(pose) * X + pose.translation;
  if (p.z() <= 1e-9) return std::nullopt;
  const double u = p.x() / p.z(), v = p.y() / p.z();
  const double d = 1 + camera.k1 * (u * u + v * v);
  return Eigen::Vector2d(camera.f * d * u + camera.cx, camera.f * d * v + camera.cy);
}

Eigen::Vector2d pixel_to_normalized(const SfmCamera& camera, const Eigen::Vector2d& xy) {
  const Eigen::Vector2d m((xy.x() - camera.cx) / camera.f, (xy.y() - camera.cy) / camera.f);
  if (camera.k1 == 0) return m;
  // Fixed point on u = m / (1 + k r²(u)); converges for the mild distortion SfM estimates.
  Eigen::Vector2d u = m;
  for (int it = 0; it < 20; ++it) u = m / (1 + camera.k1 * u.squaredNorm());
  return u;
}

Eigen::Vector2d undistort_pixel(const SfmCamera& camera, const Eigen::Vector2d& xy) {
  const Eigen::Vector2d u = pixel_to_normalized(camera, xy);
  return Eigen::Vector2d(camera.f * u.x() + camera.cx, camera.f * u.y() + camera.cy);
}

std::optional<Eigen::Vector3d> triangulate_dlt(const std::vector<Eigen::Matrix<double, 3, 4>>& proj,
                                               const std::vector<Eigen::Vector2d>& normalized) {
  const int n = static_cast<int>(proj.size());
  if (n < 2) return std::nullopt;
  Eigen::MatrixXd A(2 * n, 4);
  for (int i = 0; i < n; ++i) {
    A.row(2 * i) = normalized[i].x() * proj[i].row(2) - proj[i].row(0);
    A.row(2 * i + 1) = normalized[i].y() * proj[i].row(2) - proj[i].row(1);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return std::nullopt;
  return Eigen::Vector3d(h.head<3>() / h(3));
}

double triangulation_angle(const Eigen::Vector3d& c1, const Eigen::Vector3d& c2, const Eigen::Vector3d& X) {
  const Eigen::Vector3d a = (X - c1).normalized(), b = (X - c2).normalized();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

double reprojection_error(const SfmState& state, const SfmTrack& track, const SfmObservation& obs) {
  const auto p = project(state.camera, state.poses[obs.image], track.xyz);
  if (!p) return std::numeric_limits<double>::infinity();
  return (*p - obs.xy).norm();
}

bool triangulate_track(const SfmState& state, SfmTrack& track, const TriangulationCheck& check) {
  std::vector<Eigen::Matrix<double, 3, 4>> proj;
  std::vector<Eigen::Vector2d> norm;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& o : track.obs) {
    const SfmPose& pose = state.poses[o.image];
    if (!o.inlier || !pose.registered) continue;
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = pose_rotation(pose);
    P.col(3) = pose.translation;
    proj.push_back(P);
    norm.push_back(pixel_to_normalized(state.camera, o.xy));
    centres.push_back(camera_centre(pose));
  }
  const auto X = triangulate_dlt(proj, norm);
  if (!X || !X->allFinite()) return false;
  double max_angle = 0;
  for (size_t i = 0; i < centres.size(); ++i)
    for (size_t j = i + 1; j < centres.size(); ++j)
      max_angle = std::max(max_angle, triangulation_angle(centres[i], centres[j], *X));
  if (max_angle < check.min_angle_rad) return false;
  SfmTrack candidate = track;
  candidate.xyz = *X;
  for (const auto& o : track.obs) {
    if (!o.inlier || !state.poses[o.image].registered) continue;
    if (!(reprojection_error(state, candidate, o) <= check.max_reproj_error)) return false;
  }
  track.xyz = *X;
  track.has_point = true;
  return true;
}

}  // namespace prism3d::sfm
