// Blur-equalised flow: the path kernel, commutation of the two blurs, and the flow between two
// differently blurred views of one shift.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <vector>

#include "core/sfm/cross_blur.hpp"
#include "core/sfm/pair_flow.hpp"
#include "blur_paths.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

TEST(CrossBlur, PathKernelPutsEqualMassAtEachDisplacement) {
  cv::Mat delta = cv::Mat::zeros(61, 61, CV_32F);
  delta.at<float>(30, 30) = 1;
  const BlurPath path = centred({{-6, 0}, {0, 0}, {6, 3}});  // centroid (0, 1)
  ASSERT_NEAR(path[2].y, 2.0f, 1e-6f);
  const cv::Mat out = blur_along(delta, path);
  EXPECT_NEAR(cv::sum(out)[0], 1.0, 1e-5);
  // A point at the centroid is spread over centroid + d: convolution, not correlation.
  EXPECT_NEAR(out.at<float>(29, 24), 1.0 / 3, 1e-5);
  EXPECT_NEAR(out.at<float>(29, 30), 1.0 / 3, 1e-5);
  EXPECT_NEAR(out.at<float>(32, 36), 1.0 / 3, 1e-5);
  // Half the scale halves the displacements; sub-pixel ones are split bilinearly.
  const cv::Mat half = blur_along(delta, path, 0.5);
  EXPECT_NEAR(half.at<float>(31, 33), 1.0 / 3, 1e-5);                           // (3, 1)
  EXPECT_NEAR(half.at<float>(29, 30) + half.at<float>(30, 30), 1.0 / 3, 1e-5);  // (0, -0.5)
  EXPECT_TRUE(cv::countNonZero(blur_along(delta, {}) != delta) == 0);
}

TEST(CrossBlur, EachViewBlurredAlongTheOthersPathGivesBothTheSameBlur) {
  test::SyntheticRoom room;
  cv::Mat sharp;
  test::to_grey(room.render({test::sweep_views(1)[0]}, 200, 150, 150, 1)).convertTo(sharp, CV_32F);
  const BlurPath pa = test::curved(14, 20, 6), pb = test::curved(10, 110, -8);
  const cv::Mat a = blur_along(sharp, pa), b = blur_along(sharp, pb);
  const cv::Rect inner(20, 20, 160, 110);  // away from the replicated borders
  const double before = cv::norm(a(inner), b(inner), cv::NORM_L1) / inner.area();
  const double after = cv::norm(blur_along(a, pb)(inner), blur_along(b, pa)(inner), cv::NORM_L1) / inner.area();
  EXPECT_GT(before, 2.0);  // grey levels
  EXPECT_LT(after, 0.01 * before);
}

// Median distance of the consistent flow from the true shift (px).
double flow_error(const PairFlow& f, cv::Point2f truth) {
  std::vector<double> e;
  for (int y = 10; y < f.forward.rows - 10; y += 3)
    for (int x = 10; x < f.forward.cols - 10; x += 3) {
      const cv::Vec2s v = f.forward.at<cv::Vec2s>(y, x);
      if (v[0] < -500 * kFlowScale) continue;
      e.push_back(std::hypot(v[0] / kFlowScale - truth.x, v[1] / kFlowScale - truth.y));
    }
  if (e.size() < 200) return 1e9;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

TEST(CrossBlur, FlowBetweenDifferentlyBlurredViewsMatchesTheirCentroids) {
  test::SyntheticRoom room;
  const cv::Mat big = test::to_grey(room.render({test::sweep_views(1)[0]}, 260, 190, 190, 1));
  // b(x) = a(x - (9, 5)) before the blur: the exposure-mean images of two views of one plane.
  const cv::Mat a0 = big(cv::Rect(20, 20, 200, 140)).clone(), b0 = big(cv::Rect(11, 15, 200, 140)).clone();
  const cv::Point2f shift(9, 5);
  const BlurPath pa = test::curved(16, 10, 10), pb = test::curved(12, 80, -9);
  const cv::Mat a = blur_along(a0, pa), b = blur_along(b0, pb);
  auto dis = cv::DISOpticalFlow::create(2);
  const double raw = flow_error(compute_pair_flow(*dis, a, b), shift);
  const double equalised = flow_error(compute_pair_flow(*dis, blur_along(a, pb), blur_along(b, pa)), shift);
  RecordProperty("raw_px", std::to_string(raw));
  RecordProperty("equalised_px", std::to_string(equalised));
  EXPECT_LT(equalised, 0.3);
  EXPECT_LT(equalised, 0.5 * raw) << "raw " << raw << " px, equalised " << equalised << " px";
}

}  // namespace
}  // namespace prism3d::sfm
