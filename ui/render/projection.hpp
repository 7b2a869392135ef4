#pragma once
// Pinhole (OpenCV axes, pixel-centre +0.5 convention) to GL clip space, so overlays drawn with a
// matrix land on the same pixels as the splats projected in splat.vert.
#include <Eigen/Core>

#include "core/render/camera.hpp"

namespace prism3d::ui {

// clip = P * [R|t] * X; image row 0 is the top of the viewport.
Eigen::Matrix4f view_projection(const render::Camera& cam, float near_plane, float far_plane);

// World -> camera as a 4x4 from a camera-to-world pose, and back.
render::Camera camera_from_pose(const Eigen::Matrix4d& T_wc, const render::Camera& intrinsics);

}  // namespace prism3d::ui
