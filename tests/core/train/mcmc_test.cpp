#include "core/train/mcmc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cfloat>
#include <cmath>
#include <map>
#include <vector>

namespace prism3d::train {
namespace {

render::Gaussians make_gaussians(const std::vector<float>& opacities, unsigned seed = 1) {
  render::Gaussians g;
  g.resize(opacities.size());
  g.set_zero();
  Rng r(seed);
  for (std::size_t i = 0; i < opacities.size(); ++i) {
    g.opacity_logits[i] = logit(opacities[i]);
    for (int a = 0; a < 3; ++a) {
      g.means[i * 3 + a] = float(r.uniform(-1, 1));
      g.log_scales[i * 3 + a] = float(std::log(0.05 + 0.1 * r.uniform()));
      g.sh0[i * 3 + a] = float(r.uniform());
    }
    for (int a = 0; a < 4; ++a) g.quats[i * 4 + a] = float(r.uniform(-1, 1));
    for (int k = 0; k < 45; ++k) g.sh_rest[i * 45 + k] = float(r.uniform());
  }
  return g;
}

// Gives every Adam row non-zero moments so resets are visible.
void warm_up(GaussianAdam& opt, render::Gaussians g) {
  render::GaussianGrads grads;
  grads.resize(g.size());
  for (auto* v : {&grads.means, &grads.quats, &grads.log_scales, &grads.opacity_logits, &grads.sh0, &grads.sh_rest})
    for (auto& x : *v) x = 0.5f;
  opt.step(g, grads);
}

bool row_equal(const render::Gaussians& g, std::size_t a, std::size_t b, bool with_opacity_scale) {
  for (int k = 0; k < 3; ++k)
    if (g.means[a * 3 + k] != g.means[b * 3 + k] || g.sh0[a * 3 + k] != g.sh0[b * 3 + k]) return false;
  for (int k = 0; k < 4; ++k)
    if (g.quats[a * 4 + k] != g.quats[b * 4 + k]) return false;
  for (int k = 0; k < 45; ++k)
    if (g.sh_rest[a * 45 + k] != g.sh_rest[b * 45 + k]) return false;
  if (with_opacity_scale) {
    if (g.opacity_logits[a] != g.opacity_logits[b]) return false;
    for (int k = 0; k < 3; ++k)
      if (g.log_scales[a * 3 + k] != g.log_scales[b * 3 + k]) return false;
  }
  return true;
}

TEST(McmcRelocation, SingleCopyKeepsOpacityAndScale) {
  for (double o : {0.01, 0.3, 0.9, 0.999}) {
    const auto v = mcmc_relocation_values(o, 1, 0.005);
    EXPECT_NEAR(v.opacity, o, 1e-15);
    EXPECT_NEAR(v.scale_factor, 1.0, 1e-14);
  }
}

TEST(McmcRelocation, CopiesReproduceTheCentreOpacity) {
  for (double o : {0.02, 0.3, 0.9, 0.999})
    for (int n : {2, 3, 7, 20, 51}) {
      const auto v = mcmc_relocation_values(o, n, 0.005, /*clamp=*/false);
      EXPECT_NEAR(1.0 - std::pow(1.0 - v.opacity, n), o, 1e-12) << o << " " << n;
      EXPECT_GT(v.scale_factor, 0.0);
    }
}

// The scale rule (MCMC paper Eq. 9) makes N composited copies of a 1-D profile o' g_{s'}
// integrate to the original o g_s: int 1 - (1 - o' g')^N dx = int o g dx.
TEST(McmcRelocation, CopiesPreserveTheIntegratedProfile) {
  const double s = 0.7;
  for (double o : {0.2, 0.7, 0.95})
    for (int n : {2, 4, 9}) {
      const auto v = mcmc_relocation_values(o, n, 0.005, false);
      const double sp = v.scale_factor * s;
      double lhs = 0, rhs = 0;
      const double h = 1e-3;
      for (double x = -12.0; x <= 12.0; x += h) {
        const double g = std::exp(-0.5 * x * x / (s * s));
        const double gp = std::exp(-0.5 * x * x / (sp * sp));
        lhs += 1.0 - std::pow(1.0 - v.opacity * gp, n);
        rhs += o * g;
      }
      EXPECT_NEAR(lhs / rhs, 1.0, 1e-9) << o << " " << n;
    }
}

TEST(McmcRelocation, ClampsBeforeComputingTheScale) {
  // o' = 1 - 0.99^(1/10) ~ 0.001 is raised to min_opacity before s' is computed.
  const auto v = mcmc_relocation_values(0.01, 10, 0.005);
  EXPECT_DOUBLE_EQ(v.opacity, 0.005);
  const auto u = mcmc_relocation_values(0.01, 10, 0.005, false);
  EXPECT_LT(u.opacity, 0.005);
  EXPECT_NE(v.scale_factor, u.scale_factor);
  EXPECT_LE(mcmc_relocation_values(1.0, 1, 0.005).opacity, 1.0 - double(FLT_EPSILON));
}

TEST(McmcStrategy, RelocatesEveryDeadGaussian) {
  const std::vector<float> opa{0.9f, 0.001f, 0.5f, 0.004f, 0.7f, 0.0001f, 0.3f, 0.6f};
  auto g = make_gaussians(opa);
  const auto before = g;
  GaussianAdam opt(g.size(), GaussianLearningRates{}, 1.0f);
  warm_up(opt, g);
  McmcStrategy mcmc;
  Rng rng(5);
  EXPECT_EQ(mcmc.relocate_dead(g, opt, rng), 3u);
  ASSERT_EQ(g.size(), opa.size());
  const std::vector<std::size_t> dead{1, 3, 5}, alive{0, 2, 4, 6, 7};
  std::map<std::size_t, int> draws;
  for (std::size_t d : dead) {
    std::size_t src = SIZE_MAX;
    for (std::size_t a : alive)
      if (row_equal(g, d, a, true)) src = a;
    ASSERT_NE(src, SIZE_MAX) << "dead slot " << d << " is not a copy of a live Gaussian";
    ++draws[src];
    EXPECT_EQ(opt.group(GaussianParam::kMeans).first_moment()[d * 3], 0.0f);
  }
  for (std::size_t a : alive) {
    const auto it = draws.find(a);
    const float m = opt.group(GaussianParam::kOpacities).first_moment()[a];
    if (it == draws.end()) {
      EXPECT_TRUE(row_equal(g, a, a, true));
      EXPECT_EQ(g.opacity_logits[a], before.opacity_logits[a]);
      EXPECT_NE(m, 0.0f);  // untouched
      continue;
    }
    // The N = draws + 1 Gaussians now sharing the source reproduce its opacity at the centre.
    const double o_new = sigmoid(g.opacity_logits[a]);
    EXPECT_NEAR(1.0 - std::pow(1.0 - o_new, it->second + 1), opa[a], 1e-5);
    const auto v = mcmc_relocation_values(opa[a], it->second + 1, 0.005);
    EXPECT_NEAR(g.log_scales[a * 3 + 1] - before.log_scales[a * 3 + 1], std::log(v.scale_factor), 1e-5);
    EXPECT_EQ(m, 0.0f);
    EXPECT_EQ(opt.group(GaussianParam::kShRest).second_moment()[a * 45 + 7], 0.0f);
  }
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_GT(sigmoid(g.opacity_logits[i]), 0.005f);
}

TEST(McmcStrategy, SamplesSourcesInProportionToOpacity) {
  std::vector<float> opa(2002, 0.001f);
  opa[0] = 0.8f;
  opa[1] = 0.2f;
  auto g = make_gaussians(opa);
  GaussianAdam opt(g.size(), GaussianLearningRates{}, 1.0f);
  McmcStrategy mcmc;
  Rng rng(11);
  ASSERT_EQ(mcmc.relocate_dead(g, opt, rng), 2000u);
  int from0 = 0;
  for (std::size_t i = 2; i < g.size(); ++i) from0 += g.means[i * 3] == g.means[0];
  EXPECT_NEAR(from0 / 2000.0, 0.8, 0.03);
}

TEST(McmcStrategy, GrowsFivePercentUpToTheCap) {
  const std::vector<float> opa(100, 0.5f);
  auto g = make_gaussians(opa);
  const auto before = g;
  GaussianAdam opt(g.size(), GaussianLearningRates{}, 1.0f);
  warm_up(opt, g);
  McmcStrategy mcmc;
  Rng rng(2);
  EXPECT_EQ(mcmc.add_new(g, opt, rng), 5u);
  ASSERT_EQ(g.size(), 105u);
  ASSERT_EQ(opt.size(), 105u);
  for (std::size_t i = 100; i < 105; ++i) {
    EXPECT_EQ(opt.group(GaussianParam::kOpacities).first_moment()[i], 0.0f);
    std::size_t src = SIZE_MAX;
    for (std::size_t j = 0; j < 100; ++j)
      if (row_equal(g, i, j, true)) src = j;
    ASSERT_NE(src, SIZE_MAX);
    EXPECT_LT(sigmoid(g.opacity_logits[src]), 0.5f);
    EXPECT_EQ(opt.group(GaussianParam::kOpacities).first_moment()[src], 0.0f);
    EXPECT_LT(g.log_scales[src * 3], before.log_scales[src * 3]);
  }

  McmcOptions capped;
  capped.cap_max = 107;
  McmcStrategy small(capped);
  EXPECT_EQ(small.add_new(g, opt, rng), 2u);  // floor(1.05 * 105) = 110 > cap 107
  EXPECT_EQ(g.size(), 107u);
  EXPECT_EQ(small.add_new(g, opt, rng), 0u);
  EXPECT_EQ(g.size(), 107u);
  EXPECT_EQ(opt.size(), 107u);
}

TEST(McmcStrategy, NoiseIsFullCovarianceTimesGate) {
  // Gaussian 0 is opaque, 1 is nearly transparent; both anisotropic and rotated.
  auto g = make_gaussians({0.9f, 0.001f});
  for (int i = 0; i < 2; ++i) {
    g.log_scales[i * 3] = std::log(0.3f);
    g.log_scales[i * 3 + 1] = std::log(0.1f);
    g.log_scales[i * 3 + 2] = std::log(0.02f);
  }
  const auto before = g;
  McmcStrategy mcmc;
  Rng rng(9), replay(9);
  const float lr = 1.6e-4f;
  mcmc.inject_noise(g, lr, rng);
  for (int i = 0; i < 2; ++i) {
    const double n0 = replay.normal(), n1 = replay.normal(), n2 = replay.normal();
    const Eigen::Vector3d eps(n2, n1, n0);  // the noise's documented draw order
    const double o = sigmoid(before.opacity_logits[i]);
    const double gate = 1.0 / (1.0 + std::exp(-100.0 * ((1.0 - o) - 0.995)));
    Eigen::Quaterniond q(before.quats[i * 4], before.quats[i * 4 + 1], before.quats[i * 4 + 2],
                         before.quats[i * 4 + 3]);
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Eigen::Vector3d s(0.3f, 0.1f, 0.02f);
    const Eigen::Matrix3d cov = R * s.array().square().matrix().asDiagonal() * R.transpose();
    const Eigen::Vector3d expect = cov * eps * gate * 5e5 * double(lr);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(g.means[i * 3 + k] - before.means[i * 3 + k], expect[k], 1e-6 + 1e-5 * expect.norm());
    if (i == 0) {
      EXPECT_LT(expect.norm(), 1e-20);  // opaque: does not move
      for (int k = 0; k < 3; ++k) EXPECT_EQ(g.means[k], before.means[k]);
    } else {
      EXPECT_GT(expect.norm(), 1e-3);  // transparent: random walk
    }
  }
}

TEST(McmcStrategy, WindowAndDeterminism) {
  McmcStrategy mcmc;
  EXPECT_FALSE(mcmc.is_refine_iteration(500));
  EXPECT_TRUE(mcmc.is_refine_iteration(600));
  EXPECT_FALSE(mcmc.is_refine_iteration(650));
  EXPECT_TRUE(mcmc.is_refine_iteration(5900));
  EXPECT_FALSE(mcmc.is_refine_iteration(6000));
  EXPECT_TRUE(mcmc.is_noise_iteration(6499, 7000));
  EXPECT_FALSE(mcmc.is_noise_iteration(6500, 7000));

  std::vector<float> opa(60);
  for (std::size_t i = 0; i < opa.size(); ++i) opa[i] = i % 4 == 0 ? 0.002f : 0.05f + 0.01f * i;
  auto run = [&](std::uint64_t seed) {
    auto g = make_gaussians(opa);
    GaussianAdam opt(g.size(), GaussianLearningRates{}, 1.0f);
    Rng rng(seed);
    StrategyContext ctx;
    ctx.means_lr = 1.6e-4f;
    ctx.total_iterations = 7000;
    ctx.rng = &rng;
    const auto r = mcmc.step(600, g, opt, ctx);
    EXPECT_TRUE(r.refined && r.noise_applied && r.topology_changed());
    EXPECT_EQ(r.relocated, 15u);
    EXPECT_EQ(r.added, 3u);
    EXPECT_EQ(g.size(), 63u);
    const auto r2 = mcmc.step(601, g, opt, ctx);
    EXPECT_FALSE(r2.refined || r2.topology_changed());
    EXPECT_TRUE(r2.noise_applied);
    return g;
  };
  const auto a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a.means, b.means);
  EXPECT_EQ(a.opacity_logits, b.opacity_logits);
  EXPECT_EQ(a.log_scales, b.log_scales);
  EXPECT_NE(a.means, c.means);
}

}  // namespace
}  // namespace prism3d::train
