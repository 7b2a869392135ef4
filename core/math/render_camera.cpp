// render::Camera from COLMAP intrinsics and pose.
#include "core/math/render_camera.hpp"

#include <string>

#include "core/common/error.hpp"
#include "core/math/camera.hpp"
#include "core/math/so3.hpp"

namespace prism3d::math {

render::Camera to_render_camera(const CameraIntrinsics& pinhole, const Eigen::Vector4d& q_wxyz,
                                const Eigen::Vector3d& t) {
  validate_intrinsics(pinhole);
  if (pinhole.model != CameraModel::kPinhole && pinhole.model != CameraModel::kSimplePinhole)
    throw Error("camera " + std::to_string(pinhole.camera_id) + " (" +
                std::string(camera_model_info(pinhole.model).name) +
                "): a render camera needs PINHOLE or SIMPLE_PINHOLE intrinsics; undistort the images first");
  if (!(q_wxyz.squaredNorm() > 0) || !q_wxyz.allFinite() || !t.allFinite())
    throw Error("camera " + std::to_string(pinhole.camera_id) + ": pose quaternion must be non-zero and finite");
  render::Camera c;
  c.width = static_cast<int>(pinhole.width);
  c.height = static_cast<int>(pinhole.height);
  const auto& p = pinhole.params;
  if (pinhole.model == CameraModel::kSimplePinhole) {
    c.fx = c.fy = p[0];
    c.cx = p[1];
    c.cy = p[2];
  } else {
    c.fx = p[0];
    c.fy = p[1];
    c.cx = p[2];
    c.cy = p[3];
  }
  c.R = quaternion_to_rotation<double>(q_wxyz);
  c.t = t;
  return c;
}

}  // namespace prism3d::math
