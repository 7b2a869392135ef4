// Cumulative cubic B-spline trajectory on R³×SO(3).
#include "core/math/trajectory_curves.hpp"
#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

Eigen::Matrix4d CubicBsplineTrajectory::delta(double u) const {
  return cubic_bspline_delta<double>(params().data(), u);
}

PoseJacobian CubicBsplineTrajectory::delta_jacobian(double u) const {
  const auto tw = cubic_bspline_translation_weights(u);
  const auto rw = cubic_bspline_rotation_weights(u);
  return split_spline_jacobian(params().data(), 4, tw.data(), rw.data());
}

}  // namespace prism3d::math
