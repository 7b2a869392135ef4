// Bézier (product of exponentials) trajectory. For Δ = E_0⋯E_M, E_j = Exp(b_j ξ_j),
// S_j = E_{j+1}⋯E_M, a change dξ_j is the right perturbation ε = b_j Ad(S_j⁻¹) 𝒥_r(b_j ξ_j) dξ_j
// of Δ (docs/method.md#trajectory-gradients).
#include <vector>

#include "core/math/trajectory_curves.hpp"
#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

Eigen::Matrix4d BezierTrajectory::delta(double u) const {
  return bezier_delta<double>(params().data(), num_knots(), u);
}

PoseJacobian BezierTrajectory::delta_jacobian(double u) const {
  const int K = num_knots();
  std::vector<double> b(K);
  std::vector<Vector6d> scaled(K);
  std::vector<Eigen::Matrix4d> E(K);
  for (int j = 0; j < K; ++j) {
    b[j] = bernstein(K - 1, j, u);
    scaled[j] = b[j] * knot(params().data(), j);
    E[j] = se3_exp<double>(scaled[j]);
  }
  PoseJacobian J(6, 6 * K);
  Eigen::Matrix4d S = Eigen::Matrix4d::Identity();  // S_j, built from the back
  for (int j = K - 1; j >= 0; --j) {
    J.middleCols<6>(6 * j) = b[j] * se3_adjoint<double>(se3_inverse<double>(S)) * se3_right_jacobian<double>(scaled[j]);
    S = E[j] * S;
  }
  return J;
}

}  // namespace prism3d::math
