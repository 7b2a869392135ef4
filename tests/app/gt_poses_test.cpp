// The benchmarks' exposure-mean GT pose (what `bench init` judges the initializer against), read
// from a gt/subframes.txt written here with a known answer: sub-frames turning about one axis by
// angles that grow with the square of the exposure time, so the mean pose is not the mid-exposure
// one; the chordal mean of rotations about one axis by a_i is the rotation by
// atan2(sum sin a_i, sum cos a_i), the centre is the plain mean.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "app/commands/gt_poses.hpp"
#include "core/eval/pose_error.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

TEST(GtExposureMeanPoses, ChordalMeanRotationAndPlainMeanCentreOfTheSubframes) {
  const fs::path scene = fs::temp_directory_path() / ("prism3d_gt_poses_" + std::to_string(::getpid()));
  fs::create_directories(scene / "gt");
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, -0.3).normalized();
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
  const int m = 9;
  double s = 0, c = 0;
  Eigen::Vector3d centre_sum = Eigen::Vector3d::Zero(), mid_centre = Eigen::Vector3d::Zero();
  {
    std::ofstream f(scene / "gt" / "subframes.txt");
    f.precision(17);
    for (int j = 0; j < m; ++j) {
      const double u = double(j) / (m - 1);
      const double a = 0.6 * u * u;  // 0 .. 0.6 rad, 0.15 at mid-exposure
      const Eigen::Matrix3d R = R0 * Eigen::AngleAxisd(a, axis).toRotationMatrix();
      const Eigen::Vector3d t(1.0 + u, -2.0 * u * u, 0.5);
      const Eigen::Quaterniond q(R);
      f << "view_000.png " << u << " " << t.x() << " " << t.y() << " " << t.z() << " " << q.x() << " " << q.y() << " "
        << q.z() << " " << q.w() << "\n";
      // A second view that stands still: its mean is its pose.
      f << "view_001.png " << u << " 3 4 5 0 0 0 1\n";
      s += std::sin(a), c += std::cos(a);
      centre_sum += t;
      if (j == m / 2) mid_centre = t;
    }
  }
  const auto means = gt_exposure_mean_poses(scene);
  fs::remove_all(scene);
  ASSERT_EQ(means.size(), 2u);
  const Eigen::Matrix4d& T = means.at("view_000.png");
  const Eigen::Matrix3d expect = R0 * Eigen::AngleAxisd(std::atan2(s, c), axis).toRotationMatrix();
  EXPECT_LT(eval::rotation_error_deg(T.topLeftCorner<3, 3>(), expect), 1e-6);
  EXPECT_LT((T.topRightCorner<3, 1>() - centre_sum / m).norm(), 1e-9);
  // Not the mid-exposure pose: the path turns faster late in the exposure.
  const Eigen::Matrix3d mid = R0 * Eigen::AngleAxisd(0.15, axis).toRotationMatrix();
  EXPECT_GT(eval::rotation_error_deg(T.topLeftCorner<3, 3>(), mid), 2.0);
  EXPECT_GT((T.topRightCorner<3, 1>() - mid_centre).norm(), 0.1);
  const Eigen::Matrix4d& still = means.at("view_001.png");
  EXPECT_LT((still.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_LT((still.topRightCorner<3, 1>() - Eigen::Vector3d(3, 4, 5)).norm(), 1e-12);
}

TEST(GtExposureMeanPoses, EmptyWithoutSubframes) {
  const fs::path scene = fs::temp_directory_path() / ("prism3d_gt_poses_none_" + std::to_string(::getpid()));
  fs::create_directories(scene);
  EXPECT_TRUE(gt_exposure_mean_poses(scene).empty());
  fs::remove_all(scene);
}

}  // namespace
}  // namespace prism3d::app
