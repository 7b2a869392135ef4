// PnP registration of the incremental SfM on synthetic tracks where one view's tracks are
// partly wrong, as flow and features make them on an orbit's periodic floor.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/eval/pose_error.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/incremental.hpp"
#include "synthetic_tracks.hpp"

namespace prism3d::sfm {
namespace {

// Moves `fraction` of `image`'s observations 20-60 px away in a random direction.
void corrupt_view(SfmState& s, int image, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  for (auto& t : s.tracks)
    for (auto& o : t.obs) {
      if (o.image != image || U(rng) >= fraction) continue;
      const double a = 2 * M_PI * U(rng), r = 20 + 40 * U(rng);
      o.xy += r * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
}

double relative_rotation_error_deg(const SfmState& est, const SfmState& gt, int a, int b) {
  const Eigen::Matrix3d Re =
      math::so3_exp<double>(est.poses[b].rotation) * math::so3_exp<double>(est.poses[a].rotation).transpose();
  const Eigen::Matrix3d Rg =
      math::so3_exp<double>(gt.poses[b].rotation) * math::so3_exp<double>(gt.poses[a].rotation).transpose();
  return eval::rotation_error_deg(Re, Rg);
}

// Views 8 and 9 of the object orbit at level 1 had 45 % of their fine-refit matches on the
// right pose (99 of 214) and stayed unregistered under the majority rule; their poses were right.
TEST(Incremental, ViewsLeftOutWithMostMatchesWrongGetALastResortRatio) {
  auto data = test::synthetic_tracks(300, 10, 600, 11);
  IncrementalOptions options;
  options.bundle.refine_focal = false;
  options.last_resort_pnp_inlier_ratio = 0.4;  // what the builtin SfM's last refit takes
  corrupt_view(data.state, 6, 0.55, 4);
  SfmState s = data.state;
  const IncrementalReport report = reconstruct_incremental(s, options);
  EXPECT_EQ(report.registered, 10);
  ASSERT_TRUE(s.poses[6].registered);
  ASSERT_NE(report.init_a, 6);
  EXPECT_LT(relative_rotation_error_deg(s, data.truth, report.init_a, 6), 0.2);

  IncrementalOptions majority = options;  // the default: no last resort
  majority.last_resort_pnp_inlier_ratio = 0;
  SfmState strict = data.state;
  EXPECT_EQ(reconstruct_incremental(strict, majority).registered, 9);
  EXPECT_FALSE(strict.poses[6].registered);

  // Under 40 % the view stays out even though PnP would find its pose here: so few agreeing
  // matches among wrong ones is also what chance agreement on a wrong pose looks like.
  corrupt_view(data.state, 6, 0.5, 5);  // ~78 % wrong now
  SfmState worse = data.state;
  EXPECT_EQ(reconstruct_incremental(worse, options).registered, 9);
  EXPECT_FALSE(worse.poses[6].registered);
}

}  // namespace
}  // namespace prism3d::sfm
