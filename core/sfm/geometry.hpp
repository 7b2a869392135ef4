#pragma once
// Small multi-view geometry helpers of the builtin SfM: projection with the shared camera,
// undistortion, DLT triangulation and triangulation angles.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

Eigen::Matrix3d pose_rotation(const SfmPose& pose);
Eigen::Vector3d camera_centre(const SfmPose& pose);
// Pixel (COLMAP convention) of world point X; nullopt behind the camera.
std::optional<Eigen::Vector2d> project(const SfmCamera& camera, const SfmPose& pose, const Eigen::Vector3d& X);
// Undistorted normalised image coordinates of a pixel (inverts the SIMPLE_RADIAL distortion).
Eigen::Vector2d pixel_to_normalized(const SfmCamera& camera, const Eigen::Vector2d& xy);
// Undistorted pixel (the pinhole pixel with the same ray).
Eigen::Vector2d undistort_pixel(const SfmCamera& camera, const Eigen::Vector2d& xy);

// Linear (DLT) triangulation from normalised coordinates and world->camera [R|t] rows.
std::optional<Eigen::Vector3d> triangulate_dlt(const std::vector<Eigen::Matrix<double, 3, 4>>& proj,
                                               const std::vector<Eigen::Vector2d>& normalized);
// Angle (rad) between the rays from two centres to X.
double triangulation_angle(const Eigen::Vector3d& c1, const Eigen::Vector3d& c2, const Eigen::Vector3d& X);

struct TriangulationCheck {
  double min_angle_rad = 0;     // the largest ray angle among the views must reach this
  double max_reproj_error = 4;  // px, every used observation
};
// Triangulates track from its inlier observations in registered images; checks cheirality,
// reprojection error and angle. On success sets xyz and has_point.
bool triangulate_track(const SfmState& state, SfmTrack& track, const TriangulationCheck& check);

// Reprojection error (px) of one observation of a track with a point; +inf behind the camera.
double reprojection_error(const SfmState& state, const SfmTrack& track, const SfmObservation& obs);

}  // namespace prism3d::sfm
