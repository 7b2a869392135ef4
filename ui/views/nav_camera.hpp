#pragma once
// Viewport navigation: orbit around a target or fly, in the OpenCV camera convention with world
// "up" = -y (COLMAP scenes mostly have y down). Produces render::Camera views of any size.
#include <Eigen/Core>
#include <vector>

#include "core/render/camera.hpp"

namespace prism3d::ui {

class NavCamera {
 public:
  enum class Mode { kOrbit, kFly };

  // Frames the Gaussians' 5th..95th percentile box.
  void frame(const std::vector<float>& means);
  // Takes the pose (camera-to-world) as the new eye, keeping the orbit distance.
  void set_pose(const Eigen::Matrix4d& T_wc);

  void orbit(float dx_pixels, float dy_pixels);
  void pan(float dx_pixels, float dy_pixels);
  void zoom(float wheel);
  void fly(const Eigen::Vector3f& move_camera_frame);  // in scene-scale units

  render::Camera camera(int width, int height) const;
  Eigen::Vector3d eye() const;
  double scale() const { return scale_; }
  Mode mode = Mode::kOrbit;
  float vertical_fov_deg = 50.0f;

 private:
  Eigen::Matrix3d rotation_wc() const;  // columns: camera x, y, z in world
  Eigen::Vector3d target_ = Eigen::Vector3d(0, 0, 0);
  double distance_ = 5.0, yaw_ = 0.0, pitch_ = 0.0, scale_ = 1.0;
};

}  // namespace prism3d::ui
