#pragma once
// The camera at exposure time u of one image, from the trainer's n virtual poses
// (u_k = k/(n-1)): translation lerp and rotation slerp between the two neighbours.
#include <Eigen/Core>

#include "core/train/snapshot.hpp"

namespace prism3d::ui {

Eigen::Matrix4d pose_at(const train::ImageTrajectory& traj, double u);

// The training intrinsics rescaled to fit `width` x `height` while keeping their aspect
// (letterboxed), for looking through a training camera in a viewport of another shape.
render::Camera fit_intrinsics(const render::Camera& intrinsics, int width, int height);

}  // namespace prism3d::ui
