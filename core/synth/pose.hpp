#pragma once
// Rigid poses for the scene generator: SE(3) exp/log (xi = [rho; phi], docs/method.md#se3-maths),
// look-at construction in OpenCV axes, and conversion to a render::Camera.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/render/camera.hpp"

namespace prism3d::synth {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Isometry3d se3_exp(const Vector6d& xi);
Vector6d se3_log(const Eigen::Isometry3d& T);
// Geodesic interpolation a·Exp(s·Log(a⁻¹b)).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

// Camera-to-world pose of a camera at `eye` looking at `target` (OpenCV: x right, y down,
// z forward); `up` is the world direction that appears upwards in the image.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

struct Intrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};
// fx = fy from a horizontal field of view, principal point at the image centre.
Intrinsics intrinsics_from_hfov(int width, int height, double hfov_deg);
render::Camera make_camera(const Intrinsics& K, const Eigen::Isometry3d& c2w);

}  // namespace prism3d::synth
