// Dense-flow tracks against the exact projections of a rendered synthetic room, and the view
// graphs for sequences and unordered sets.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "core/sfm/dense_tracks.hpp"
#include "core/sfm/view_graph.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

TEST(DenseTracks, FollowTheTrueProjectionsWithFbConfidence) {
  constexpr int W = 160, H = 120, n = 6;
  constexpr double f = 170;
  test::SyntheticRoom room;
  const auto views = test::sweep_views(n);
  std::vector<cv::Mat> grey;
  for (const auto& v : views) grey.push_back(test::to_grey(room.render({v}, W, H, f, 2)));
  TrackingOptions o;
  o.query_frames = 2;
  o.grid_spacing = 10;
  const TrackingResult r = track_dense(grey, sequential_pairs(n, {1, 2, 4}), o);
  EXPECT_EQ(r.flows, 2 * (5 + 4 + 2));
  ASSERT_GT(r.tracks.size(), 150u);
  EXPECT_LE(r.mean_fb_error, o.fb_threshold);
  std::vector<double> errors;
  for (const auto& t : r.tracks) {
    ASSERT_GE(t.obs.size(), 2u);
    for (size_t i = 1; i < t.obs.size(); ++i) EXPECT_LT(t.obs[i - 1].image, t.obs[i].image);
    // The 3-D point seen at the query observation (FB error 0), re-projected into the others.
    const auto& first = *std::find_if(t.obs.begin(), t.obs.end(), [](const auto& o) { return o.fb_error == 0; });
    const auto& v0 = views[first.image];
    const auto hit = room.intersect(v0.centre(), room.ray(v0, f, W / 2.0, H / 2.0, first.xy.x(), first.xy.y()));
    ASSERT_TRUE(hit.has_value());
    for (const auto& obs : t.obs) {
      EXPECT_LE(obs.fb_error, 1.5 * o.fb_threshold + 1e-6);
      const Eigen::Vector3d p = views[obs.image].R * hit->first + views[obs.image].t;
      const Eigen::Vector2d px(f * p.x() / p.z() + W / 2.0, f * p.y() / p.z() + H / 2.0);
      errors.push_back((px - obs.xy).norm());
    }
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.3);
  EXPECT_LT(errors[errors.size() * 9 / 10], 1.0);
}

// The pairs' flows computed two at a time give exactly the tracks of one at a time.
TEST(DenseTracks, TwoThreadsGiveTheTracksOfOne) {
  constexpr int W = 160, H = 120, n = 5;
  test::SyntheticRoom room;
  std::vector<cv::Mat> grey;
  for (const auto& v : test::sweep_views(n)) grey.push_back(test::to_grey(room.render({v}, W, H, 170, 2)));
  TrackingOptions one;
  TrackingOptions two = one;
  two.threads = 2;
  const auto edges = sequential_pairs(n, {1, 2});
  const TrackingResult a = track_dense(grey, edges, one), b = track_dense(grey, edges, two);
  ASSERT_GT(a.tracks.size(), 100u);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (size_t k = 0; k < a.pairs.size(); ++k) EXPECT_EQ(a.pairs[k].consistent_fraction, b.pairs[k].consistent_fraction);
  for (size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.tracks[i].obs.size(), b.tracks[i].obs.size());
    for (size_t j = 0; j < a.tracks[i].obs.size(); ++j) {
      EXPECT_EQ(a.tracks[i].obs[j].image, b.tracks[i].obs[j].image);
      EXPECT_EQ(a.tracks[i].obs[j].xy, b.tracks[i].obs[j].xy);
    }
  }
}

// A guessed edge (loop closure by similarity) that no triangle of flows confirms is not used,
// while the same edge given as a sequence edge is: with offsets {1} plus (0, 3), no third view
// is linked to both 0 and 3.
TEST(DenseTracks, AGuessedEdgeNeedsATriangleToBeKept) {
  constexpr int W = 160, H = 120, n = 5;
  test::SyntheticRoom room;
  const auto views = test::sweep_views(n);
  std::vector<cv::Mat> grey;
  for (const auto& v : views) grey.push_back(test::to_grey(room.render({v}, W, H, 170, 2)));
  auto edges = sequential_pairs(n, {1});
  edges.emplace_back(0, 3);
  auto verdict = [](const TrackingResult& r) {
    for (const auto& p : r.pairs)
      if (p.a == 0 && p.b == 3) return p;
    return PairReport{};
  };
  TrackingOptions o;
  o.query_frames = 1;
  const TrackingResult trusted = track_dense(grey, edges, o);
  const TrackingResult guessed = track_dense(grey, edges, o, {{0, 3}});
  ASSERT_EQ(verdict(trusted).a, 0);
  EXPECT_GT(verdict(trusted).consistent_fraction, o.min_consistent_fraction);
  EXPECT_EQ(verdict(trusted).triangle_score, -1);
  EXPECT_TRUE(verdict(trusted).kept);
  EXPECT_FALSE(verdict(guessed).kept);
  EXPECT_EQ(guessed.flows, trusted.flows - 2);
}

// Views far apart: the next-but-one pairs keep a small fraction of the neighbours' consistency
// (an orbit of 18 degrees per view: 0.07-0.11 against 0.19-0.36), on a room or forward path they
// keep more than half of it.
TEST(DenseTracks, WideSequenceStepsFromTheMedianConsistencyOfOffsetTwoAgainstOne) {
  auto reports = [](std::vector<double> near, std::vector<double> next, std::map<std::pair<int, int>, int>* offset) {
    std::vector<PairReport> pairs;
    offset->clear();
    for (size_t k = 0; k < near.size(); ++k) {
      pairs.push_back({int(k), int(k) + 1, near[k]});
      (*offset)[{int(k), int(k) + 1}] = 1;
    }
    for (size_t k = 0; k < next.size(); ++k) {
      pairs.push_back({int(k), int(k) + 2, next[k]});
      (*offset)[{int(k), int(k) + 2}] = 2;
    }
    pairs.push_back({0, 9, 0.9});  // a loop closure by similarity: no offset, not counted
    return pairs;
  };
  std::map<std::pair<int, int>, int> offset;
  auto orbit = reports({0.27, 0.36, 0.19, 0.3}, {0.07, 0.11, 0.3, 0.05}, &offset);
  EXPECT_TRUE(wide_sequence_steps(orbit, offset, 0.45));  // medians 0.3 and 0.11
  EXPECT_FALSE(wide_sequence_steps(orbit, offset, 0.3));
  EXPECT_FALSE(wide_sequence_steps(orbit, offset, 0));  // off
  auto room = reports({0.71, 0.67, 0.7}, {0.4, 0.03, 0.39}, &offset);
  EXPECT_FALSE(wide_sequence_steps(room, offset, 0.45));  // 0.39 / 0.70
  auto only_near = reports({0.3, 0.3}, {}, &offset);
  EXPECT_FALSE(wide_sequence_steps(only_near, offset, 0.45));
}

// On a room sweep the offset-2 pairs are as consistent as the neighbours: no wide steps. With a
// ratio no pair of offset 2 can reach, the steps are wide, and with drop_wide_steps those pairs
// are left out and only the neighbours' flows remain.
TEST(DenseTracks, WideStepsLeaveTheLongerSequencePairsOut) {
  constexpr int W = 160, H = 120, n = 6;
  test::SyntheticRoom room;
  const auto views = test::sweep_views(n);
  std::vector<cv::Mat> grey;
  for (const auto& v : views) grey.push_back(test::to_grey(room.render({v}, W, H, 170, 2)));
  const auto edges = sequential_pairs(n, {1, 2});
  std::map<std::pair<int, int>, int> offset;
  for (auto [a, b] : edges) offset[{a, b}] = b - a;
  TrackingOptions o;
  o.query_frames = 2;
  const TrackingResult near_steps = track_dense(grey, edges, o, {}, offset);
  EXPECT_EQ(near_steps.flows, 2 * (5 + 4));
  for (const auto& p : near_steps.pairs) EXPECT_FALSE(p.wide_step);
  EXPECT_FALSE(near_steps.wide_steps);
  o.min_wide_step_ratio = 10;
  const TrackingResult kept = track_dense(grey, edges, o, {}, offset);
  EXPECT_TRUE(kept.wide_steps);
  EXPECT_EQ(kept.flows, 2 * (5 + 4));  // told, not dropped
  o.drop_wide_steps = true;
  const TrackingResult wide = track_dense(grey, edges, o, {}, offset);
  EXPECT_TRUE(wide.wide_steps);
  EXPECT_EQ(wide.flows, 2 * 5);
  for (const auto& p : wide.pairs) {
    EXPECT_EQ(p.wide_step, p.b - p.a == 2);
    if (p.wide_step) {
      EXPECT_FALSE(p.kept);
    }
  }
  ASSERT_FALSE(wide.tracks.empty());
  for (const auto& t : wide.tracks) EXPECT_GE(t.obs.size(), 2u);
}

TEST(DenseTracks, ForwardBackwardErrorOfConsistentAndInconsistentFlows) {
  cv::Mat fwd(20, 20, CV_16SC2, cv::Scalar(3 * 32, -2 * 32)), bwd(20, 20, CV_16SC2, cv::Scalar(-3 * 32, 2 * 32));
  cv::Point2f moved;
  EXPECT_NEAR(forward_backward_error(fwd, bwd, {5.5f, 6.25f}, &moved), 0.0, 1e-6);
  EXPECT_NEAR(moved.x, 8.5f, 1e-5);
  EXPECT_NEAR(moved.y, 4.25f, 1e-5);
  cv::Mat wrong(20, 20, CV_16SC2, cv::Scalar(0, 0));
  EXPECT_NEAR(forward_backward_error(fwd, wrong, {5.f, 6.f}), std::hypot(3.0, 2.0), 1e-5);
  EXPECT_TRUE(std::isinf(forward_backward_error(fwd, bwd, {18.f, 1.f})));  // leaves the image
}

TEST(ViewGraph, SequentialAndSimilarityPairs) {
  const auto seq = sequential_pairs(6, {1, 2, 4});
  EXPECT_EQ(seq.size(), 5u + 4u + 2u);
  EXPECT_NE(std::find(seq.begin(), seq.end(), std::make_pair(1, 5)), seq.end());
  // Thumbnails of a room sweep: neighbours in the sequence are the most similar.
  test::SyntheticRoom room;
  const auto views = test::sweep_views(6);
  std::vector<cv::Mat> grey;
  for (const auto& v : views) grey.push_back(test::to_grey(room.render({v}, 64, 48, 68, 1)));
  const cv::Mat sim = thumbnail_similarity(grey);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sim.at<double>(i, i), 1.0, 1e-9);
  EXPECT_GT(sim.at<double>(0, 1), sim.at<double>(0, 5));
  EXPECT_GT(sim.at<double>(3, 2), sim.at<double>(3, 0));
  const auto pairs = similarity_pairs(sim, 1);
  // Connected: a spanning tree needs at least n-1 edges; every image appears.
  EXPECT_GE(pairs.size(), 5u);
  std::vector<int> degree(6, 0);
  for (auto [a, b] : pairs) {
    EXPECT_LT(a, b);
    ++degree[a];
    ++degree[b];
  }
  for (int d : degree) EXPECT_GT(d, 0);
}

}  // namespace
}  // namespace prism3d::sfm
