// The heavy-blur decision from numbers alone: when the second pass runs, which one, and which
// model it must beat.
#include "core/sfm/heavy_blur_policy.hpp"

#include <gtest/gtest.h>

namespace prism3d::sfm {
namespace {

// A first pass that registered every view of 20 at 640 px of 640, mean error `error` (full px).
PassSummary complete(double error) {
  PassSummary s;
  s.have_model = true;
  s.registered = 20;
  s.views = 20;
  s.mean_error_px = error;
  s.working_side_px = 640;
  s.full_side_px = 640;
  s.presmooth_px = 1.0;
  return s;
}

TEST(HeavyBlurPolicy, LightBlurKeepsTheFirstModel) {
  const HeavyBlurDecision d = heavy_blur_policy(complete(0.3), InitOptions{});
  EXPECT_EQ(d.action, HeavyBlurAction::kNone);
  EXPECT_FALSE(d.heavy);
  EXPECT_FALSE(d.missing);
  EXPECT_DOUBLE_EQ(d.working_error_px, 0.3);
}

TEST(HeavyBlurPolicy, HeavyBlurRunsTheBlurPathPassAndKeepsItOnATie) {
  const HeavyBlurDecision d = heavy_blur_policy(complete(0.8), InitOptions{});
  EXPECT_EQ(d.action, HeavyBlurAction::kBlurPaths);
  EXPECT_TRUE(d.heavy);
  EXPECT_TRUE(d.keep_on_tie);
}

TEST(HeavyBlurPolicy, TheErrorIsJudgedAtTheWorkingResolution) {
  PassSummary s = complete(0.8);
  s.full_side_px = 1280;  // working side 640: 0.4 working px, under 0.5
  EXPECT_EQ(heavy_blur_policy(s, InitOptions{}).action, HeavyBlurAction::kNone);
  EXPECT_DOUBLE_EQ(heavy_blur_policy(s, InitOptions{}).working_error_px, 0.4);
  InitOptions o;
  o.heavy_blur.error_px = 0.3;
  EXPECT_EQ(heavy_blur_policy(s, o).action, HeavyBlurAction::kBlurPaths);
}

TEST(HeavyBlurPolicy, PresmoothPassKeptOnATieOnlyUnderHeavyBlur) {
  InitOptions o;
  o.heavy_blur.pass = HeavyPass::kPresmooth;
  const HeavyBlurDecision heavy = heavy_blur_policy(complete(0.8), o);
  EXPECT_EQ(heavy.action, HeavyBlurAction::kPresmooth);
  EXPECT_TRUE(heavy.keep_on_tie);
  PassSummary missing = complete(0.3);
  missing.registered = 18;
  const HeavyBlurDecision m = heavy_blur_policy(missing, o);
  EXPECT_EQ(m.action, HeavyBlurAction::kPresmooth);
  EXPECT_TRUE(m.missing);
  EXPECT_FALSE(m.keep_on_tie);
}

TEST(HeavyBlurPolicy, MissingViewsRunTheLowPassEvenWithThePathPass) {
  PassSummary s = complete(0.8);
  s.registered = 19;
  const HeavyBlurDecision d = heavy_blur_policy(s, InitOptions{});
  EXPECT_EQ(d.action, HeavyBlurAction::kPresmooth);
  EXPECT_TRUE(d.heavy && d.missing);
  EXPECT_TRUE(d.keep_on_tie);  // heavy: as many views at the heavy sigma are the better model
}

TEST(HeavyBlurPolicy, NoModelRunsTheRetriesAtTheHeavySigma) {
  PassSummary s;
  s.views = 20;
  s.full_side_px = 640;
  s.presmooth_px = 1.0;
  const HeavyBlurDecision d = heavy_blur_policy(s, InitOptions{});
  EXPECT_EQ(d.action, HeavyBlurAction::kPresmoothRetries);
  EXPECT_FALSE(d.heavy);
  EXPECT_TRUE(d.missing);
  EXPECT_EQ(d.working_error_px, 0.0);
}

TEST(HeavyBlurPolicy, ZeroHeavySigmaTurnsThePassOff) {
  InitOptions o;
  o.heavy_blur.presmooth_px = 0;
  EXPECT_EQ(heavy_blur_policy(complete(5.0), o).action, HeavyBlurAction::kNone);
  PassSummary none;
  none.views = 20;
  none.presmooth_px = 1.0;
  EXPECT_EQ(heavy_blur_policy(none, o).action, HeavyBlurAction::kNone);
  // Nor does it run when the heavy sigma is no stronger than the first pass's.
  o.heavy_blur.presmooth_px = 1.0;
  EXPECT_EQ(heavy_blur_policy(complete(5.0), o).action, HeavyBlurAction::kNone);
}

TEST(HeavyBlurPolicy, PathsAlreadyEstimatedAreNotEstimatedAgain) {
  InitOptions o;
  o.flow.estimate_blur_paths = true;
  EXPECT_EQ(heavy_blur_policy(complete(0.8), o).action, HeavyBlurAction::kNone);
  o.heavy_blur.pass = HeavyPass::kPresmooth;  // the low-pass is a different pass: it runs
  EXPECT_EQ(heavy_blur_policy(complete(0.8), o).action, HeavyBlurAction::kPresmooth);
}

TEST(HeavyBlurPolicy, ACandidateReplacesTheBestWithMoreViewsOrOnATieWhenAsked) {
  PassSummary none;
  EXPECT_TRUE(replaces_best(0, none, false));  // anything beats no model
  const PassSummary best = complete(0.5);
  EXPECT_TRUE(replaces_best(21, best, false));
  EXPECT_FALSE(replaces_best(20, best, false));
  EXPECT_TRUE(replaces_best(20, best, true));
  EXPECT_FALSE(replaces_best(19, best, true));
}

}  // namespace
}  // namespace prism3d::sfm
