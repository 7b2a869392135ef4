#include "core/train/adc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace prism3d::train {
namespace {

// Four Gaussians: 0 small + high gradient, 1 large + high gradient, 2 transparent, 3 plain.
struct Scene {
  render::Gaussians g;
  render::ScreenStats stats;
};

Scene make_scene() {
  Scene s;
  s.g.resize(4);
  s.g.set_zero();
  const float scales[4] = {0.005f, 0.05f, 0.02f, 0.02f};
  const float opacities[4] = {0.5f, 0.6f, 0.003f, 0.5f};
  for (int i = 0; i < 4; ++i) {
    s.g.quats[i * 4] = 1.0f;
    s.g.opacity_logits[i] = logit(opacities[i]);
    for (int a = 0; a < 3; ++a) {
      s.g.means[i * 3 + a] = float(i) + 0.1f * a;
      s.g.log_scales[i * 3 + a] = std::log(scales[i] * (a == 0 ? 1.0f : 0.5f));
      s.g.sh0[i * 3 + a] = float(i);
    }
  }
  reset_screen_stats(s.stats, 4);
  // Mean pixel gradients over 2 visible calls; with 64x64 images the NDC factor is 32.
  const float per_call[4] = {1e-5f, 1e-5f, 1e-6f, 1e-6f};  // x 32 = 3.2e-4 | 3.2e-5
  for (int i = 0; i < 4; ++i) {
    s.stats.mean2d_grad_norm[i] = 2 * per_call[i];
    s.stats.visible_count[i] = 2;
    s.stats.max_radius[i] = 5.0f;
  }
  return s;
}

// The strategy owns its statistics: copy the scene's into it, as the backward would have.
StrategyContext context(Rng& rng, AdcStrategy& adc, const render::ScreenStats& stats, int views = 1) {
  *adc.screen_stats() = stats;
  StrategyContext ctx;
  ctx.rng = &rng;
  ctx.scene_scale = 1.0f;  // clone if max(s) <= 0.01
  ctx.virtual_views = views;
  ctx.image_width = 64;
  ctx.image_height = 64;
  ctx.total_iterations = 7000;
  return ctx;
}

TEST(AdcStrategy, ClonesSplitsAndPrunes) {
  auto s = make_scene();
  GaussianAdam opt(4, GaussianLearningRates{}, 1.0f);
  AdcStrategy adc;
  Rng rng(1);
  const auto r = adc.step(600, s.g, opt, context(rng, adc, s.stats));
  EXPECT_TRUE(r.refined);
  EXPECT_EQ(r.cloned, 1u);
  EXPECT_EQ(r.split, 1u);
  EXPECT_EQ(r.pruned, 1u);
  EXPECT_FALSE(r.opacity_reset);
  // Kept: 0, 3, the clone of 0, two children of 1.
  ASSERT_EQ(s.g.size(), 5u);
  EXPECT_EQ(opt.size(), 5u);
  EXPECT_EQ(adc.screen_stats()->visible_count.size(), 5u);
  EXPECT_EQ(adc.screen_stats()->mean2d_grad_norm[0], 0.0f);
  const auto& g = s.g;
  EXPECT_EQ(g.sh0[0], 0.0f);
  EXPECT_EQ(g.sh0[3], 3.0f);
  EXPECT_EQ(g.sh0[6], 0.0f);  // clone: exact copy
  EXPECT_EQ(g.means[6], g.means[0]);
  EXPECT_EQ(g.log_scales[6], g.log_scales[0]);
  for (std::size_t c : {3u, 4u}) {  // the split children of Gaussian 1
    EXPECT_EQ(g.sh0[c * 3], 1.0f);
    EXPECT_EQ(g.opacity_logits[c], logit(0.6f));
    for (int a = 0; a < 3; ++a) {
      const float s1 = 0.05f * (a == 0 ? 1.0f : 0.5f);
      EXPECT_NEAR(std::exp(g.log_scales[c * 3 + a]), s1 / 1.6f, 1e-7f);
      EXPECT_LT(std::fabs(g.means[c * 3 + a] - (1.0f + 0.1f * a)), 6 * s1);
    }
  }
  EXPECT_NE(g.means[9], g.means[12]);
}

// --max-gaussians: never more rows than the ceiling, even before pruning; the largest
// gradients keep their place. Here 0 (clone, 3.2e-4) and 1 (split, 3.2e-4 too) compete; a
// ceiling of 5 leaves room for the clone (1 row) but not also the split (2 rows).
TEST(AdcStrategy, MaxGaussiansCutsGrowthToTheCeiling) {
  auto s = make_scene();
  s.stats.mean2d_grad_norm[0] = 4e-5f;  // the largest gradient: kept
  GaussianAdam opt(4, GaussianLearningRates{}, 1.0f);
  AdcOptions o;
  o.max_gaussians = 5;
  AdcStrategy adc(o);
  Rng rng(1);
  const auto r = adc.step(600, s.g, opt, context(rng, adc, s.stats));
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.cloned, 1u);
  EXPECT_EQ(r.split, 0u);
  EXPECT_LE(s.g.size(), 5u);
  EXPECT_EQ(opt.size(), s.g.size());
  // Without a ceiling the same step grows to 5 after pruning (6 rows before).
  auto s2 = make_scene();
  GaussianAdam opt2(4, GaussianLearningRates{}, 1.0f);
  AdcStrategy free_adc;
  const auto r2 = free_adc.step(600, s2.g, opt2, context(rng, free_adc, s2.stats));
  EXPECT_FALSE(r2.capped);
  EXPECT_EQ(r2.cloned + r2.split, 2u);
}

TEST(AdcStrategy, ThresholdIsDividedByVirtualViews) {
  auto s = make_scene();
  // 3.2e-5 NDC is below 2e-4 but above 2e-4 / 15 = 1.33e-5.
  for (int i = 0; i < 4; ++i) s.stats.mean2d_grad_norm[i] = 2e-6f;
  auto s2 = s;
  GaussianAdam opt(4, GaussianLearningRates{}, 1.0f), opt2(4, GaussianLearningRates{}, 1.0f);
  AdcStrategy adc;
  Rng rng(1);
  const auto r1 = adc.step(600, s.g, opt, context(rng, adc, s.stats, 1));
  EXPECT_EQ(r1.cloned + r1.split, 0u);
  AdcStrategy adc15;
  const auto r15 = adc15.step(600, s2.g, opt2, context(rng, adc15, s2.stats, 15));
  EXPECT_EQ(r15.cloned, 1u);  // 0
  EXPECT_EQ(r15.split, 3u);   // 1, 2, 3 (max scale 0.02 > 0.01); 2's children are then pruned
  EXPECT_EQ(r15.pruned, 2u);
}

TEST(AdcStrategy, PrunesHugeOnlyAfterTheFirstReset) {
  for (int it : {1000, 3100}) {
    auto s = make_scene();
    s.stats.max_radius[3] = 25.0f;
    for (int i = 0; i < 4; ++i) s.stats.mean2d_grad_norm[i] = 0.0f;
    GaussianAdam opt(4, GaussianLearningRates{}, 1.0f);
    AdcStrategy adc;
    Rng rng(1);
    const auto r = adc.step(it, s.g, opt, context(rng, adc, s.stats));
    EXPECT_EQ(r.pruned, it > 3000 ? 2u : 1u) << it;
  }
}

TEST(AdcStrategy, OpacityResetCapsOpacityAndClearsItsMoments) {
  auto s = make_scene();
  GaussianAdam opt(4, GaussianLearningRates{}, 1.0f);
  render::GaussianGrads grads;
  grads.resize(4);
  for (auto* v : {&grads.means, &grads.opacity_logits})
    for (auto& x : *v) x = 1.0f;
  opt.step(s.g, grads);
  AdcOptions o;
  o.refine_every = 7;  // keep the refine step out of this iteration
  AdcStrategy adc(o);
  Rng rng(1);
  const auto before = s.g;
  const auto r = adc.step(3000, s.g, opt, context(rng, adc, s.stats));
  EXPECT_TRUE(r.opacity_reset);
  EXPECT_FALSE(r.refined);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(sigmoid(s.g.opacity_logits[i]), 0.01f + 1e-7f);
    EXPECT_EQ(opt.group(GaussianParam::kOpacities).first_moment()[i], 0.0f);
    EXPECT_NE(opt.group(GaussianParam::kMeans).first_moment()[i * 3], 0.0f);
  }
  EXPECT_EQ(s.g.opacity_logits[2], before.opacity_logits[2]);  // already below 0.01
  EXPECT_FALSE(adc.step(2999, s.g, opt, context(rng, adc, s.stats)).opacity_reset);
}

TEST(AdcStrategy, RejectsMissingOrMismatchedStats) {
  auto s = make_scene();
  GaussianAdam opt(4, GaussianLearningRates{}, 1.0f);
  AdcStrategy adc;
  Rng rng(1);
  adc.reset_state(3);  // sized for other Gaussians
  StrategyContext ctx;
  ctx.rng = &rng;
  EXPECT_THROW(adc.step(600, s.g, opt, ctx), std::invalid_argument);
  s.stats.visible_count.pop_back();
  EXPECT_THROW(adc.step(600, s.g, opt, context(rng, adc, s.stats)), std::invalid_argument);
}

}  // namespace
}  // namespace prism3d::train
