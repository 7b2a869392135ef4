// Linear (lerp + slerp) trajectory; its Jacobian is the one-segment case of the split spline.
#include "core/math/trajectory_curves.hpp"
#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

Eigen::Matrix4d LinearTrajectory::delta(double u) const { return linear_delta<double>(params().data(), u); }

PoseJacobian LinearTrajectory::delta_jacobian(double u) const {
  const double tw[2] = {1 - u, u};
  const double rw[1] = {u};
  return split_spline_jacobian(params().data(), 2, tw, rw);
}

}  // namespace prism3d::math
