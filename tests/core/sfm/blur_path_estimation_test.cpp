// Blur paths estimated from blurry views alone: four crops of one rendered wall, each blurred
// along its own curved path, must give back those paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/sfm/blur_path_estimation.hpp"
#include "blur_paths.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

// RMS distance between two paths of one length, either way round in time (the same kernel).
double path_error(const BlurPath& a, const BlurPath& b) {
  double fwd = 0, rev = 0;
  for (size_t j = 0; j < a.size(); ++j) {
    const cv::Point2f d1 = a[j] - b[j], d2 = a[j] - b[b.size() - 1 - j];
    fwd += d1.dot(d1), rev += d2.dot(d2);
  }
  return std::sqrt(std::min(fwd, rev) / a.size());
}

TEST(BlurPathEstimation, RecoversTheCurvedPathsOfFourViews) {
  test::SyntheticRoom room;
  cv::Mat big = test::to_grey(room.render({test::sweep_views(1)[0]}, 280, 190, 190, 1));
  const std::vector<BlurPath> truth = {test::curved(14, 15, 6), test::curved(10, 100, -7), test::curved(16, 60, 8),
                                       test::curved(12, 150, 5)};
  std::vector<cv::Mat> views;
  for (int i = 0; i < 4; ++i) {
    // Crops 8 px apart: the exposure-mean images of views of one plane.
    const cv::Mat crop = big(cv::Rect(10 + 8 * i, 15 + 2 * i, 220, 150)).clone();
    views.push_back(blur_along(crop, truth[i]));
  }
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {2, 3}, {0, 2}, {1, 3}};
  BlurPathEstimationOptions o;
  o.sweeps = 4;  // 0.08 px here; the default 8 is for real scenes
  const BlurPathEstimate e = estimate_blur_paths(views, edges, o);
  ASSERT_EQ(e.paths.size(), 4u);
  EXPECT_LT(e.cost_end, 0.5 * e.cost_start);
  std::vector<double> err;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(e.paths[i].size(), 11u);
    err.push_back(path_error(e.paths[i], truth[i]));
    RecordProperty("path_error_px_" + std::to_string(i), std::to_string(err.back()));
  }
  std::sort(err.begin(), err.end());
  // The straight 10-px start is 0.74-2.1 px from the truth (median 1.2).
  EXPECT_LT(err[1], 0.4);
  EXPECT_LT(err[3], 0.8);
}

// The alignments computed two pairs at a time give exactly the paths of one at a time.
TEST(BlurPathEstimation, TwoThreadsGiveThePathsOfOne) {
  test::SyntheticRoom room;
  cv::Mat big = test::to_grey(room.render({test::sweep_views(1)[0]}, 200, 140, 140, 1));
  std::vector<cv::Mat> views;
  for (int i = 0; i < 3; ++i)
    views.push_back(blur_along(big(cv::Rect(8 + 6 * i, 8 + 2 * i, 160, 110)).clone(), test::curved(10, 40 * i, 5)));
  const std::vector<std::pair<int, int>> edges = {{0, 1}, {1, 2}, {0, 2}};
  BlurPathEstimationOptions one;
  one.sweeps = 1;
  one.simplex_iterations = 10;
  BlurPathEstimationOptions two = one;
  two.threads = 2;
  const BlurPathEstimate a = estimate_blur_paths(views, edges, one), b = estimate_blur_paths(views, edges, two);
  EXPECT_EQ(a.cost_start, b.cost_start);
  EXPECT_EQ(a.cost_end, b.cost_end);
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (size_t i = 0; i < a.paths.size(); ++i) EXPECT_EQ(a.paths[i], b.paths[i]);
}

}  // namespace
}  // namespace prism3d::sfm
