// The motionless trajectory (the "no blur model" baseline).
#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

Eigen::Matrix4d StaticTrajectory::delta(double) const { return Eigen::Matrix4d::Identity(); }
PoseJacobian StaticTrajectory::delta_jacobian(double) const { return PoseJacobian(6, 0); }

}  // namespace prism3d::math
