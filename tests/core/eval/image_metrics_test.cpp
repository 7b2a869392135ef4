#include "core/eval/image_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace prism3d::eval {
namespace {

std::vector<float> random_image(int w, int h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> img(std::size_t(w) * h * 3);
  for (auto& v : img) v = u(gen);
  return img;
}

// Direct 121-tap definition, independent of the separable implementation.
double naive_ssim(int w, int h, const std::vector<float>& a, const std::vector<float>& b, bool valid) {
  double g[11], sum = 0;
  for (int k = 0; k < 11; ++k) sum += g[k] = std::exp(-(k - 5.0) * (k - 5.0) / (2 * 1.5 * 1.5));
  for (double& v : g) v /= sum;
  double total = 0;
  int count = 0;
  for (int ch = 0; ch < 3; ++ch)
    for (int r = valid ? 5 : 0; r < (valid ? h - 5 : h); ++r)
      for (int c = valid ? 5 : 0; c < (valid ? w - 5 : w); ++c) {
        double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
        for (int i = 0; i < 11; ++i)
          for (int j = 0; j < 11; ++j) {
            const int rr = r + i - 5, cc = c + j - 5;
            if (rr < 0 || rr >= h || cc < 0 || cc >= w) continue;
            const double wt = g[i] * g[j];
            const double x = a[(std::size_t(rr) * w + cc) * 3 + ch];
            const double y = b[(std::size_t(rr) * w + cc) * 3 + ch];
            mx += wt * x, my += wt * y, xx += wt * x * x, yy += wt * y * y, xy += wt * x * y;
          }
        const double c1 = 1e-4, c2 = 9e-4;
        total += (2 * mx * my + c1) * (2 * (xy - mx * my) + c2) /
                 ((mx * mx + my * my + c1) * (xx - mx * mx + yy - my * my + c2));
        ++count;
      }
  return total / count;
}

TEST(ImageMetrics, PsnrOfKnownMse) {
  const int w = 4, h = 3;
  std::vector<float> a(w * h * 3, 0.5f), b(w * h * 3, 0.6f);
  EXPECT_NEAR(mse_clamped(w, h, a.data(), b.data()), 0.01, 1e-8);
  EXPECT_NEAR(psnr(w, h, a.data(), b.data()), 20.0, 1e-5);
  EXPECT_TRUE(std::isinf(psnr(w, h, a.data(), a.data())));
}

TEST(ImageMetrics, PsnrClampsToUnitRange) {
  const int w = 2, h = 2;
  std::vector<float> a(w * h * 3, 1.7f), b(w * h * 3, 1.0f), c(w * h * 3, -0.3f), d(w * h * 3, 0.1f);
  EXPECT_TRUE(std::isinf(psnr(w, h, a.data(), b.data())));  // both clamp to 1
  EXPECT_NEAR(mse_clamped(w, h, c.data(), d.data()), 0.01, 1e-8);
}

TEST(ImageMetrics, SsimIdenticalIsOne) {
  const auto a = random_image(20, 16, 1);
  EXPECT_NEAR(ssim(20, 16, a.data(), a.data()), 1.0, 1e-12);
  EXPECT_NEAR(ssim(20, 16, a.data(), a.data(), 3, SsimBorder::kValid), 1.0, 1e-12);
}

TEST(ImageMetrics, SsimOfConstantImagesValid) {
  // Inside the image the window sees constants: sigma terms vanish, SSIM = luminance term.
  const int w = 15, h = 13;
  const double va = 0.3, vb = 0.7;
  std::vector<float> a(w * h * 3, float(va)), b(w * h * 3, float(vb));
  const double ea = float(va), eb = float(vb);
  const double expect = (2 * ea * eb + 1e-4) / (ea * ea + eb * eb + 1e-4);
  EXPECT_NEAR(ssim(w, h, a.data(), b.data(), 3, SsimBorder::kValid), expect, 1e-9);
}

TEST(ImageMetrics, SsimMatchesDirectWindowSum) {
  const int w = 17, h = 14;
  const auto a = random_image(w, h, 2);
  auto b = random_image(w, h, 3);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = 0.5f * b[i] + 0.5f * a[i];
  EXPECT_NEAR(ssim(w, h, a.data(), b.data(), 3, SsimBorder::kZeroSame), naive_ssim(w, h, a, b, false), 1e-12);
  EXPECT_NEAR(ssim(w, h, a.data(), b.data(), 3, SsimBorder::kValid), naive_ssim(w, h, a, b, true), 1e-12);
  EXPECT_NEAR(ssim(w, h, a.data(), b.data()), ssim(w, h, b.data(), a.data()), 1e-14);
}

TEST(ImageMetrics, SsimRejectsBadSizes) {
  std::vector<float> a(10 * 10 * 3, 0.5f);
  EXPECT_THROW(ssim(10, 10, a.data(), a.data(), 3, SsimBorder::kValid), std::invalid_argument);
  EXPECT_THROW(ssim(0, 10, a.data(), a.data()), std::invalid_argument);
  EXPECT_NO_THROW(ssim(10, 10, a.data(), a.data()));
}

}  // namespace
}  // namespace prism3d::eval
