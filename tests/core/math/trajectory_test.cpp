// Exposure trajectories: analytic knot Jacobians/backward against ceres::Jet forward mode and
// central differences for every kind, knot magnitude and recentring; end-point, constant-curve
// and partition-of-unity properties; the factory; the rasterizer-gradient sign helper.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "core/common/error.hpp"
#include "core/math/trajectory.hpp"
#include "core/math/trajectory_curves.hpp"
#include "tests/core/math/deriv_report.hpp"

namespace prism3d::math {
namespace {

using test::DerivReport;

Eigen::Matrix4d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Vector6d xi;
  for (int i = 0; i < 6; ++i) xi(i) = n(rng);
  return se3_exp<double>(xi);
}

struct Case {
  std::string kind;
  int control_points;
};
const Case kCases[] = {{"linear", 2}, {"spline", 4}, {"bezier", 9}, {"bezier", 4}, {"bezier", 1}};
const double kMagnitudes[] = {1e-5, 1e-2, 0.3};
const double kTimes[] = {0.0, 0.13, 0.5, 0.77, 1.0};

// ∂ε/∂params with ε the right perturbation of T_wc(u), from forward-mode Jets (exact).
template <int N>
PoseJacobian jet_jacobian(const Trajectory& traj, std::string_view kind, double u) {
  using Jet = ceres::Jet<double, N>;
  const int P = traj.num_params();
  std::vector<Jet> p(P);
  for (int i = 0; i < P; ++i) p[i] = Jet(traj.params()[i], i);
  const Mat4<Jet> TJ =
      trajectory_pose<Jet>(kind, traj.reference_pose(), p.data(), traj.num_knots(), u, traj.recentre());
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = TJ(r, c).a;
  const Eigen::Matrix4d Ti = se3_inverse<double>(T);
  PoseJacobian J(6, P);
  for (int i = 0; i < P; ++i) {
    Eigen::Matrix4d dT;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) dT(r, c) = TJ(r, c).v[i];
    J.col(i) = se3_vee<double>(Eigen::Matrix4d(Ti * dT));
  }
  return J;
}

PoseJacobian jet_jacobian_any(const Trajectory& traj, std::string_view kind, double u) {
  switch (traj.num_params()) {
    case 6: return jet_jacobian<6>(traj, kind, u);
    case 12: return jet_jacobian<12>(traj, kind, u);
    case 24: return jet_jacobian<24>(traj, kind, u);
    case 54: return jet_jacobian<54>(traj, kind, u);
  }
  ADD_FAILURE() << "no Jet size for " << traj.num_params();
  return PoseJacobian(6, traj.num_params());
}

PoseJacobian fd_jacobian(const Trajectory& traj, double u, double h = 1e-6) {
  auto t = traj.clone();
  const Eigen::Matrix4d Ti = se3_inverse<double>(traj.pose(u));
  PoseJacobian J(6, traj.num_params());
  for (int i = 0; i < traj.num_params(); ++i) {
    const double p0 = traj.params()[i];
    t->params()[i] = p0 + h;
    const Vector6d ep = se3_log<double>(Eigen::Matrix4d(Ti * t->pose(u)));
    t->params()[i] = p0 - h;
    const Vector6d em = se3_log<double>(Eigen::Matrix4d(Ti * t->pose(u)));
    t->params()[i] = p0;
    J.col(i) = (ep - em) / (2 * h);
  }
  return J;
}

TEST(Trajectory, AnalyticJacobianMatchesJetAndFiniteDifferences) {
  std::mt19937 rng(11);
  for (const Case& c : kCases) {
    for (double mag : kMagnitudes) {
      for (bool recentre : {false, true}) {
        auto traj = make_trajectory(c.kind, c.control_points, random_pose(rng), recentre);
        traj->init_random(rng, mag);
        const std::string tag =
            c.kind + std::to_string(c.control_points) + " mag " + std::to_string(mag) + (recentre ? " recentre" : "");
        for (double u : kTimes) {
          const PoseJacobian J = traj->pose_jacobian(u);
          ASSERT_EQ(J.cols(), traj->num_params());
          const PoseJacobian Jj = jet_jacobian_any(*traj, c.kind, u);
          const PoseJacobian Jf = fd_jacobian(*traj, u);
          EXPECT_LT(DerivReport::get().record("trajectory " + c.kind + " vs Jet", J, Jj, 1e-3), 1e-10)
              << tag << " u " << u;
          EXPECT_LT(DerivReport::get().record("trajectory " + c.kind + " vs FD", J, Jf, 1e-3), 1e-6)
              << tag << " u " << u;
          if (Jj.cwiseAbs().maxCoeff() >= 0.1) {  // plain relative error where the Jacobian is not ~0
            DerivReport::get().record("trajectory " + c.kind + " vs Jet (|J|>=0.1)", J, Jj);
            DerivReport::get().record("trajectory " + c.kind + " vs FD (|J|>=0.1)", J, Jf);
          }
          // The Jet path evaluates the same templates as pose().
          EXPECT_LT((traj->pose(u) - trajectory_pose<double>(c.kind, traj->reference_pose(), traj->params().data(),
                                                             traj->num_knots(), u, recentre))
                        .norm(),
                    1e-14);
        }
      }
    }
  }
}

TEST(Trajectory, BackwardIsJacobianTransposeTimesGradient) {
  std::mt19937 rng(12);
  std::normal_distribution<double> n;
  for (const Case& c : kCases) {
    for (bool recentre : {false, true}) {
      auto traj = make_trajectory(c.kind, c.control_points, random_pose(rng), recentre);
      traj->init_random(rng, 0.05);
      const std::vector<double> u = Trajectory::sample_times(7);
      std::vector<Vector6d> g(u.size());
      for (auto& v : g)
        for (int i = 0; i < 6; ++i) v(i) = n(rng);
      const std::vector<double> grad = traj->backward(u, g);
      ASSERT_EQ(static_cast<int>(grad.size()), traj->num_params());
      Eigen::VectorXd ref = Eigen::VectorXd::Zero(traj->num_params());
      for (std::size_t k = 0; k < u.size(); ++k) ref += jet_jacobian_any(*traj, c.kind, u[k]).transpose() * g[k];
      const Eigen::Map<const Eigen::VectorXd> got(grad.data(), grad.size());
      EXPECT_LT(DerivReport::get().record("trajectory backward vs Jet", got, ref, 1e-3), 1e-10) << c.kind;
    }
  }
  auto traj = make_trajectory("bezier", 9, Eigen::Matrix4d::Identity());
  const std::vector<double> u = {0.0, 1.0};
  const std::vector<Vector6d> g(1);
  EXPECT_THROW(traj->backward(u, g), Error);
}

TEST(Trajectory, BezierEndPointsAndBasis) {
  std::mt19937 rng(13);
  for (int M : {0, 1, 3, 8}) {
    for (double u : {0.0, 0.2, 0.5, 0.9, 1.0}) {
      double sum = 0;
      for (int j = 0; j <= M; ++j) sum += bernstein(M, j, u);
      EXPECT_NEAR(sum, 1.0, 1e-14);
    }
  }
  EXPECT_NEAR(bernstein(8, 3, 0.4), 56 * std::pow(0.6, 5) * std::pow(0.4, 3), 1e-15);
  const Eigen::Matrix4d T0 = random_pose(rng);
  auto traj = make_trajectory("bezier", 9, T0);
  traj->init_random(rng, 0.2);
  const auto knot_exp = [&](int j) {
    return se3_exp<double>(Vector6d(Eigen::Map<const Vector6d>(traj->params().data() + 6 * j)));
  };
  EXPECT_LT((traj->pose(0.0) - T0 * knot_exp(0)).norm(), 1e-13);
  EXPECT_LT((traj->pose(1.0) - T0 * knot_exp(8)).norm(), 1e-13);
  EXPECT_GT((traj->pose(0.5) - T0 * knot_exp(4)).norm(), 1e-6);  // not an interpolant in between
}

TEST(Trajectory, EqualKnotsGiveConstantCurve) {
  std::mt19937 rng(14);
  std::normal_distribution<double> n;
  Vector6d xi;
  for (int i = 0; i < 6; ++i) xi(i) = 0.3 * n(rng);
  const Eigen::Matrix4d T0 = random_pose(rng);
  for (const Case& c : kCases) {
    for (bool recentre : {false, true}) {
      auto traj = make_trajectory(c.kind, c.control_points, T0, recentre);
      for (int j = 0; j < traj->num_knots(); ++j)
        for (int i = 0; i < 6; ++i) traj->params()[6 * j + i] = xi(i);
      const Eigen::Matrix4d expect = recentre ? T0 : Eigen::Matrix4d(T0 * se3_exp<double>(xi));
      for (double u : kTimes) EXPECT_LT((traj->pose(u) - expect).norm(), 1e-12) << c.kind << " u " << u;
    }
  }
}

TEST(Trajectory, LinearEndPointsAndSplineMidpoint) {
  std::mt19937 rng(15);
  const Eigen::Matrix4d T0 = random_pose(rng);
  auto lin = make_trajectory("linear", 9, T0);
  lin->init_random(rng, 0.3);
  const auto knot_exp = [](const Trajectory& t, int j) {
    return se3_exp<double>(Vector6d(Eigen::Map<const Vector6d>(t.params().data() + 6 * j)));
  };
  EXPECT_LT((lin->pose(0.0) - T0 * knot_exp(*lin, 0)).norm(), 1e-13);
  EXPECT_LT((lin->pose(1.0) - T0 * knot_exp(*lin, 1)).norm(), 1e-13);
  // Translation is a lerp of the knot translations.
  const Eigen::Matrix4d D = se3_inverse<double>(T0) * lin->pose(0.25);
  const Eigen::Vector3d t_expect =
      0.75 * knot_exp(*lin, 0).topRightCorner<3, 1>() + 0.25 * knot_exp(*lin, 1).topRightCorner<3, 1>();
  EXPECT_LT((D.topRightCorner<3, 1>() - t_expect).norm(), 1e-12);
  for (double u : {0.0, 0.4, 1.0}) {
    const auto tw = cubic_bspline_translation_weights(u);
    EXPECT_NEAR(tw[0] + tw[1] + tw[2] + tw[3], 1.0, 1e-15);
    const auto rw = cubic_bspline_rotation_weights(u);
    EXPECT_NEAR(rw[0], 1 - tw[0], 1e-15);
    EXPECT_NEAR(rw[1], tw[2] + tw[3], 1e-15);
    EXPECT_NEAR(rw[2], tw[3], 1e-15);
  }
}

TEST(Trajectory, RecentreKeepsMidPoseAndSampling) {
  std::mt19937 rng(16);
  const Eigen::Matrix4d T0 = random_pose(rng);
  for (const Case& c : kCases) {
    auto traj = make_trajectory(c.kind, c.control_points, T0, true);
    traj->init_random(rng, 0.3);
    EXPECT_LT((traj->pose(0.5) - T0).norm(), 1e-13) << c.kind;
    const auto one = traj->poses(1);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_LT((one[0] - traj->pose(0.5)).norm(), 0.0 + 1e-15);
    const auto many = traj->poses(15);
    ASSERT_EQ(many.size(), 15u);
    EXPECT_LT((many[14] - traj->pose(1.0)).norm(), 1e-15);
    EXPECT_LT((many[7] - traj->pose(0.5)).norm(), 1e-15);
    EXPECT_LT((many[3] - traj->pose(3.0 / 14)).norm(), 1e-15);
  }
  EXPECT_TRUE(Trajectory::sample_times(0).empty());
}

TEST(Trajectory, StaticAndFactory) {
  std::mt19937 rng(17);
  const Eigen::Matrix4d T0 = random_pose(rng);
  auto s = make_trajectory("static", 9, T0);
  EXPECT_EQ(s->kind(), "static");
  EXPECT_EQ(s->num_params(), 0);
  EXPECT_EQ(s->pose(0.3), T0);
  const std::vector<double> u = {0.0, 1.0};
  const std::vector<Vector6d> g(2, Vector6d::Ones());
  EXPECT_TRUE(s->backward(u, g).empty());
  EXPECT_EQ(make_trajectory("linear", 9, T0)->num_knots(), 2);
  EXPECT_EQ(make_trajectory("spline", 9, T0)->kind(), "cubic_bspline");
  EXPECT_EQ(make_trajectory("cubic_bspline", 9, T0)->num_params(), 24);
  auto b = make_trajectory("bezier", 9, T0, true);
  EXPECT_EQ(b->num_params(), 54);
  EXPECT_TRUE(b->recentre());
  b->set_reference_pose(Eigen::Matrix4d::Identity());
  EXPECT_EQ(b->reference_pose(), Eigen::Matrix4d::Identity());
  EXPECT_THROW(make_trajectory("helix", 9, T0), Error);
  EXPECT_THROW(make_trajectory("bezier", 0, T0), Error);
  // init_random draws with the requested spread.
  auto big = make_trajectory("bezier", 64, T0);
  big->init_random(rng, 1e-5);
  double ss = 0;
  for (double p : big->params()) ss += p * p;
  EXPECT_NEAR(std::sqrt(ss / big->num_params()), 1e-5, 2e-6);
}

// The rasterizer's dL/dδ (V ← Exp(δ)V) converts to the trajectory's dL/dε (T_wc ← T_wc Exp(ε)).
TEST(Trajectory, WorldToCameraLeftToC2wRightSign) {
  std::mt19937 rng(18);
  std::normal_distribution<double> n;
  const Eigen::Matrix4d T_wc = random_pose(rng);
  std::vector<Eigen::Vector4d> pts(5);
  std::vector<Eigen::Vector4d> w(5);
  for (int i = 0; i < 5; ++i) {
    pts[i] << n(rng), n(rng), n(rng), 1;
    w[i] << n(rng), n(rng), n(rng), 0;
  }
  const auto loss_of_V = [&](const Eigen::Matrix4d& V) {
    double L = 0;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector4d p = V * pts[i];
      L += w[i].dot(p) + 0.5 * p.head<3>().squaredNorm();
    }
    return L;
  };
  const Eigen::Matrix4d V = se3_inverse<double>(T_wc);
  const double h = 1e-6;
  Vector6d d_delta, d_eps;
  for (int i = 0; i < 6; ++i) {
    Vector6d e = Vector6d::Zero();
    e(i) = h;
    d_delta(i) = (loss_of_V(se3_exp<double>(e) * V) - loss_of_V(se3_exp<double>(Vector6d(-e)) * V)) / (2 * h);
    d_eps(i) = (loss_of_V(se3_inverse<double>(Eigen::Matrix4d(T_wc * se3_exp<double>(e)))) -
                loss_of_V(se3_inverse<double>(Eigen::Matrix4d(T_wc * se3_exp<double>(Vector6d(-e)))))) /
               (2 * h);
  }
  EXPECT_LT((world_to_camera_left_to_c2w_right(d_delta) - d_eps).norm(), 1e-7 * (1 + d_eps.norm()));
}

}  // namespace
}  // namespace prism3d::math
