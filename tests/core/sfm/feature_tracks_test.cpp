// SIFT feature tracks against the exact projections of a rendered synthetic room.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "core/sfm/feature_tracks.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

TEST(FeatureTracks, JoinMatchesAcrossViewsAtTheTrueProjections) {
  constexpr int W = 200, H = 150, n = 5;
  constexpr double f = 210;
  test::SyntheticRoom room;
  const auto views = test::sweep_views(n);
  std::vector<cv::Mat> grey;
  for (const auto& v : views) grey.push_back(test::to_grey(room.render({v}, W, H, f, 2)));
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
  const FeatureTrackResult r = feature_tracks(grey, pairs);
  ASSERT_EQ(r.keypoints.size(), static_cast<size_t>(n));
  for (int k : r.keypoints) EXPECT_GT(k, 50);
  EXPECT_GE(r.pairs_verified, n - 1);
  ASSERT_GT(r.tracks.size(), 40u);
  size_t long_tracks = 0;
  std::vector<double> errors;
  for (const auto& t : r.tracks) {
    ASSERT_GE(t.obs.size(), 2u);
    for (size_t i = 1; i < t.obs.size(); ++i) EXPECT_LT(t.obs[i - 1].image, t.obs[i].image);
    long_tracks += t.obs.size() >= 3;
    // The 3-D point behind the first observation, re-projected into the other views.
    const auto& v0 = views[t.obs[0].image];
    const auto hit = room.intersect(v0.centre(), room.ray(v0, f, W / 2.0, H / 2.0, t.obs[0].xy.x(), t.obs[0].xy.y()));
    ASSERT_TRUE(hit.has_value());
    for (size_t i = 1; i < t.obs.size(); ++i) {
      const auto& v = views[t.obs[i].image];
      const Eigen::Vector3d p = v.R * hit->first + v.t;
      const Eigen::Vector2d px(f * p.x() / p.z() + W / 2.0, f * p.y() / p.z() + H / 2.0);
      errors.push_back((px - t.obs[i].xy).norm());
    }
  }
  EXPECT_GT(long_tracks, 20u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.35);
  EXPECT_LT(errors[errors.size() * 9 / 10], 1.5);
}

// Zooming by 2 about the top-left image corner maps COLMAP coordinates (pixel centres at +0.5)
// as x' = 2 x, but pixel indices as x' = 2 x + 0.5: a convention slip shows as a 0.5 px offset,
// which the room's small view changes above would hide.
TEST(FeatureTracks, ObservationsUseColmapPixelCentres) {
  constexpr int W = 240, H = 180;
  cv::Mat noise(H / 4, W / 4, CV_32F), smooth, small, big;
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::resize(noise, smooth, cv::Size(W, H), 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(smooth, smooth, cv::Size(0, 0), 1.5);
  smooth.convertTo(small, CV_8U);
  const cv::Mat zoom = (cv::Mat_<double>(2, 3) << 2, 0, 0.5, 0, 2, 0.5);  // index -> index
  cv::warpAffine(smooth, big, zoom, smooth.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  big.convertTo(big, CV_8U);
  const FeatureTrackResult r = feature_tracks({small, big}, {{0, 1}});
  ASSERT_GT(r.tracks.size(), 30u);
  std::vector<double> dx, dy;
  for (const auto& t : r.tracks) {
    ASSERT_EQ(t.obs.size(), 2u);
    dx.push_back(t.obs[1].xy.x() - 2 * t.obs[0].xy.x());
    dy.push_back(t.obs[1].xy.y() - 2 * t.obs[0].xy.y());
  }
  std::nth_element(dx.begin(), dx.begin() + dx.size() / 2, dx.end());
  std::nth_element(dy.begin(), dy.begin() + dy.size() / 2, dy.end());
  EXPECT_NEAR(dx[dx.size() / 2], 0.0, 0.1);
  EXPECT_NEAR(dy[dy.size() / 2], 0.0, 0.1);
}

TEST(FeatureTracks, UnrelatedImagesGiveNoTracks) {
  constexpr int W = 160, H = 120;
  test::SyntheticRoom room;
  const auto views = test::sweep_views(2);
  cv::Mat noise(H, W, CV_8U);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.2);
  const std::vector<cv::Mat> grey{test::to_grey(room.render({views[0]}, W, H, 170, 2)), noise};
  const FeatureTrackResult r = feature_tracks(grey, {{0, 1}});
  EXPECT_EQ(r.pairs_verified, 0);
  EXPECT_TRUE(r.tracks.empty());
}

}  // namespace
}  // namespace prism3d::sfm
