#include "ui/views/nav_camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace prism3d::ui {

Eigen::Vector3d NavCamera::forward() const {
  return std::cos(pitch_) * (std::sin(yaw_) * right0_ + std::cos(yaw_) * fwd0_) + std::sin(pitch_) * down_;
}

void NavCamera::set_forward(const Eigen::Vector3d& dir) {
  const Eigen::Vector3d f = dir.normalized();
  pitch_ = std::asin(std::clamp(f.dot(down_), -1.0, 1.0));
  yaw_ = std::atan2(f.dot(right0_), f.dot(fwd0_));
}

Eigen::Matrix3d NavCamera::rotation_wc() const {
  const Eigen::Vector3d f = forward();
  Eigen::Vector3d x = down_.cross(f);
  if (x.norm() < 1e-9) x = right0_;
  x.normalize();
  const Eigen::Vector3d y = f.cross(x);
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = f;
  return R;
}

Eigen::Vector3d NavCamera::eye() const { return target_ - distance_ * rotation_wc().col(2); }

void NavCamera::frame(const std::vector<float>& means) {
  const size_t n = means.size() / 3;
  if (n == 0) return;
  Eigen::Vector3d lo, hi, mid;
  for (int a = 0; a < 3; ++a) {
    std::vector<float> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = means[3 * i + a];
    auto at = [&](double q) {
      const size_t k = std::min(n - 1, static_cast<size_t>(q * (n - 1)));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      return double(v[k]);
    };
    lo[a] = at(0.05);
    hi[a] = at(0.95);
    mid[a] = at(0.5);
  }
  target_ = mid;
  scale_ = std::max(1e-3, (hi - lo).norm());
  const double half = vertical_fov_deg * M_PI / 360.0;
  distance_ = 0.6 * scale_ / std::tan(half) + 0.5 * scale_;
  yaw_ = 0.0;
  pitch_ = 0.0;
}

void NavCamera::set_pose(const Eigen::Matrix4d& T_wc) {
  set_forward(T_wc.block<3, 1>(0, 2));
  target_ = T_wc.block<3, 1>(0, 3) + distance_ * forward();
}

void NavCamera::look_through(const Eigen::Matrix4d& T_wc, double distance) {
  distance_ = std::max(distance, 1e-6);
  set_pose(T_wc);
}

void NavCamera::face(const Eigen::Vector3d& f) { set_forward(f); }

void NavCamera::set_up(const Eigen::Vector3d& up) {
  if (up.norm() < 1e-9) return;
  const Eigen::Vector3d f = forward();
  down_ = -up.normalized();
  // yaw 0 along the current view (levelled), so nothing jumps.
  Eigen::Vector3d level = f - f.dot(down_) * down_;
  fwd0_ = level.norm() > 1e-6 ? level.normalized() : Eigen::Vector3d(down_.unitOrthogonal());
  right0_ = down_.cross(fwd0_);
  set_forward(f);
}

void NavCamera::orbit(float dx, float dy) {
  yaw_ += 0.008 * dx;
  pitch_ = std::clamp(pitch_ - 0.008 * dy, -1.55, 1.55);
}

void NavCamera::pan(float dx, float dy) {
  const Eigen::Matrix3d R = rotation_wc();
  const double k = 0.0015 * distance_;
  target_ += -k * dx * R.col(0) - k * dy * R.col(1);
}

void NavCamera::zoom(float wheel) { distance_ = std::max(1e-3 * scale_, distance_ * std::pow(0.88, wheel)); }

void NavCamera::fly(const Eigen::Vector3f& m) {
  const Eigen::Matrix3d R = rotation_wc();
  target_ += scale_ * (R * m.cast<double>());
}

render::Camera NavCamera::camera(int width, int height) const {
  render::Camera c;
  c.width = width;
  c.height = height;
  c.fy = 0.5 * height / std::tan(vertical_fov_deg * M_PI / 360.0);
  c.fx = c.fy;
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  const Eigen::Matrix3d R_wc = rotation_wc();
  c.R = R_wc.transpose();
  c.t = -c.R * eye();
  return c;
}

}  // namespace prism3d::ui
