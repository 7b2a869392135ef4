#pragma once
// SO(3) maths shared by poses, trajectories and bundle adjustment: hat/vee, Exp/Log, Jacobians,
// quaternion (w,x,y,z) <-> matrix. Templates on Scalar so double, float and ceres::Jet all work;
// this header never includes Ceres (Jet's sin/cos/sqrt/atan2 are found by ADL).
//
// Small angles use Taylor series in θ² (no sqrt of zero, so Jet derivatives stay finite at φ = 0);
// Log goes through a quaternion so it is accurate up to θ = π.
#include <Eigen/Core>
#include <cmath>

namespace prism3d::math {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S>
using Vec4 = Eigen::Matrix<S, 4, 1>;

namespace detail {
// Below θ² = kSeriesTheta2 every coefficient uses its series (5 terms: truncation < 1e-20 there);
// above it the closed forms lose at most ~1e-10 relative to cancellation.
inline constexpr double kSeriesTheta2 = 1e-2;

// Coefficients of φ^ and φ^² as functions of θ² (series) or θ (closed form).
template <class S>
struct So3Coeffs {
  S sin_over_t;        // sinθ/θ
  S one_minus_cos_t2;  // (1−cosθ)/θ²
  S t_minus_sin_t3;    // (θ−sinθ)/θ³
};

template <class S>
So3Coeffs<S> so3_coeffs(const S& t2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  So3Coeffs<S> c;
  if (t2 < S(kSeriesTheta2)) {
    c.sin_over_t = S(1) + t2 * (S(-1.0 / 6) + t2 * (S(1.0 / 120) + t2 * (S(-1.0 / 5040) + t2 * S(1.0 / 362880))));
    c.one_minus_cos_t2 =
        S(0.5) + t2 * (S(-1.0 / 24) + t2 * (S(1.0 / 720) + t2 * (S(-1.0 / 40320) + t2 * S(1.0 / 3628800))));
    c.t_minus_sin_t3 =
        S(1.0 / 6) + t2 * (S(-1.0 / 120) + t2 * (S(1.0 / 5040) + t2 * (S(-1.0 / 362880) + t2 * S(1.0 / 39916800))));
  } else {
    const S t = sqrt(t2);
    const S s = sin(t);
    const S h = sin(t * S(0.5));
    c.sin_over_t = s / t;
    c.one_minus_cos_t2 = S(2) * h * h / t2;  // 1−cosθ = 2 sin²(θ/2): no cancellation
    c.t_minus_sin_t3 = (t - s) / (t2 * t);
  }
  return c;
}

// (1 − (θ/2)cot(θ/2))/θ², the φ^² coefficient of J_l⁻¹ (singular only at θ = 2π).
template <class S>
S so3_inv_coeff(const S& t2) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (t2 < S(kSeriesTheta2))
    return S(1.0 / 12) + t2 * (S(1.0 / 720) + t2 * (S(1.0 / 30240) + t2 * (S(1.0 / 1209600) + t2 * S(1.0 / 47900160))));
  const S t = sqrt(t2);
  const S h = t * S(0.5);
  return (S(1) - h * cos(h) / sin(h)) / t2;
}
}  // namespace detail

template <class S>
Mat3<S> hat(const Vec3<S>& w) {
  Mat3<S> m;
  m << S(0), -w(2), w(1), w(2), S(0), -w(0), -w(1), w(0), S(0);
  return m;
}

// Inverse of hat; takes the antisymmetric part so a nearly-skew matrix gives its best vector.
template <class S>
Vec3<S> vee(const Mat3<S>& m) {
  return Vec3<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * S(0.5);
}

template <class S>
Mat3<S> so3_exp(const Vec3<S>& phi) {
  const auto c = detail::so3_coeffs<S>(phi.squaredNorm());
  const Mat3<S> W = hat<S>(phi);
  return Mat3<S>::Identity() + c.sin_over_t * W + c.one_minus_cos_t2 * (W * W);
}

// Unit quaternion (w,x,y,z) of a rotation matrix, w ≥ 0 (Shepperd: pivot on the largest of
// w², x², y², z² so nothing is divided by a small number).
template <class S>
Vec4<S> rotation_to_quaternion(const Mat3<S>& R) {
  using std::sqrt;
  const S tr = R(0, 0) + R(1, 1) + R(2, 2);
  Vec4<S> q;
  if (tr >= R(0, 0) && tr >= R(1, 1) && tr >= R(2, 2)) {
    const S s = sqrt(S(1) + tr) * S(2);  // 4w
    q << s * S(0.25), (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2)) {
    const S s = sqrt(S(1) + R(0, 0) - R(1, 1) - R(2, 2)) * S(2);  // 4x
    q << (R(2, 1) - R(1, 2)) / s, s * S(0.25), (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) >= R(2, 2)) {
    const S s = sqrt(S(1) + R(1, 1) - R(0, 0) - R(2, 2)) * S(2);  // 4y
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, s * S(0.25), (R(1, 2) + R(2, 1)) / s;
  } else {
    const S s = sqrt(S(1) + R(2, 2) - R(0, 0) - R(1, 1)) * S(2);  // 4z
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, s * S(0.25);
  }
  if (q(0) < S(0)) q = -q;
  return q / sqrt(q.squaredNorm());
}

// Rotation matrix of a quaternion (w,x,y,z); the quaternion is normalised first.
template <class S>
Mat3<S> quaternion_to_rotation(const Vec4<S>& q_in) {
  using std::sqrt;
  const Vec4<S> q = q_in / sqrt(q_in.squaredNorm());
  const S w = q(0), x = q(1), y = q(2), z = q(3);
  Mat3<S> R;
  R << S(1) - S(2) * (y * y + z * z), S(2) * (x * y - w * z), S(2) * (x * z + w * y),  //
      S(2) * (x * y + w * z), S(1) - S(2) * (x * x + z * z), S(2) * (y * z - w * x),   //
      S(2) * (x * z - w * y), S(2) * (y * z + w * x), S(1) - S(2) * (x * x + y * y);
  return R;
}

// Log of a unit quaternion (w,x,y,z) as a rotation vector with θ ∈ [0, π].
template <class S>
Vec3<S> quaternion_log(const Vec4<S>& q_in) {
  using std::atan2;
  using std::sqrt;
  const Vec4<S> q = q_in(0) < S(0) ? Vec4<S>(-q_in) : q_in;
  const Vec3<S> v = q.template tail<3>();
  const S w = q(0);
  const S n2 = v.squaredNorm();
  if (n2 < S(1e-10) * w * w) {
    // 2·atan(n/w)/n = (2/w)(1 − z²/3 + z⁴/5), z = n/w
    const S z2 = n2 / (w * w);
    return v * (S(2) / w * (S(1) + z2 * (S(-1.0 / 3) + z2 * S(1.0 / 5))));
  }
  const S n = sqrt(n2);
  return v * (S(2) * atan2(n, w) / n);
}

template <class S>
Vec3<S> so3_log(const Mat3<S>& R) {
  return quaternion_log<S>(rotation_to_quaternion<S>(R));
}

// Left Jacobian J_l(φ): Exp(φ + δ) ≈ Exp(J_l(φ)δ) Exp(φ).
template <class S>
Mat3<S> so3_left_jacobian(const Vec3<S>& phi) {
  const auto c = detail::so3_coeffs<S>(phi.squaredNorm());
  const Mat3<S> W = hat<S>(phi);
  return Mat3<S>::Identity() + c.one_minus_cos_t2 * W + c.t_minus_sin_t3 * (W * W);
}
// Right Jacobian J_r(φ) = J_l(−φ): Exp(φ + δ) ≈ Exp(φ) Exp(J_r(φ)δ).
template <class S>
Mat3<S> so3_right_jacobian(const Vec3<S>& phi) {
  return so3_left_jacobian<S>(Vec3<S>(-phi));
}

template <class S>
Mat3<S> so3_left_jacobian_inv(const Vec3<S>& phi) {
  const Mat3<S> W = hat<S>(phi);
  return Mat3<S>::Identity() - S(0.5) * W + detail::so3_inv_coeff<S>(phi.squaredNorm()) * (W * W);
}
template <class S>
Mat3<S> so3_right_jacobian_inv(const Vec3<S>& phi) {
  return so3_left_jacobian_inv<S>(Vec3<S>(-phi));
}

}  // namespace prism3d::math
