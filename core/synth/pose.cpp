#include "core/synth/pose.hpp"

#include "core/math/se3.hpp"

#include <cmath>

namespace prism3d::synth {
// Thin Isometry3d adapters over the project's one SE(3) implementation (core/math/se3.hpp).
Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  Eigen::Isometry3d T;
  T.matrix() = math::se3_exp<double>(xi);
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) { return math::se3_log<double>(T.matrix()); }

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  return a * se3_exp(s * se3_log(a.inverse() * b));
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

Intrinsics intrinsics_from_hfov(int width, int height, double hfov_deg) {
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

render::Camera make_camera(const Intrinsics& K, const Eigen::Isometry3d& c2w) {
  render::Camera cam;
  cam.width = K.width;
  cam.height = K.height;
  cam.fx = K.fx;
  cam.fy = K.fy;
  cam.cx = K.cx;
  cam.cy = K.cy;
  cam.R = c2w.linear().transpose();
  cam.t = -cam.R * c2w.translation();
  return cam;
}

}  // namespace prism3d::synth
