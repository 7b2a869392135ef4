// Focal-length starts of the incremental SfM on synthetic tracks with a known camera.
#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/sfm/focal_starts.hpp"
#include "synthetic_tracks.hpp"

namespace prism3d::sfm {
namespace {

SfmState make_tracks(double focal, int cameras, int points, unsigned seed) {
  return test::synthetic_tracks(focal, cameras, points, seed).state;
}

TEST(FocalStarts, KeepsTheModelThatExplainsTheMostObservations) {
  const double truth_f = 300;
  SfmState base = make_tracks(truth_f, 10, 600, 3);
  base.camera.f = 0.4 * truth_f;  // a focal estimate far too low, as under heavy blur
  IncrementalOptions options;
  options.log = [](const std::string&) {};

  // From the low start alone the two-view geometry fails (no pair keeps enough essential
  // inliers) or ends in a worse model.
  SfmState single = base;
  IncrementalReport one;
  bool single_ok = true;
  try {
    one = reconstruct_incremental(single, options);
  } catch (const Error&) {
    single_ok = false;
  }

  FocalStartReport report;
  const SfmState best = reconstruct_from_focal_starts(base, options, FocalStartOptions{}, &report);
  EXPECT_GE(report.passes, 4);
  EXPECT_EQ(report.best.registered, 10);
  if (single_ok) {
    EXPECT_GE(report.best.observations, one.observations);
  }
  EXPECT_NEAR(best.camera.f, truth_f, 0.03 * truth_f);
}

// The listed starts run two at a time give the model, report and progress lines of one at a time.
TEST(FocalStarts, TwoThreadsGiveTheModelAndLogOfOne) {
  SfmState base = make_tracks(300, 10, 600, 3);
  base.camera.f = 0.6 * 300;
  auto run = [&](int threads, std::vector<std::string>* lines, FocalStartReport* report) {
    IncrementalOptions options;
    options.log = [lines](const std::string& line) { lines->push_back(line); };
    FocalStartOptions starts;
    starts.threads = threads;
    return reconstruct_from_focal_starts(base, options, starts, report);
  };
  std::vector<std::string> log1, log2;
  FocalStartReport r1, r2;
  const SfmState a = run(1, &log1, &r1), b = run(2, &log2, &r2);
  EXPECT_EQ(log1, log2);
  EXPECT_EQ(r1.passes, r2.passes);
  EXPECT_EQ(r1.start_focal, r2.start_focal);
  EXPECT_EQ(a.camera.f, b.camera.f);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].registered, b.poses[i].registered);
    EXPECT_EQ(a.poses[i].rotation, b.poses[i].rotation);
    EXPECT_EQ(a.poses[i].translation, b.poses[i].translation);
  }
}

// The focal sweep's candidates scored two at a time pick the focal of one at a time.
TEST(FocalStarts, TheFocalSweepOnTwoThreadsPicksTheFocalOfOne) {
  SfmState base = make_tracks(300, 8, 400, 7);
  base.camera.f = 100;  // what the sweep returns when it finds no pair
  const double one = estimate_focal(base, 6, 0.5, 1);
  EXPECT_EQ(one, estimate_focal(base, 6, 0.5, 2));
  EXPECT_NEAR(one, 300, 0.25 * 300);  // a start, not the answer: 352 here
}

TEST(FocalStarts, AGivenFocalIsOnePass) {
  SfmState base = make_tracks(300, 8, 400, 5);
  FocalStartOptions one;
  one.factors = {1.0};
  one.retry_refined = false;
  FocalStartReport report;
  const SfmState s = reconstruct_from_focal_starts(base, IncrementalOptions{}, one, &report);
  EXPECT_EQ(report.passes, 1);
  EXPECT_EQ(report.best.registered, 8);
  EXPECT_NEAR(s.camera.f, 300, 6);
}

// Bundle adjustment may take a start to the right focal only from nearby: a pass whose focal
// moves more than max_focal_change x from its start counts as run away, even when it ends right
// (a far move is how forward level 11 reached a model with every camera step reversed).
TEST(FocalStarts, APassWhoseFocalMovesTooFarFromItsStartRanAway) {
  const double truth_f = 300;
  SfmState base = make_tracks(truth_f, 10, 600, 3);
  base.camera.f = 2.3 * truth_f;  // an estimate far too high
  IncrementalOptions options;
  FocalStartOptions far;
  far.factors = {1.0};
  far.retry_refined = false;
  far.max_focal_change = 100;  // the rule off: the pass ends near the truth, 2.3x from its start
  FocalStartReport report;
  const SfmState free = reconstruct_from_focal_starts(base, options, far, &report);
  ASSERT_EQ(report.best.registered, 10);
  EXPECT_NEAR(free.camera.f, truth_f, 0.03 * truth_f);

  far.max_focal_change = 2.0;  // the default: the same pass ran away, and no other start is left
  try {
    reconstruct_from_focal_starts(base, options, far, &report);
    ADD_FAILURE() << "a pass that moved its focal 2.3x was kept";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("moved more than"), std::string::npos) << e.what();
  }

  far.factors = {1.0, 0.45};  // a start near the truth is kept instead
  const SfmState near = reconstruct_from_focal_starts(base, options, far, &report);
  EXPECT_NEAR(report.start_focal, 0.45 * base.camera.f, 1e-9);
  EXPECT_NEAR(near.camera.f, truth_f, 0.03 * truth_f);
}

}  // namespace
}  // namespace prism3d::sfm
