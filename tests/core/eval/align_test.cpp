// Umeyama Sim(3)/SE(3): recovers known similarities exactly, is least-squares optimal under noise,
// handles reflections correctly, and rejects bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/common/error.hpp"
#include "core/eval/align.hpp"

namespace prism3d::eval {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

std::vector<Eigen::Vector3d> random_points(std::mt19937& rng, int count) {
  std::normal_distribution<double> n;
  std::vector<Eigen::Vector3d> p(count);
  for (auto& x : p) x = Eigen::Vector3d(n(rng), n(rng), 0.5 * n(rng));
  return p;
}

TEST(Align, RecoversKnownSimilarity) {
  std::mt19937 rng(31);
  for (int rep = 0; rep < 10; ++rep) {
    Similarity3 truth;
    truth.R = random_rotation(rng);
    truth.scale = 0.2 + 3.0 * std::uniform_real_distribution<double>(0, 1)(rng);
    truth.t = Eigen::Vector3d(1, -2, 3) * rep;
    const auto est = random_points(rng, 12);
    std::vector<Eigen::Vector3d> gt;
    for (const auto& x : est) gt.push_back(truth.apply(x));
    const Similarity3 s = umeyama(est, gt, true);
    EXPECT_NEAR(s.scale, truth.scale, 1e-12);
    EXPECT_LT((s.R - truth.R).norm(), 1e-12);
    EXPECT_LT((s.t - truth.t).norm(), 1e-11);
    EXPECT_NEAR(s.R.determinant(), 1.0, 1e-12);
    // SE(3) on a unit-scale copy.
    std::vector<Eigen::Vector3d> gt1;
    for (const auto& x : est) gt1.push_back(truth.R * x + truth.t);
    const Similarity3 r = align_points(est, gt1, AlignMode::kSE3);
    EXPECT_EQ(r.scale, 1.0);
    EXPECT_LT((r.R - truth.R).norm(), 1e-12);
    EXPECT_LT((r.t - truth.t).norm(), 1e-11);
  }
}

TEST(Align, NoisyPointsAreLeastSquaresOptimal) {
  std::mt19937 rng(32);
  std::normal_distribution<double> noise(0, 0.01);
  Similarity3 truth;
  truth.R = random_rotation(rng);
  truth.scale = 2.5;
  truth.t = Eigen::Vector3d(0.3, 0.1, -4);
  const auto est = random_points(rng, 200);
  std::vector<Eigen::Vector3d> gt;
  for (const auto& x : est) gt.push_back(truth.apply(x) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  const Similarity3 s = umeyama(est, gt, true);
  EXPECT_NEAR(s.scale, 2.5, 5e-3);
  EXPECT_LT((s.R - truth.R).norm(), 5e-3);
  const auto cost = [&](const Similarity3& a) {
    double c = 0;
    for (std::size_t i = 0; i < est.size(); ++i) c += (a.apply(est[i]) - gt[i]).squaredNorm();
    return c;
  };
  const double best = cost(s);
  // Any small perturbation of the solution is worse (it is the minimum).
  for (int k = 0; k < 7; ++k) {
    Similarity3 p = s;
    const double h = 1e-4;
    if (k < 3)
      p.t(k) += h;
    else if (k < 6)
      p.R = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k - 3)).toRotationMatrix() * p.R;
    else
      p.scale *= 1 + h;
    EXPECT_GT(cost(p), best) << k;
    EXPECT_LE(cost(s), cost(truth) + 1e-12);
  }
}

TEST(Align, ReflectedDataStillGivesRotation) {
  std::mt19937 rng(33);
  const auto est = random_points(rng, 20);
  std::vector<Eigen::Vector3d> gt;
  for (const auto& x : est) gt.push_back(Eigen::Vector3d(x(0), x(1), -x(2)));  // a mirror image
  const Similarity3 s = umeyama(est, gt, true);
  EXPECT_NEAR(s.R.determinant(), 1.0, 1e-12);
  EXPECT_LT((s.R * s.R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Align, PoseApplicationAndMatrix) {
  Similarity3 s;
  s.scale = 2;
  s.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.t = Eigen::Vector3d(1, 2, 3);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRightCorner<3, 1>() = Eigen::Vector3d(0.5, 0, -1);
  const Eigen::Matrix4d A = s.apply_pose(T);
  EXPECT_LT((A.topRightCorner<3, 1>() - s.apply(Eigen::Vector3d(0.5, 0, -1))).norm(), 1e-15);
  EXPECT_LT((A.topLeftCorner<3, 3>() - s.R).norm(), 1e-15);
  const Eigen::Vector4d h = s.matrix() * Eigen::Vector4d(0.5, 0, -1, 1);
  EXPECT_LT((h.head<3>() - s.apply(Eigen::Vector3d(0.5, 0, -1))).norm(), 1e-15);
}

TEST(Align, RejectsBadInput) {
  std::vector<Eigen::Vector3d> a(3, Eigen::Vector3d::Ones()), b(4, Eigen::Vector3d::Zero());
  EXPECT_THROW(umeyama(a, b, true), Error);
  EXPECT_THROW(umeyama(std::vector<Eigen::Vector3d>{}, std::vector<Eigen::Vector3d>{}, false), Error);
  b.resize(3);
  EXPECT_THROW(umeyama(a, b, true), Error);  // coincident points: no scale
  EXPECT_NO_THROW(umeyama(a, b, false));
  const Similarity3 id = align_points(a, b, AlignMode::kNone);
  EXPECT_EQ(id.scale, 1.0);
  EXPECT_EQ(id.t, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace prism3d::eval
