#include "ui/scene/camera_path.hpp"

#include <algorithm>
#include <cmath>

#include "core/math/camera_path.hpp"

namespace prism3d::ui {

CameraPath::Key key_from_camera(const render::Camera& cam) {
  CameraPath::Key k;
  k.T_wc.topLeftCorner<3, 3>() = cam.R.transpose();
  k.T_wc.topRightCorner<3, 1>() = -cam.R.transpose() * cam.t;
  k.vertical_fov_deg = 2.0 * std::atan(0.5 * cam.height / cam.fy) * 180.0 / M_PI;
  return k;
}

render::Camera camera_from_key(const CameraPath::Key& key, int width, int height) {
  render::Camera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * height / std::tan(key.vertical_fov_deg * M_PI / 360.0);
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  c.R = key.T_wc.topLeftCorner<3, 3>().transpose();
  c.t = -c.R * key.T_wc.topRightCorner<3, 1>();
  return c;
}

void CameraPath::add_keyframe(const render::Camera& cam) {
  if (kind_ == Kind::kRecording) clear();
  keys_.push_back(key_from_camera(cam));
}

void CameraPath::start_recording(double now_s, double fps) {
  clear();
  kind_ = Kind::kRecording;
  recording_ = true;
  fps_ = fps > 0 ? fps : 24;
  next_sample_s_ = now_s;
}

void CameraPath::sample(const render::Camera& cam, double now_s) {
  if (!recording_ || now_s < next_sample_s_) return;
  const Key k = key_from_camera(cam);
  const double dt = 1.0 / fps_;
  // A frame of the studio may take longer than a video frame: repeat the pose for each one missed.
  const int n = 1 + int(std::floor((now_s - next_sample_s_) / dt));
  for (int i = 0; i < n; ++i) keys_.push_back(k);
  next_sample_s_ += n * dt;
}

void CameraPath::clear() {
  keys_.clear();
  recording_ = false;
  kind_ = Kind::kKeyframes;
}

int CameraPath::frame_count(int frames) const {
  if (kind_ == Kind::kRecording) return int(keys_.size());
  return keys_.size() >= 2 ? std::max(frames, 2) : 0;
}

std::vector<render::Camera> CameraPath::cameras(int frames, int width, int height) const {
  std::vector<render::Camera> out;
  const int n = frame_count(frames);
  if (n == 0) return out;
  if (kind_ == Kind::kRecording) {
    for (const Key& k : keys_) out.push_back(camera_from_key(k, width, height));
    return out;
  }
  std::vector<Eigen::Matrix4d> poses;
  for (const Key& k : keys_) poses.push_back(k.T_wc);
  const std::vector<Eigen::Matrix4d> path = math::interpolate_poses(poses, n);
  for (int f = 0; f < n; ++f) {
    // The field of view changes linearly with the frame index between keyframes (approximate: the
    // path itself runs at constant speed, so frames are not spread evenly between keyframes).
    const double s = double(f) / (n - 1) * double(keys_.size() - 1);
    const size_t a = std::min(keys_.size() - 2, size_t(s));
    const double w = s - double(a);
    Key k;
    k.T_wc = path[f];
    k.vertical_fov_deg = (1 - w) * keys_[a].vertical_fov_deg + w * keys_[a + 1].vertical_fov_deg;
    out.push_back(camera_from_key(k, width, height));
  }
  return out;
}

}  // namespace prism3d::ui
