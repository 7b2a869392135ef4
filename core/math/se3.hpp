#pragma once
// SE(3) maths for poses and exposure trajectories (docs/method.md#se3-maths): twists ξ = (ρ, φ) with the
// translation part first, Exp/Log, adjoint, left/right Jacobians (Barfoot's Q block) and their
// inverses. Templates on Scalar (double, float, ceres::Jet); poses are 4×4 homogeneous matrices.
#include <Eigen/Core>

#include "core/math/so3.hpp"

namespace prism3d::math {

template <class S>
using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S>
using Mat4 = Eigen::Matrix<S, 4, 4>;
template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

template <class S>
Mat4<S> se3_from_rt(const Mat3<S>& R, const Vec3<S>& t) {
  Mat4<S> T = Mat4<S>::Identity();
  T.template topLeftCorner<3, 3>() = R;
  T.template topRightCorner<3, 1>() = t;
  return T;
}

// Inverse of a rigid transform (uses Rᵀ, not a general 4×4 inverse).
template <class S>
Mat4<S> se3_inverse(const Mat4<S>& T) {
  const Mat3<S> Rt = T.template topLeftCorner<3, 3>().transpose();
  return se3_from_rt<S>(Rt, Vec3<S>(-(Rt * T.template topRightCorner<3, 1>())));
}

// 4×4 matrix of the twist: [[φ^, ρ], [0, 0]].
template <class S>
Mat4<S> se3_hat(const Vec6<S>& xi) {
  Mat4<S> m = Mat4<S>::Zero();
  m.template topLeftCorner<3, 3>() = hat<S>(xi.template tail<3>());
  m.template topRightCorner<3, 1>() = xi.template head<3>();
  return m;
}
template <class S>
Vec6<S> se3_vee(const Mat4<S>& m) {
  Vec6<S> xi;
  xi.template head<3>() = m.template topRightCorner<3, 1>();
  xi.template tail<3>() = vee<S>(Mat3<S>(m.template topLeftCorner<3, 3>()));
  return xi;
}

template <class S>
Mat4<S> se3_exp(const Vec6<S>& xi) {
  const Vec3<S> rho = xi.template head<3>();
  const Vec3<S> phi = xi.template tail<3>();
  return se3_from_rt<S>(so3_exp<S>(phi), Vec3<S>(so3_left_jacobian<S>(phi) * rho));
}

template <class S>
Vec6<S> se3_log(const Mat4<S>& T) {
  const Vec3<S> phi = so3_log<S>(Mat3<S>(T.template topLeftCorner<3, 3>()));
  Vec6<S> xi;
  xi.template head<3>() = so3_left_jacobian_inv<S>(phi) * T.template topRightCorner<3, 1>();
  xi.template tail<3>() = phi;
  return xi;
}

// Ad(T) = [[R, t^R], [0, R]]: T Exp(ξ) T⁻¹ = Exp(Ad(T) ξ).
template <class S>
Mat6<S> se3_adjoint(const Mat4<S>& T) {
  const Mat3<S> R = T.template topLeftCorner<3, 3>();
  const Vec3<S> t = T.template topRightCorner<3, 1>();
  Mat6<S> A = Mat6<S>::Zero();
  A.template topLeftCorner<3, 3>() = R;
  A.template topRightCorner<3, 3>() = hat<S>(t) * R;
  A.template bottomRightCorner<3, 3>() = R;
  return A;
}

namespace detail {
// Barfoot's Q(ρ, φ), the upper-right block of the SE(3) left Jacobian.
template <class S>
Mat3<S> se3_q_block(const Vec3<S>& rho, const Vec3<S>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S t2 = phi.squaredNorm();
  S a, b, c;
  if (t2 < S(kSeriesTheta2)) {
    a = S(1.0 / 6) + t2 * (S(-1.0 / 120) + t2 * (S(1.0 / 5040) + t2 * (S(-1.0 / 362880) + t2 * S(1.0 / 39916800))));
    b = S(1.0 / 24) + t2 * (S(-1.0 / 720) + t2 * (S(1.0 / 40320) + t2 * (S(-1.0 / 3628800) + t2 * S(1.0 / 479001600))));
    c = S(1.0 / 120) +
        t2 * (S(-1.0 / 2520) + t2 * (S(1.0 / 120960) + t2 * (S(-1.0 / 9979200) + t2 * S(1.0 / 1245404160))));
  } else {
    const S t = sqrt(t2);
    const S s = sin(t);
    const S co = cos(t);
    a = (t - s) / (t2 * t);
    b = (t2 + S(2) * co - S(2)) / (S(2) * t2 * t2);
    c = (S(2) * t - S(3) * s + t * co) / (S(2) * t2 * t2 * t);
  }
  const Mat3<S> P = hat<S>(phi);
  const Mat3<S> Rh = hat<S>(rho);
  const Mat3<S> PR = P * Rh;
  const Mat3<S> RP = Rh * P;
  const Mat3<S> PRP = PR * P;
  return S(0.5) * Rh + a * (PR + RP + PRP) + b * (P * PR + RP * P - S(3) * PRP) + c * (PRP * P + P * PRP);
}
}  // namespace detail

// 𝒥_l(ξ) = [[J_l(φ), Q], [0, J_l(φ)]]: Exp(ξ + δ) ≈ Exp(𝒥_l(ξ)δ) Exp(ξ).
template <class S>
Mat6<S> se3_left_jacobian(const Vec6<S>& xi) {
  const Vec3<S> rho = xi.template head<3>();
  const Vec3<S> phi = xi.template tail<3>();
  const Mat3<S> J = so3_left_jacobian<S>(phi);
  Mat6<S> out = Mat6<S>::Zero();
  out.template topLeftCorner<3, 3>() = J;
  out.template bottomRightCorner<3, 3>() = J;
  out.template topRightCorner<3, 3>() = detail::se3_q_block<S>(rho, phi);
  return out;
}
// 𝒥_r(ξ) = 𝒥_l(−ξ): Exp(ξ + δ) ≈ Exp(ξ) Exp(𝒥_r(ξ)δ).
template <class S>
Mat6<S> se3_right_jacobian(const Vec6<S>& xi) {
  return se3_left_jacobian<S>(Vec6<S>(-xi));
}

template <class S>
Mat6<S> se3_left_jacobian_inv(const Vec6<S>& xi) {
  const Vec3<S> rho = xi.template head<3>();
  const Vec3<S> phi = xi.template tail<3>();
  const Mat3<S> Ji = so3_left_jacobian_inv<S>(phi);
  Mat6<S> out = Mat6<S>::Zero();
  out.template topLeftCorner<3, 3>() = Ji;
  out.template bottomRightCorner<3, 3>() = Ji;
  out.template topRightCorner<3, 3>() = -Ji * detail::se3_q_block<S>(rho, phi) * Ji;
  return out;
}
template <class S>
Mat6<S> se3_right_jacobian_inv(const Vec6<S>& xi) {
  return se3_left_jacobian_inv<S>(Vec6<S>(-xi));
}

}  // namespace prism3d::math
