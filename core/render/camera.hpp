#pragma once
// A pinhole view for rendering: intrinsics in pixels (COLMAP convention: the top-left pixel's
// centre is (0.5, 0.5)) and the world-to-camera pose V = [R | t] (OpenCV axes: x right, y down,
// z forward). Distorted COLMAP cameras are undistorted to this model before training.
#include <Eigen/Core>

namespace prism3d::render {

struct Camera {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world -> camera rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // world -> camera translation

  Eigen::Vector3d center() const { return -R.transpose() * t; }
};

}  // namespace prism3d::render
