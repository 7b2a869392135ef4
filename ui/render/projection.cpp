#include "ui/render/projection.hpp"

namespace prism3d::ui {

Eigen::Matrix4f view_projection(const render::Camera& cam, float n, float f) {
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  const double W = cam.width, H = cam.height;
  P(0, 0) = 2.0 * cam.fx / W;
  P(0, 2) = 2.0 * cam.cx / W - 1.0;
  P(1, 1) = -2.0 * cam.fy / H;
  P(1, 2) = 1.0 - 2.0 * cam.cy / H;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() = cam.R;
  V.topRightCorner<3, 1>() = cam.t;
  return (P * V).cast<float>();
}

render::Camera camera_from_pose(const Eigen::Matrix4d& T_wc, const render::Camera& intrinsics) {
  render::Camera c = intrinsics;
  const Eigen::Matrix3d R_wc = T_wc.topLeftCorner<3, 3>();
  c.R = R_wc.transpose();
  c.t = -c.R * T_wc.topRightCorner<3, 1>();
  return c;
}

}  // namespace prism3d::ui
