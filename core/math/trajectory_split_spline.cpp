// Closed-form Jacobian of the split R³×SO(3) spline (linear and cubic B-spline kinds).
//
// With knots T_j = Exp(ξ_j) = (R_j, t_j), a change dξ_j is the right perturbation η_j = 𝒥_r(ξ_j)dξ_j
// of T_j, i.e. t_j += R_j η_ρ and R_j ← R_j Exp(η_φ). For R(u) = R_0 A_1⋯A_{K−1},
// A_k = Exp(w_k ω_k), ω_k = Log(M_k), M_k = R_{k−1}ᵀR_k:
//   dω_k = J_r⁻¹(ω_k)(c_k − M_kᵀ c_{k−1}),   A_k ← A_k Exp(w_k J_r(w_k ω_k) dω_k),
// so the body rotation perturbation is φ_ε = Σ_j C_j c_j with
//   C_0 = P_0ᵀ − G_1 M_1ᵀ,  C_k = G_k − G_{k+1} M_{k+1}ᵀ,  G_k = S_kᵀ w_k J_r(w_kω_k) J_r⁻¹(ω_k),
// S_k = A_{k+1}⋯A_{K−1}, P_0 = S_0; and ρ_ε = R(u)ᵀ Σ_j tw_j R_j η_j,ρ.
#include <vector>

#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

PoseJacobian split_spline_jacobian(const double* params, int num_knots, const double* tw, const double* rw) {
  const int K = num_knots;
  std::vector<Eigen::Matrix3d> R(K), M(K), A(K), S(K), G(K + 1, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> omega(K);
  std::vector<Matrix6d> Jr(K);
  for (int j = 0; j < K; ++j) {
    const Vector6d xi = Eigen::Map<const Vector6d>(params + 6 * j);
    R[j] = so3_exp<double>(xi.tail<3>());
    Jr[j] = se3_right_jacobian<double>(xi);
  }
  for (int k = 1; k < K; ++k) {
    M[k] = R[k - 1].transpose() * R[k];
    omega[k] = so3_log<double>(M[k]);
    A[k] = so3_exp<double>((rw[k - 1] * omega[k]).eval());
  }
  S[K - 1].setIdentity();
  for (int k = K - 1; k >= 1; --k) S[k - 1] = A[k] * S[k];
  const Eigen::Matrix3d Ru = R[0] * S[0];
  for (int k = 1; k < K; ++k)
    G[k] = S[k].transpose() * rw[k - 1] * so3_right_jacobian<double>((rw[k - 1] * omega[k]).eval()) *
           so3_right_jacobian_inv<double>(omega[k]);

  PoseJacobian J(6, 6 * K);
  for (int j = 0; j < K; ++j) {
    Eigen::Matrix3d C = G[j];
    if (j == 0) C = S[0].transpose();
    if (j + 1 < K) C -= G[j + 1] * M[j + 1].transpose();
    Matrix6d B = Matrix6d::Zero();
    B.topLeftCorner<3, 3>() = tw[j] * Ru.transpose() * R[j];
    B.bottomRightCorner<3, 3>() = C;
    J.middleCols<6>(6 * j) = B * Jr[j];
  }
  return J;
}

}  // namespace prism3d::math
