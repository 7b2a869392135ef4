#include "core/train/ssim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "core/eval/image_metrics.hpp"

namespace prism3d::train {
namespace {

template <typename T>
std::vector<T> random_image(int w, int h, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<T> img(std::size_t(w) * h * 3);
  for (auto& v : img) v = T(u(gen));
  return img;
}

TEST(FastSsim, TapsAreNormalisedGaussian) {
  const auto w = ssim_gaussian_taps();
  ASSERT_EQ(w.size(), 11u);
  double sum = 0;
  for (double v : w) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  EXPECT_NEAR(w[4] / w[5], std::exp(-1.0 / (2 * 1.5 * 1.5)), 1e-15);
  EXPECT_DOUBLE_EQ(w[0], w[10]);
}

TEST(FastSsim, MatchesEvaluationSsimWithZeroPadding) {
  const int w = 23, h = 18;
  const auto x = random_image<float>(w, h, 1);
  auto y = random_image<float>(w, h, 2);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 0.3f * y[i] + 0.7f * x[i];
  const double ref = eval::ssim(w, h, x.data(), y.data(), 3, eval::SsimBorder::kZeroSame);
  std::vector<double> xd(x.begin(), x.end()), yd(y.begin(), y.end());
  FastSsim<double> sd;
  FastSsim<float> sf;
  EXPECT_NEAR(sd.compute(w, h, 3, xd.data(), yd.data()), ref, 1e-12);
  EXPECT_NEAR(sf.compute(w, h, 3, x.data(), y.data()), ref, 2e-6);
  EXPECT_NEAR(sd.compute(w, h, 3, xd.data(), xd.data()), 1.0, 1e-12);
}

// Central differences in double on small images (one shorter than the window, so both
// borders overlap) against the analytic gradient.
void check_gradient(int w, int h, unsigned seed) {
  auto x = random_image<double>(w, h, seed);
  const auto y = random_image<double>(w, h, seed + 100);
  FastSsim<double> s;
  std::vector<double> grad(x.size(), 0.0);
  const double scale = -0.2;
  s.compute(w, h, 3, x.data(), y.data(), grad.data(), scale);
  const double step = 1e-6;
  double worst = 0.0, max_grad = 0.0;
  for (double g : grad) max_grad = std::max(max_grad, std::fabs(g));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double keep = x[i];
    x[i] = keep + step;
    const double fp = s.compute(w, h, 3, x.data(), y.data());
    x[i] = keep - step;
    const double fm = s.compute(w, h, 3, x.data(), y.data());
    x[i] = keep;
    const double fd = scale * (fp - fm) / (2 * step);
    worst = std::max(worst, std::fabs(fd - grad[i]) / max_grad);
  }
  std::printf("ssim %dx%d: worst |fd - analytic| / max|grad| = %.3g\n", w, h, worst);
  EXPECT_LT(worst, 1e-7);
}

TEST(FastSsim, GradientMatchesFiniteDifferences) {
  check_gradient(13, 9, 3);
  check_gradient(6, 16, 4);
}

TEST(FastSsim, FloatGradientMatchesDouble) {
  const int w = 40, h = 31;
  const auto xd = random_image<double>(w, h, 7);
  const auto yd = random_image<double>(w, h, 8);
  std::vector<float> xf(xd.begin(), xd.end()), yf(yd.begin(), yd.end());
  std::vector<double> gd(xd.size(), 0.0);
  std::vector<float> gf(xd.size(), 1.0f);  // accumulation: the result is added
  FastSsim<double>().compute(w, h, 3, xd.data(), yd.data(), gd.data(), 1.0);
  FastSsim<float>().compute(w, h, 3, xf.data(), yf.data(), gf.data(), 1.0f);
  double max_g = 0, worst = 0;
  for (double g : gd) max_g = std::max(max_g, std::fabs(g));
  for (std::size_t i = 0; i < gd.size(); ++i) worst = std::max(worst, std::fabs((double(gf[i]) - 1.0) - gd[i]));
  EXPECT_LT(worst / max_g, 1e-3);
}

// Row bands (threads) recompute their halo and sum the map in row order: every band count gives
// the single pass's value and gradient bit for bit, at every band count and image height.
TEST(FastSsim, BandsGiveTheSinglePassBitwise) {
  for (const auto& [w, h] : {std::pair{37, 160}, std::pair{16, 70}, std::pair{9, 33}}) {
    const auto x = random_image<float>(w, h, 11);
    const auto y = random_image<float>(w, h, 12);
    FastSsim<float> one;
    one.set_threads(1);
    std::vector<float> g1(x.size(), 0.5f);
    const double v1 = one.compute(w, h, 3, x.data(), y.data(), g1.data(), -0.2f);
    for (int threads : {2, 3, 5, 8}) {
      FastSsim<float> many;
      many.set_threads(threads);
      std::vector<float> gn(x.size(), 0.5f);
      const double vn = many.compute(w, h, 3, x.data(), y.data(), gn.data(), -0.2f);
      EXPECT_EQ(v1, vn) << w << "x" << h << " threads " << threads;
      std::size_t differ = 0;
      for (std::size_t i = 0; i < g1.size(); ++i) differ += g1[i] != gn[i];
      EXPECT_EQ(differ, 0u) << w << "x" << h << " threads " << threads;
      EXPECT_EQ(many.compute(w, h, 3, x.data(), y.data()), v1) << "value only, threads " << threads;
    }
  }
}

// Timing of one band against two (threads), interleaved so both see the same machine load;
// run with --gtest_also_run_disabled_tests. Thread CPU time is not shown: the bands run on
// other threads.
TEST(FastSsim, DISABLED_TimingBands) {
  for (const auto& [w, h] : {std::pair{240, 160}, std::pair{480, 320}, std::pair{512, 384}}) {
    const auto x = random_image<float>(w, h, 1);
    const auto y = random_image<float>(w, h, 2);
    std::vector<float> g(x.size(), 0.0f);
    FastSsim<float> s1, s2;
    s1.set_threads(1);
    s2.set_threads(2);
    std::vector<double> t1, t2;
    auto time = [&](FastSsim<float>& s) {
      const auto t0 = std::chrono::steady_clock::now();
      s.compute(w, h, 3, x.data(), y.data(), g.data(), -0.2f);
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    for (int rep = 0; rep < 41; ++rep) t1.push_back(time(s1)), t2.push_back(time(s2));
    std::nth_element(t1.begin(), t1.begin() + 20, t1.end());
    std::nth_element(t2.begin(), t2.begin() + 20, t2.end());
    std::printf("FastSsim<float> %dx%d forward+backward, median of 41: 1 band %.2f ms, 2 bands %.2f ms (%.2fx)\n", w, h,
                t1[20], t2[20], t1[20] / t2[20]);
  }
  SUCCEED();
}

}  // namespace
}  // namespace prism3d::train
