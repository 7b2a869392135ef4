#pragma once
// The relative exposure motions Δ(u) of every trajectory kind as Scalar templates (double for the
// trainer, ceres::Jet for the exact-derivative tests): knots are se(3) deltas (ρ, φ), 6 values
// each, stored knot after knot. The camera-to-world pose is T_wc(u) = T_wc,init · Δ(u)
// (or T_wc,init · Δ(½)⁻¹ Δ(u) when recentred, so the mid-exposure pose stays the init pose).
#include <Eigen/Core>
#include <array>
#include <string_view>

#include "core/math/se3.hpp"
#include "core/math/trajectory.hpp"

namespace prism3d::math {

// Bernstein basis B_j^M(u) = C(M,j)(1−u)^{M−j}u^j (products, so 0⁰ = 1 at the end points).
inline double bernstein(int M, int j, double u) {
  double binom = 1;
  for (int i = 1; i <= j; ++i) binom = binom * (M - j + i) / i;
  double v = binom;
  for (int i = 0; i < M - j; ++i) v *= (1 - u);
  for (int i = 0; i < j; ++i) v *= u;
  return v;
}

// Uniform cubic B-spline weights (BAD-Gaussians "cubic"): translation basis, and the cumulative
// rotation weights B̃_1..B̃_3.
inline std::array<double, 4> cubic_bspline_translation_weights(double u) {
  const double u2 = u * u, u3 = u2 * u, v = 1 - u;
  return {v * v * v / 6, (3 * u3 - 6 * u2 + 4) / 6, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6, u3 / 6};
}
inline std::array<double, 3> cubic_bspline_rotation_weights(double u) {
  const double u2 = u * u, u3 = u2 * u;
  return {(5 + 3 * u - 3 * u2 + u3) / 6, (1 + 3 * u + 3 * u2 - 2 * u3) / 6, u3 / 6};
}

template <class S>
Vec6<S> knot(const S* params, int j) {
  return Eigen::Map<const Vec6<S>>(params + 6 * j);
}

// Split R³×SO(3) spline over knots T_j = Exp(ξ_j): t(u) = Σ_k tw_k t_k,
// R(u) = R_0 Π_{k=1..K−1} Exp(rw_{k−1} Log(R_{k−1}ᵀ R_k)).
template <class S>
Mat4<S> split_spline_delta(const S* params, int num_knots, const double* tw, const double* rw) {
  Vec3<S> t = Vec3<S>::Zero();
  Mat3<S> R_prev, R;
  for (int k = 0; k < num_knots; ++k) {
    const Mat4<S> Tk = se3_exp<S>(knot(params, k));
    const Mat3<S> Rk = Tk.template topLeftCorner<3, 3>();
    t += S(tw[k]) * Vec3<S>(Tk.template topRightCorner<3, 1>());
    if (k == 0) {
      R = Rk;
    } else {
      const Vec3<S> omega = so3_log<S>(Mat3<S>(R_prev.transpose() * Rk));
      R = R * so3_exp<S>(Vec3<S>(S(rw[k - 1]) * omega));
    }
    R_prev = Rk;
  }
  return se3_from_rt<S>(R, t);
}

template <class S>
Mat4<S> linear_delta(const S* params, double u) {
  const double tw[2] = {1 - u, u};
  const double rw[1] = {u};
  return split_spline_delta<S>(params, 2, tw, rw);
}

template <class S>
Mat4<S> cubic_bspline_delta(const S* params, double u) {
  const auto tw = cubic_bspline_translation_weights(u);
  const auto rw = cubic_bspline_rotation_weights(u);
  return split_spline_delta<S>(params, 4, tw.data(), rw.data());
}

// Δ(u) = Π_{j=0..M} Exp(B_j(u) ξ_j), product in index order, M = num_knots − 1.
template <class S>
Mat4<S> bezier_delta(const S* params, int num_knots, double u) {
  Mat4<S> D = Mat4<S>::Identity();
  for (int j = 0; j < num_knots; ++j) D = D * se3_exp<S>(Vec6<S>(S(bernstein(num_knots - 1, j, u)) * knot(params, j)));
  return D;
}

// Δ(u) for a kind name as make_trajectory accepts it (trajectory_kind).
template <class S>
Mat4<S> trajectory_delta(std::string_view kind, const S* params, int num_knots, double u) {
  switch (trajectory_kind(kind)) {
    case TrajectoryKind::kLinear: return linear_delta<S>(params, u);
    case TrajectoryKind::kSpline: return cubic_bspline_delta<S>(params, u);
    case TrajectoryKind::kBezier: return bezier_delta<S>(params, num_knots, u);
    case TrajectoryKind::kStatic: break;
  }
  return Mat4<S>::Identity();
}

template <class S>
Mat4<S> trajectory_pose(std::string_view kind, const Eigen::Matrix4d& T_wc_init, const S* params, int num_knots,
                        double u, bool recentre) {
  const Mat4<S> T0 = T_wc_init.cast<S>();
  const Mat4<S> D = trajectory_delta<S>(kind, params, num_knots, u);
  if (!recentre) return T0 * D;
  return T0 * se3_inverse<S>(trajectory_delta<S>(kind, params, num_knots, 0.5)) * D;
}

}  // namespace prism3d::math
