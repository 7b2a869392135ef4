#include "ui/scene/exposure_pose.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace prism3d::ui {

Eigen::Matrix4d pose_at(const train::ImageTrajectory& traj, double u) {
  const auto& v = traj.virtual_poses;
  if (v.empty()) return traj.init_pose;
  if (v.size() == 1) return v[0];
  const double s = std::clamp(u, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const size_t i = std::min(static_cast<size_t>(s), v.size() - 2);
  const double w = s - static_cast<double>(i);
  const Eigen::Quaterniond qa(Eigen::Matrix3d(v[i].topLeftCorner<3, 3>()));
  const Eigen::Quaterniond qb(Eigen::Matrix3d(v[i + 1].topLeftCorner<3, 3>()));
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = qa.slerp(w, qb).toRotationMatrix();
  T.topRightCorner<3, 1>() = (1 - w) * v[i].topRightCorner<3, 1>() + w * v[i + 1].topRightCorner<3, 1>();
  return T;
}

render::Camera fit_intrinsics(const render::Camera& k, int width, int height) {
  render::Camera c;
  c.width = width;
  c.height = height;
  if (k.width <= 0 || k.height <= 0 || k.fx <= 0) {
    c.fx = c.fy = 0.5 * height / std::tan(25.0 * M_PI / 180.0);
    c.cx = 0.5 * width;
    c.cy = 0.5 * height;
    return c;
  }
  const double s = std::min(double(width) / k.width, double(height) / k.height);
  c.fx = k.fx * s;
  c.fy = k.fy * s;
  c.cx = k.cx * s + 0.5 * (width - k.width * s);
  c.cy = k.cy * s + 0.5 * (height - k.height * s);
  return c;
}

}  // namespace prism3d::ui
