#include "core/train/loss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace prism3d::train {
namespace {

// The loss in double, written from the definition, for finite differences.
double reference_loss(int w, int h, const std::vector<double>& x, const std::vector<double>& y, double lambda) {
  double l1 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) l1 += std::fabs(x[i] - y[i]);
  l1 /= double(x.size());
  FastSsim<double> s;
  return (1 - lambda) * l1 + lambda * (1 - s.compute(w, h, 3, x.data(), y.data()));
}

TEST(PhotometricLoss, ZeroForIdenticalImages) {
  const int w = 12, h = 10;
  std::vector<float> img(w * h * 3);
  for (std::size_t i = 0; i < img.size(); ++i) img[i] = float(i % 17) / 17.0f;
  PhotometricLoss loss;
  const auto r = loss.compute(w, h, img.data(), img.data());
  EXPECT_NEAR(r.value, 0.0, 1e-6);
  EXPECT_NEAR(r.l1, 0.0, 1e-12);
  EXPECT_NEAR(r.ssim, 1.0, 1e-6);
  for (float d : r.d_image) EXPECT_NEAR(d, 0.0f, 1e-6f);
}

TEST(PhotometricLoss, GradientMatchesFiniteDifferences) {
  const int w = 14, h = 11;
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> x(w * h * 3), y(w * h * 3);
  for (std::size_t i = 0; i < x.size(); ++i) {
    y[i] = u(gen);
    // Keep |x - y| >= 0.01 so the central difference never crosses the L1 kink.
    const double d = 0.01 + 0.3 * u(gen);
    x[i] = y[i] + (u(gen) < 0.5 ? -d : d);
  }
  std::vector<float> xf(x.begin(), x.end()), yf(y.begin(), y.end());
  std::vector<double> xr(xf.begin(), xf.end()), yr(yf.begin(), yf.end());
  PhotometricLoss loss(0.2f);
  const auto r = loss.compute(w, h, xf.data(), yf.data());
  EXPECT_NEAR(r.value, reference_loss(w, h, xr, yr, 0.2f), 1e-6);
  const double step = 1e-5;
  double worst = 0, max_g = 0;
  for (float g : r.d_image) max_g = std::max(max_g, std::fabs(double(g)));
  for (std::size_t i = 0; i < xr.size(); ++i) {
    const double keep = xr[i];
    xr[i] = keep + step;
    const double fp = reference_loss(w, h, xr, yr, 0.2f);
    xr[i] = keep - step;
    const double fm = reference_loss(w, h, xr, yr, 0.2f);
    xr[i] = keep;
    worst = std::max(worst, std::fabs((fp - fm) / (2 * step) - r.d_image[i]) / max_g);
  }
  std::printf("photometric loss: worst |fd - analytic| / max|grad| = %.3g\n", worst);
  EXPECT_LT(worst, 1e-4);
}

TEST(McmcRegularisers, ValueAndGradientMatchFiniteDifferences) {
  render::Gaussians g;
  g.resize(5);
  g.set_zero();
  std::mt19937 gen(9);
  std::normal_distribution<float> n(0.0f, 1.5f);
  for (auto& v : g.opacity_logits) v = n(gen);
  for (auto& v : g.log_scales) v = n(gen) - 2.0f;
  const float opa_reg = 0.01f, scale_reg = 0.02f;
  render::GaussianGrads grads;
  grads.resize(5);
  grads.set_zero();
  grads.opacity_logits[2] = 1.0f;  // gradients are accumulated, not overwritten
  const auto r = add_mcmc_regularisers(g, opa_reg, scale_reg, grads);
  double so = 0, ss = 0;
  for (float l : g.opacity_logits) so += 1 / (1 + std::exp(-double(l)));
  for (float l : g.log_scales) ss += std::exp(double(l));
  EXPECT_NEAR(r.value, opa_reg * so / 5 + scale_reg * ss / 15, 1e-8);
  grads.opacity_logits[2] -= 1.0f;

  auto value_at = [&](render::Gaussians& gg) {
    render::GaussianGrads dummy;
    dummy.resize(gg.size());
    dummy.set_zero();
    return add_mcmc_regularisers(gg, opa_reg, scale_reg, dummy).value;
  };
  auto check = [&](std::vector<float>& param, const std::vector<float>& grad) {
    for (std::size_t i = 0; i < param.size(); ++i) {
      const float keep = param[i];
      param[i] = keep + 1e-2f;
      const float up = param[i];
      const double fp = value_at(g);
      param[i] = keep - 1e-2f;
      const float down = param[i];
      const double fm = value_at(g);
      param[i] = keep;
      const double fd = (fp - fm) / (double(up) - double(down));
      EXPECT_NEAR(fd, grad[i], 1e-4 * std::fabs(fd) + 1e-9) << i;
    }
  };
  check(g.opacity_logits, grads.opacity_logits);
  check(g.log_scales, grads.log_scales);
}

}  // namespace
}  // namespace prism3d::train
