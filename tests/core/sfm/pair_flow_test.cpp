// Pre-alignment of distant views (thumbnail NCC shift) and the triangle verification that
// removes a flow locked onto the wrong period.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/sfm/flow_verification.hpp"
#include "core/sfm/pair_flow.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

TEST(PairFlow, ThumbnailShiftAndFlowAcrossAThirdOfTheImage) {
  test::SyntheticRoom room;
  const auto views = test::sweep_views(2);
  const cv::Mat big = test::to_grey(room.render({views[0]}, 240, 120, 170, 1));
  // b(x + (50, 8)) = a(x): crops of one image 50 px apart, as distant views of a path.
  const cv::Mat a = big(cv::Rect(10, 10, 160, 100)).clone(), b = big(cv::Rect(60, 18, 160, 100)).clone();
  const ThumbnailShift s = thumbnail_shift(b, a);
  EXPECT_NEAR(s.shift.x, 50, 2.5);
  EXPECT_NEAR(s.shift.y, 8, 2.5);
  EXPECT_GT(s.ncc, 0.9);
  auto dis = cv::DISOpticalFlow::create(2);
  const PairFlow f = compute_pair_flow(*dis, b, a);
  EXPECT_GT(f.consistent_fraction, 0.4);
  // Where the flow is consistent it is the true shift.
  int good = 0, checked = 0;
  for (int y = 5; y < 95; y += 5)
    for (int x = 5; x < 100; x += 5) {
      const cv::Vec2s v = f.forward.at<cv::Vec2s>(y, x);
      if (v[0] < -500 * kFlowScale) continue;  // marked as leaving the image
      ++checked;
      good += std::hypot(v[0] / kFlowScale - 50, v[1] / kFlowScale - 8) < 1.0;
    }
  ASSERT_GT(checked, 100);
  EXPECT_GT(good, 0.9 * checked);
}

TEST(FlowVerification, RemovesTheEdgeThatBreaksItsTriangles) {
  // Four views 10 px apart; the flow 0-2 claims 35 px instead of 20 (wrong period).
  std::map<std::pair<int, int>, cv::Mat> flows;
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double d = (i == 0 && j == 2) ? 35 : 10.0 * (j - i);
      flows[{i, j}] = cv::Mat(80, 100, CV_16SC2, cv::Scalar(-d * kFlowScale, 0));
      flows[{j, i}] = cv::Mat(80, 100, CV_16SC2, cv::Scalar(d * kFlowScale, 0));
      edges.push_back({i, j});
    }
  const auto verdicts = verify_by_triangles(flows, edges);
  ASSERT_EQ(verdicts.size(), 6u);
  for (const auto& v : verdicts) {
    const bool wrong = v.a == 0 && v.b == 2;
    EXPECT_EQ(v.kept, !wrong) << v.a << "-" << v.b << " score " << v.score;
    if (!wrong) {
      EXPECT_GT(v.score, 0.9);
    }
  }
}

}  // namespace
}  // namespace prism3d::sfm
