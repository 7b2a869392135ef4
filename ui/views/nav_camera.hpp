#pragma once
// Viewport navigation: orbit around a target or fly, in the OpenCV camera convention. World "up"
// is -y (COLMAP scenes mostly have y down) until set_up() takes the cameras' own. Produces
// render::Camera views of any size.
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
  // The eye at the pose's centre looking along its axis, orbiting a target `distance` ahead.
  void look_through(const Eigen::Matrix4d& T_wc, double distance);
  // Looks along `forward` at the current target (the eye moves, the target stays).
  void face(const Eigen::Vector3d& forward);
  // World up for orbiting and the image's up (no roll about it); keeps the eye and target.
  void set_up(const Eigen::Vector3d& up);
  Eigen::Vector3d target() const { return target_; }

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
  Eigen::Vector3d forward() const;
  void set_forward(const Eigen::Vector3d& f);  // yaw and pitch of a direction
  // The orbit basis: down_ (world down), yaw 0 looks along fwd0_, yaw 90 deg along right0_.
  Eigen::Vector3d down_ = Eigen::Vector3d::UnitY(), fwd0_ = Eigen::Vector3d::UnitZ(),
                  right0_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d target_ = Eigen::Vector3d(0, 0, 0);
  double distance_ = 5.0, yaw_ = 0.0, pitch_ = 0.0, scale_ = 1.0;
};

}  // namespace prism3d::ui
