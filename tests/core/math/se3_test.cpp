// SO(3)/SE(3): Exp/Log round trips (near 0 and near π), Jacobians against central differences and
// ceres::Jet, adjoint identity, series/closed-form seams, float and Jet instantiation.
#include <ceres/jet.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/math/se3.hpp"
#include "tests/core/math/deriv_report.hpp"

namespace prism3d::math {
namespace {

using test::DerivReport;
constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d random_axis(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Vector3d a(n(rng), n(rng), n(rng));
  return a.normalized();
}

const double kAngles[] = {0.0, 1e-12, 1e-8, 1e-5, 1e-3,       0.05,       0.0999,     0.1001,
                          0.5, 1.0,   2.0,  3.0,  kPi - 1e-3, kPi - 1e-5, kPi - 1e-7, kPi - 1e-9};

TEST(So3, ExpLogRoundTripAllAngles) {
  std::mt19937 rng(1);
  for (double theta : kAngles) {
    for (int rep = 0; rep < 5; ++rep) {
      const Eigen::Vector3d phi = theta * random_axis(rng);
      const Eigen::Matrix3d R = so3_exp<double>(phi);
      EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14) << theta;
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
      const Eigen::Vector3d back = so3_log<double>(R);
      EXPECT_LT((back - phi).norm(), 1e-13 * std::max(1.0, theta)) << "theta " << theta;
      EXPECT_LT((so3_exp<double>(back) - R).norm(), 1e-14);
    }
  }
}

TEST(So3, LogAtExactlyPiGivesAnglePi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -2).normalized();
  const Eigen::Matrix3d R = so3_exp<double>((kPi * axis).eval());
  const Eigen::Vector3d phi = so3_log<double>(R);
  EXPECT_NEAR(phi.norm(), kPi, 1e-12);
  EXPECT_LT((so3_exp<double>(phi) - R).norm(), 1e-13);
  EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-12);
}

TEST(Se3, ExpLogRoundTrip) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n;
  for (double theta : kAngles) {
    for (int rep = 0; rep < 5; ++rep) {
      Vector6d xi;
      xi << n(rng), n(rng), n(rng), theta * random_axis(rng);
      const Eigen::Matrix4d T = se3_exp<double>(xi);
      const Vector6d back = se3_log<double>(T);
      // Near π the translation part of Log is J_l⁻¹t with ‖J_l⁻¹‖ ~ θ²/4 growth: scale the bound.
      EXPECT_LT((back - xi).norm(), 1e-12 * std::max(1.0, theta * theta)) << "theta " << theta;
      EXPECT_LT((se3_exp<double>(back) - T).norm(), 1e-12);
      EXPECT_LT((se3_inverse<double>(T) * T - Eigen::Matrix4d::Identity()).norm(), 1e-13);
    }
  }
}

TEST(So3, QuaternionRoundTripAndNormalisation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  for (int rep = 0; rep < 50; ++rep) {
    Eigen::Vector4d q(n(rng), n(rng), n(rng), n(rng));
    const Eigen::Matrix3d R = quaternion_to_rotation<double>(q);  // q is not unit: normalised on use
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    Eigen::Vector4d qn = q.normalized();
    if (qn(0) < 0) qn = -qn;
    EXPECT_LT((rotation_to_quaternion<double>(R) - qn).norm(), 1e-14);
    // Hamilton convention: agrees with Eigen's quaternion (w,x,y,z constructor order).
    const Eigen::Quaterniond eq(q(0), q(1), q(2), q(3));
    EXPECT_LT((eq.normalized().toRotationMatrix() - R).norm(), 1e-14);
    // quaternion_log agrees with the matrix log.
    EXPECT_LT((quaternion_log<double>(q.normalized()) - so3_log<double>(R)).norm(), 1e-13);
  }
}

TEST(So3, HatVee) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.1, 0.4);
  EXPECT_LT((hat<double>(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((vee<double>(hat<double>(a)) - a).norm(), 1e-15);
  Vector6d xi;
  xi << 1, 2, 3, 0.1, 0.2, 0.3;
  EXPECT_LT((se3_vee<double>(se3_hat<double>(xi)) - xi).norm(), 1e-15);
}

// Central differences of a map R³/R⁶ → R³/R⁶.
template <int N, class F>
Eigen::Matrix<double, N, N> central_diff(F f, double h = 1e-6) {
  Eigen::Matrix<double, N, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> e = Eigen::Matrix<double, N, 1>::Zero();
    e(i) = h;
    J.col(i) = (f(e) - f(-e)) / (2 * h);
  }
  return J;
}

const double kJacAngles[] = {0.0, 1e-6, 1e-3, 0.05, 0.0999, 0.1001, 0.7, 1.5, 2.5, 3.0};

TEST(So3, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(4);
  for (double theta : kJacAngles) {
    const Eigen::Vector3d phi = theta * random_axis(rng);
    const Eigen::Matrix3d R = so3_exp<double>(phi);
    const auto fd_l = central_diff<3>([&](const Eigen::Vector3d& d) {
      return so3_log<double>(Eigen::Matrix3d(so3_exp<double>((phi + d).eval()) * R.transpose()));
    });
    const auto fd_r = central_diff<3>([&](const Eigen::Vector3d& d) {
      return so3_log<double>(Eigen::Matrix3d(R.transpose() * so3_exp<double>((phi + d).eval())));
    });
    // Inverse Jacobians are the derivatives of Log under left/right perturbation.
    const auto fd_li = central_diff<3>(
        [&](const Eigen::Vector3d& d) { return so3_log<double>(Eigen::Matrix3d(so3_exp<double>(d) * R)); });
    const auto fd_ri = central_diff<3>(
        [&](const Eigen::Vector3d& d) { return so3_log<double>(Eigen::Matrix3d(R * so3_exp<double>(d))); });
    const double tol = 1e-8;
    EXPECT_LT(DerivReport::get().record("so3 J_l vs FD", so3_left_jacobian<double>(phi), fd_l), tol) << theta;
    EXPECT_LT(DerivReport::get().record("so3 J_r vs FD", so3_right_jacobian<double>(phi), fd_r), tol) << theta;
    EXPECT_LT(DerivReport::get().record("so3 J_l^-1 vs FD", so3_left_jacobian_inv<double>(phi), fd_li), tol);
    EXPECT_LT(DerivReport::get().record("so3 J_r^-1 vs FD", so3_right_jacobian_inv<double>(phi), fd_ri), tol);
    EXPECT_LT(
        (so3_left_jacobian<double>(phi) * so3_left_jacobian_inv<double>(phi) - Eigen::Matrix3d::Identity()).norm(),
        1e-13);
  }
}

TEST(Se3, JacobiansMatchFiniteDifferencesAndJet) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  using Jet = ceres::Jet<double, 6>;
  for (double theta : kJacAngles) {
    Vector6d xi;
    xi << n(rng), n(rng), n(rng), theta * random_axis(rng);
    const Eigen::Matrix4d T = se3_exp<double>(xi);
    const Eigen::Matrix4d Ti = se3_inverse<double>(T);
    const auto fd_l = central_diff<6>(
        [&](const Vector6d& d) { return se3_log<double>(Eigen::Matrix4d(se3_exp<double>((xi + d).eval()) * Ti)); });
    const auto fd_r = central_diff<6>(
        [&](const Vector6d& d) { return se3_log<double>(Eigen::Matrix4d(Ti * se3_exp<double>((xi + d).eval()))); });
    const auto fd_li =
        central_diff<6>([&](const Vector6d& d) { return se3_log<double>(Eigen::Matrix4d(se3_exp<double>(d) * T)); });
    const auto fd_ri =
        central_diff<6>([&](const Vector6d& d) { return se3_log<double>(Eigen::Matrix4d(T * se3_exp<double>(d))); });
    const double tol = 1e-7;
    EXPECT_LT(DerivReport::get().record("se3 J_l vs FD", se3_left_jacobian<double>(xi), fd_l), tol) << theta;
    EXPECT_LT(DerivReport::get().record("se3 J_r vs FD", se3_right_jacobian<double>(xi), fd_r), tol) << theta;
    EXPECT_LT(DerivReport::get().record("se3 J_l^-1 vs FD", se3_left_jacobian_inv<double>(xi), fd_li), tol);
    EXPECT_LT(DerivReport::get().record("se3 J_r^-1 vs FD", se3_right_jacobian_inv<double>(xi), fd_ri), tol);

    // Exact: ε = vee(T⁻¹ ∂T/∂ξ_i) from forward-mode Jets is the i-th column of 𝒥_r(ξ).
    Vec6<Jet> xj;
    for (int i = 0; i < 6; ++i) xj(i) = Jet(xi(i), i);
    const Mat4<Jet> TJ = se3_exp<Jet>(xj);
    Matrix6d J_jet;
    for (int i = 0; i < 6; ++i) {
      Eigen::Matrix4d dT;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) dT(r, c) = TJ(r, c).v[i];
      J_jet.col(i) = se3_vee<double>(Eigen::Matrix4d(Ti * dT));
    }
    EXPECT_LT(DerivReport::get().record("se3 J_r vs Jet", se3_right_jacobian<double>(xi), J_jet), 1e-12) << theta;
  }
}

TEST(Se3, AdjointIdentity) {
  std::mt19937 rng(6);
  std::normal_distribution<double> n;
  for (int rep = 0; rep < 20; ++rep) {
    Vector6d a, xi;
    for (int i = 0; i < 6; ++i) a(i) = n(rng), xi(i) = 0.5 * n(rng);
    const Eigen::Matrix4d T = se3_exp<double>(a);
    const Eigen::Matrix4d lhs = se3_exp<double>((se3_adjoint<double>(T) * xi).eval());
    const Eigen::Matrix4d rhs = T * se3_exp<double>(xi) * se3_inverse<double>(T);
    EXPECT_LT((lhs - rhs).norm(), 1e-12);
  }
}

// Closed forms in long double vs the double series just below the seam θ² = 1e-2.
TEST(Se3, SeriesMatchClosedFormAtSeam) {
  for (long double t : {0.0999L, 0.07L, 0.03L}) {
    const long double t2 = t * t, s = std::sin(t), co = std::cos(t);
    const auto c = detail::so3_coeffs<double>(static_cast<double>(t2));
    EXPECT_NEAR(c.sin_over_t, static_cast<double>(s / t), 1e-16);
    EXPECT_NEAR(c.one_minus_cos_t2, static_cast<double>((1 - co) / t2), 1e-16);
    EXPECT_NEAR(c.t_minus_sin_t3, static_cast<double>((t - s) / (t2 * t)), 1e-16);
    EXPECT_NEAR(detail::so3_inv_coeff<double>(static_cast<double>(t2)),
                static_cast<double>((1 - t / 2 * std::cos(t / 2) / std::sin(t / 2)) / t2), 1e-15);
    // Q block: compare series (double) with closed form (long double) through ρ = e_x, φ = t e_y.
    const Eigen::Vector3d rho(1, 0.5, -0.25), phi = Eigen::Vector3d(0.3, 1, 0.2).normalized() * static_cast<double>(t);
    const Eigen::Matrix3d Q = detail::se3_q_block<double>(rho, phi);
    using M3 = Eigen::Matrix<long double, 3, 3>;
    const M3 P = hat<long double>(phi.cast<long double>()), Rh = hat<long double>(rho.cast<long double>());
    const long double a = (t - s) / (t2 * t), b = (t2 + 2 * co - 2) / (2 * t2 * t2),
                      cc = (2 * t - 3 * s + t * co) / (2 * t2 * t2 * t);
    const M3 Qc = 0.5L * Rh + a * (P * Rh + Rh * P + P * Rh * P) + b * (P * P * Rh + Rh * P * P - 3 * P * Rh * P) +
                  cc * (P * Rh * P * P + P * P * Rh * P);
    EXPECT_LT((Q - Qc.cast<double>()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Se3, FloatInstantiation) {
  Vec6<float> xi;
  xi << 0.1f, -0.2f, 0.3f, 0.4f, -0.5f, 0.6f;
  const Mat4<float> T = se3_exp<float>(xi);
  EXPECT_LT((se3_log<float>(T) - xi).norm(), 1e-5f);
  EXPECT_LT((se3_left_jacobian<float>(xi) * se3_left_jacobian_inv<float>(xi) - Mat6<float>::Identity()).norm(), 1e-5f);
  const Vec3<float> small(1e-4f, 0, 0);
  EXPECT_LT((so3_log<float>(so3_exp<float>(small)) - small).norm(), 1e-9f);
}

TEST(Se3, JetLogOfExpIsIdentityIncludingZero) {
  using Jet = ceres::Jet<double, 6>;
  for (double scale : {0.0, 1e-9, 0.3, 2.9, 3.14159}) {
    Vec6<Jet> xi;
    const double base[6] = {0.2, -0.1, 0.4, 0.5, -0.3, 0.8};
    const double rn = Eigen::Vector3d(base[3], base[4], base[5]).norm();
    for (int i = 0; i < 6; ++i) xi(i) = Jet(i < 3 ? base[i] : base[i] / rn * scale, i);
    const Vec6<Jet> back = se3_log<Jet>(se3_exp<Jet>(xi));
    Matrix6d D;
    for (int r = 0; r < 6; ++r) {
      EXPECT_NEAR(back(r).a, xi(r).a, 1e-12);
      for (int c = 0; c < 6; ++c) D(r, c) = back(r).v[c];
    }
    EXPECT_LT((D - Matrix6d::Identity()).cwiseAbs().maxCoeff(), 1e-9) << "scale " << scale;
    EXPECT_TRUE(D.allFinite());
  }
}

}  // namespace
}  // namespace prism3d::math
