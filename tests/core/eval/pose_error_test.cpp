// APE after alignment with known similarities and noise, rotation error, relative APE, and the
// both-directions comparison of exposure sub-frames.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"

namespace prism3d::eval {
namespace {

Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& c) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = c;
  return T;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

Similarity3 some_similarity(std::mt19937& rng) {
  Similarity3 s;
  s.R = random_rotation(rng);
  s.scale = 0.37;
  s.t = Eigen::Vector3d(2, -1, 5);
  return s;
}

// gt = sim(est) exactly: est = sim⁻¹(gt).
Eigen::Matrix4d unapply(const Similarity3& s, const Eigen::Matrix4d& T) {
  return pose(s.R.transpose() * T.topLeftCorner<3, 3>(), s.R.transpose() * (T.topRightCorner<3, 1>() - s.t) / s.scale);
}

TEST(PoseError, RotationErrorDegrees) {
  const Eigen::Matrix3d A = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d B = A * Eigen::AngleAxisd(0.25, Eigen::Vector3d(0, 1, 0)).toRotationMatrix();
  EXPECT_NEAR(rotation_error_deg(A, B), 0.25 * 180 / M_PI, 1e-10);
  EXPECT_LT(rotation_error_deg(A, A), 1e-12);  // no NaN from round-off above 1
  EXPECT_NEAR(rotation_error_deg(A, A * Eigen::AngleAxisd(1e-9, Eigen::Vector3d::UnitX()).toRotationMatrix()),
              1e-9 * 180 / M_PI, 1e-15);
  const Eigen::Matrix3d C = A * Eigen::AngleAxisd(M_PI, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  EXPECT_NEAR(rotation_error_deg(A, C), 180.0, 1e-6);
}

// Cameras on a straight line: the centres fix no roll about it, so an estimate turned 180° about
// the line has zero centre error and reads 180° off after the centres' alignment, while its
// rotations, aligned on their own, are off only by the 2° each one was perturbed by.
TEST(PoseError, RotationAlignedOnItsOwnIgnoresTheRollAStraightPathLeavesOpen) {
  std::mt19937 rng(5);
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Matrix4d> gt, est;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
    const Eigen::Matrix3d off = Eigen::AngleAxisd(2.0 * M_PI / 180, axis).toRotationMatrix();
    gt.push_back(pose(R, Eigen::Vector3d(0, 0, 0.3 * i)));
    est.push_back(pose(flip * R * off, Eigen::Vector3d(0, 0, 0.3 * i)));
  }
  const ApeResult a = compute_ape(est, gt, AlignMode::kSim3);
  EXPECT_LT(a.translation.max, 1e-9);
  EXPECT_GT(a.rotation_deg.mean, 170.0);
  EXPECT_NEAR(a.rotation_aligned_deg.mean, 2.0, 0.25);
  EXPECT_LT(a.rotation_aligned_deg.max, 4.0);
  // The whole-pose alignment finds the turn, and the scale of centres half as far apart.
  std::vector<Eigen::Matrix4d> half = est;
  for (auto& T : half) T.topRightCorner<3, 1>() = 0.5 * T.topRightCorner<3, 1>() + Eigen::Vector3d(1, 2, 3);
  const Similarity3 p = align_poses(half, gt);
  EXPECT_LT(rotation_error_deg(p.R, flip.transpose()), 1.0);
  EXPECT_NEAR(p.scale, 2.0, 1e-3);  // (its rotation carries the perturbations' small mean)
  EXPECT_LT((p.apply(half[5].topRightCorner<3, 1>()) - gt[5].topRightCorner<3, 1>()).norm(), 0.01);
  EXPECT_THROW(align_poses(half, std::span<const Eigen::Matrix4d>(gt).first(3)), Error);
  // Where the centres do fix the rotation, both agree.
  std::vector<Eigen::Matrix4d> spread_gt, spread_est;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d c(std::cos(0.5 * i), std::sin(0.5 * i), 0.2 * i);
    spread_gt.push_back(pose(gt[i].topLeftCorner<3, 3>(), c));
    spread_est.push_back(pose(est[i].topLeftCorner<3, 3>(), flip * c));  // the whole estimate turned
  }
  const ApeResult b = compute_ape(spread_est, spread_gt, AlignMode::kSim3);
  EXPECT_LT(b.translation.max, 1e-9);
  EXPECT_NEAR(b.rotation_deg.mean, 2.0, 1e-9);
  // (aligned on their own, the rotations absorb a little of the random perturbations)
  EXPECT_NEAR(b.rotation_aligned_deg.mean, 2.0, 0.25);
}

TEST(PoseError, ApeIsZeroUnderExactSimilarityAndMatchesNoise) {
  std::mt19937 rng(41);
  std::normal_distribution<double> n;
  const Similarity3 s = some_similarity(rng);
  std::vector<Eigen::Matrix4d> gt, est, est_noisy;
  for (int i = 0; i < 40; ++i) {
    gt.push_back(pose(random_rotation(rng), Eigen::Vector3d(3 * n(rng), 3 * n(rng), n(rng))));
    est.push_back(unapply(s, gt.back()));
  }
  const ApeResult a = compute_ape(est, gt, AlignMode::kSim3);
  EXPECT_LT(a.translation.rmse, 1e-10);
  EXPECT_LT(a.rotation_deg.max, 1e-9);
  EXPECT_NEAR(a.alignment.scale, 0.37, 1e-12);  // est = sim⁻¹(gt), so est → gt is sim
  EXPECT_EQ(a.count, 40u);
  // SE(3) cannot undo the scale.
  EXPECT_GT(compute_ape(est, gt, AlignMode::kSE3).translation.rmse, 0.1);
  // No alignment: errors are the raw distances.
  const ApeResult none = compute_ape(gt, gt, AlignMode::kNone);
  EXPECT_EQ(none.translation.max, 0.0);

  // Isotropic noise of σ per axis on GT: RMSE ≈ σ√3 (less the 7 fitted degrees of freedom).
  const double sigma = 0.02;
  std::normal_distribution<double> e(0, sigma);
  std::vector<Eigen::Matrix4d> gt_noisy;
  for (int rep = 0; rep < 1; ++rep)
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Matrix4d g = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(3 * n(rng), 3 * n(rng), n(rng)));
      Eigen::Matrix4d gn = g;
      gn.topRightCorner<3, 1>() += Eigen::Vector3d(e(rng), e(rng), e(rng));
      gt_noisy.push_back(gn);
      est_noisy.push_back(unapply(s, g));
    }
  const ApeResult b = compute_ape(est_noisy, gt_noisy, AlignMode::kSim3);
  EXPECT_NEAR(b.translation.rmse, sigma * std::sqrt(3.0), 0.05 * sigma * std::sqrt(3.0));
  EXPECT_LE(b.translation.median, b.translation.max);
  EXPECT_GT(b.translation.mean, 0.0);
  EXPECT_NEAR(b.relative_rmse, b.translation.rmse / b.gt_radius, 1e-15);
}

TEST(PoseError, StatsAndRadius) {
  const std::vector<double> e = {3, 1, 2, 4};
  const ErrorStats s = error_stats(e);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4));
  const std::vector<Eigen::Vector3d> c = {{0, 0, 0}, {2, 0, 0}, {1, 3, 0}};
  EXPECT_NEAR(scene_radius(c), (Eigen::Vector3d(1, 3, 0) - Eigen::Vector3d(1, 1, 0)).norm(), 1e-15);
  EXPECT_EQ(scene_radius(std::vector<Eigen::Vector3d>{{1, 2, 3}}), 0.0);
  EXPECT_THROW(compute_ape(std::vector<Eigen::Matrix4d>(2), std::vector<Eigen::Matrix4d>(3)), Error);
}

TEST(PoseError, BothDirectionsPicksTheReversedExposures) {
  std::mt19937 rng(42);
  std::normal_distribution<double> n;
  const Similarity3 s = some_similarity(rng);
  std::vector<std::vector<Eigen::Matrix4d>> gt(12), est(12);
  std::vector<bool> flipped(12);
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d c0(4 * n(rng), 4 * n(rng), n(rng));
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * 0.3;
    for (int k = 0; k < 5; ++k) gt[i].push_back(pose(Eigen::Matrix3d::Identity(), c0 + dir * (k / 4.0 - 0.5)));
    flipped[i] = i % 3 == 1;
    for (int k = 0; k < 5; ++k) est[i].push_back(unapply(s, gt[i][flipped[i] ? 4 - k : k]));
  }
  const DirectionalApeResult r = compute_ape_both_directions(est, gt, AlignMode::kSim3, true);
  EXPECT_EQ(r.reversed, flipped);
  EXPECT_LT(r.ape.translation.rmse, 1e-10);
  EXPECT_EQ(r.ape.count, 60u);
  // Forward only would be worse.
  std::vector<Eigen::Matrix4d> fe, fg;
  for (int i = 0; i < 12; ++i)
    fe.insert(fe.end(), est[i].begin(), est[i].end()), fg.insert(fg.end(), gt[i].begin(), gt[i].end());
  EXPECT_GT(compute_ape(fe, fg).translation.rmse, 0.01);
  // Global choice: all reversed together.
  for (auto& e : est) std::reverse(e.begin(), e.end());
  const DirectionalApeResult g = compute_ape_both_directions(est, gt, AlignMode::kSim3, false);
  EXPECT_GT(g.ape.translation.rmse, 1e-3);  // the mixed directions cannot all be matched globally
  std::vector<std::vector<Eigen::Matrix4d>> all_rev = gt;
  for (auto& e : all_rev) {
    for (auto& T : e) T = unapply(s, T);
    std::reverse(e.begin(), e.end());
  }
  const DirectionalApeResult g2 = compute_ape_both_directions(all_rev, gt, AlignMode::kSim3, false);
  EXPECT_LT(g2.ape.translation.rmse, 1e-10);
  EXPECT_EQ(g2.reversed, std::vector<bool>(12, true));
  auto bad = est;
  bad[3].pop_back();
  EXPECT_THROW(compute_ape_both_directions(bad, gt), Error);
}

// Rotations about one axis by angles a_i: the chordal mean is the rotation by
// atan2(sum sin a_i, sum cos a_i); the centre is the plain mean.
TEST(MeanPose, ChordalMeanOfRotationsAboutOneAxis) {
  const double angles[] = {0.0, 0.1, 0.5};
  std::vector<Eigen::Matrix4d> poses;
  double s = 0, c = 0;
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angles[i], Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(i, 2.0 * i, -1.0);
    poses.push_back(T);
    s += std::sin(angles[i]), c += std::cos(angles[i]);
  }
  const Eigen::Matrix4d m = mean_pose(poses);
  const Eigen::Matrix3d expect =
      Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  EXPECT_LT(rotation_error_deg(m.topLeftCorner<3, 3>(), expect), 1e-9);
  EXPECT_LT((m.topRightCorner<3, 1>() - Eigen::Vector3d(1, 2, -1)).norm(), 1e-12);
  const double det = m.topLeftCorner<3, 3>().determinant();
  EXPECT_NEAR(det, 1.0, 1e-12);
  EXPECT_THROW(mean_pose(std::vector<Eigen::Matrix4d>{}), Error);
}

}  // namespace
}  // namespace prism3d::eval
