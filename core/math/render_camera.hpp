#pragma once
// Building a render::Camera from COLMAP data: PINHOLE/SIMPLE_PINHOLE intrinsics plus the
// world-to-camera pose as COLMAP stores it (quaternion (w,x,y,z), normalised on use, and t).
#include <Eigen/Core>

#include "core/math/camera_models.hpp"
#include "core/render/camera.hpp"

namespace prism3d::math {

// Throws prism3d::Error for a distorted model (undistort first, see undistort.hpp).
render::Camera to_render_camera(const CameraIntrinsics& pinhole, const Eigen::Vector4d& q_wxyz,
                                const Eigen::Vector3d& t);

}  // namespace prism3d::math
