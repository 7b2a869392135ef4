// ESIM simulator: event integration reproduces the log change, refractory, ordering, determinism.
#include "core/events/simulator.hpp"

#include "core/common/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace {

using prism3d::events::EsimConfig;
using prism3d::events::EventSimulator;

// A synthetic log-intensity video: each pixel follows its own smooth non-monotone curve.
std::vector<float> frame_at(int w, int h, double t) {
  std::vector<float> f(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      f[y * w + x] = static_cast<float>(-2.0 + 1.5 * std::sin(6.0 * t + 0.7 * x + 0.3 * y) + 0.8 * t * (x - 3));
  return f;
}

TEST(EventSimulator, IntegratedEventsReproduceLogChangeWithinOneThreshold) {
  const int w = 8, h = 6;
  EsimConfig cfg;
  cfg.sigma_mismatch = 0.03;
  cfg.sigma_noise = 0.0;
  cfg.refractory_s = 0.0;
  EventSimulator sim(w, h, cfg, 7);
  const int n = 200;
  for (int k = 0; k <= n; ++k) sim.add_frame(frame_at(w, h, k / double(n)), k / double(n));
  const auto ev = sim.take_events();
  ASSERT_GT(ev.size(), 100u);
  std::map<int, double> sum;
  for (size_t i = 0; i < ev.size(); ++i) {
    const int pix = ev.y[i] * w + ev.x[i];
    sum[pix] += ev.p[i] > 0 ? sim.pixel_c_pos(ev.x[i], ev.y[i]) : -sim.pixel_c_neg(ev.x[i], ev.y[i]);
  }
  const auto f0 = frame_at(w, h, 0), f1 = frame_at(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double change = f1[y * w + x] - f0[y * w + x];
      const double c = std::max(sim.pixel_c_pos(x, y), sim.pixel_c_neg(x, y));
      EXPECT_LT(std::fabs(sum[y * w + x] - change), c) << x << "," << y;
    }
}

TEST(EventSimulator, NominalThresholdIntegrationWithNoiseStaysClose) {
  const int w = 8, h = 6;
  EsimConfig cfg;
  cfg.sigma_mismatch = 0.0;
  cfg.sigma_noise = 0.02;
  cfg.refractory_s = 0.0;
  EventSimulator sim(w, h, cfg, 11);
  for (int k = 0; k <= 100; ++k) sim.add_frame(frame_at(w, h, k / 100.0), k / 100.0);
  const auto ev = sim.take_events();
  std::map<int, std::pair<double, int>> acc;
  for (size_t i = 0; i < ev.size(); ++i) {
    auto& a = acc[ev.y[i] * w + ev.x[i]];
    a.first += ev.p[i] * cfg.c_pos;
    a.second++;
  }
  const auto f0 = frame_at(w, h, 0), f1 = frame_at(w, h, 1);
  for (int i = 0; i < w * h; ++i) {
    const double change = f1[i] - f0[i];
    const double tol = cfg.c_pos + 4 * cfg.sigma_noise * std::sqrt(acc[i].second + 1.0);
    EXPECT_LT(std::fabs(acc[i].first - change), tol) << i;
  }
}

TEST(EventSimulator, EventTimesInterpolateTheCrossing) {
  // One pixel ramps linearly from log 0 to log 1 over [0, 1]: crossings at k*C exactly.
  EsimConfig cfg;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0;
  EventSimulator sim(1, 1, cfg, 1);
  sim.add_frame({0.0f}, 0.0);
  sim.add_frame({1.1f}, 1.1);  // slope 1: an event at t = level
  sim.add_frame({0.5f}, 1.7);  // slope -1
  const auto ev = sim.take_events();
  ASSERT_EQ(ev.size(), 5u + 2u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(ev.t[k], 0.2 * (k + 1), 1e-6);
    EXPECT_EQ(ev.p[k], 1);
  }
  EXPECT_NEAR(ev.t[5], 1.4, 1e-6);  // level 0.8
  EXPECT_NEAR(ev.t[6], 1.6, 1e-6);  // level 0.6
  EXPECT_EQ(ev.p[6], -1);
}

TEST(EventSimulator, RefractoryPeriodDropsEventsButMovesTheReference) {
  EsimConfig cfg;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0.3;
  EventSimulator sim(1, 1, cfg, 1);
  sim.add_frame({0.0f}, 0.0);
  sim.add_frame({1.1f}, 1.1);  // crossings at t = 0.2, 0.4, 0.6, 0.8, 1.0
  const auto ev = sim.take_events();
  ASSERT_EQ(ev.size(), 3u);  // 0.2 kept (first), 0.4 dropped, 0.6 kept, 0.8 dropped, 1.0 kept
  EXPECT_NEAR(ev.t[0], 0.2, 1e-6);
  EXPECT_NEAR(ev.t[1], 0.6, 1e-6);
  EXPECT_NEAR(ev.t[2], 1.0, 1e-6);
  for (size_t i = 1; i < ev.size(); ++i) EXPECT_GE(ev.t[i] - ev.t[i - 1], cfg.refractory_s - 1e-9);
}

TEST(EventSimulator, OutputIsSortedAndDeterministic) {
  const int w = 16, h = 12;
  EsimConfig cfg;
  cfg.sigma_noise = 0.02;
  auto run = [&](std::uint64_t seed) {
    EventSimulator sim(w, h, cfg, seed);
    for (int k = 0; k <= 30; ++k) sim.add_frame(frame_at(w, h, k / 30.0), k / 30.0);
    return sim.take_events();
  };
  const auto a = run(3), b = run(3), c = run(4);
  ASSERT_GT(a.size(), 200u);
  for (size_t i = 1; i < a.size(); ++i) ASSERT_LE(a.t[i - 1], a.t[i]) << i;
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.t[i], b.t[i]);
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.y[i], b.y[i]);
    ASSERT_EQ(a.p[i], b.p[i]);
  }
  bool differs = a.size() != c.size();
  for (size_t i = 0; !differs && i < a.size(); ++i) differs = a.t[i] != c.t[i] || a.x[i] != c.x[i];
  EXPECT_TRUE(differs);
}

TEST(EventSimulator, ResetStartsANewSegmentWithoutEvents) {
  EsimConfig cfg;
  cfg.sigma_mismatch = 0;
  EventSimulator sim(1, 1, cfg, 1);
  sim.add_frame({0.0f}, 0.0);
  sim.reset({3.0f}, 1.0);  // a jump between bursts is not an event
  sim.add_frame({3.1f}, 2.0);
  EXPECT_EQ(sim.take_events().size(), 0u);
  EXPECT_THROW(sim.add_frame({3.0f}, 1.5), prism3d::Error);
}

TEST(EventSimulator, OnAndOffThresholdsAreSeparate) {
  EsimConfig cfg;
  cfg.c_pos = 0.25;
  cfg.c_neg = 0.5;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0;
  EventSimulator sim(1, 1, cfg, 1);
  sim.add_frame({0.0f}, 0.0);
  sim.add_frame({1.01f}, 1.0);  // up by 1: four ON events
  sim.add_frame({0.0f}, 2.0);   // down by 1 from the last level 1.0: two OFF events
  const auto ev = sim.take_events();
  int on = 0, off = 0;
  for (auto p : ev.p) (p > 0 ? on : off)++;
  EXPECT_EQ(on, 4);
  EXPECT_EQ(off, 2);
}

// A static scene: leak events only, ON, at about the leak rate; hot pixels at theirs.
TEST(EventSimulator, LeakAndHotPixelsFireOnAtTheirRates) {
  const int w = 40, h = 30;
  EsimConfig cfg;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0;
  cfg.leak_hz = 2.0;
  cfg.hot_pixel_fraction = 0.05;
  cfg.hot_pixel_hz = 50.0;
  EventSimulator sim(w, h, cfg, 5);
  const std::vector<float> still(w * h, -1.0f);
  const double T = 10.0;
  for (int k = 0; k <= 100; ++k) sim.add_frame(still, T * k / 100);
  const auto ev = sim.take_events();
  std::vector<int> count(w * h, 0);
  for (size_t i = 0; i < ev.size(); ++i) {
    EXPECT_EQ(ev.p[i], 1);
    count[ev.y[i] * w + ev.x[i]]++;
  }
  double normal = 0, hot = 0;
  int n_hot = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool is_hot = sim.pixel_leak_hz(x, y) > 10;
      (is_hot ? hot : normal) += count[y * w + x];
      n_hot += is_hot;
    }
  EXPECT_NEAR(n_hot, 0.05 * w * h, 0.02 * w * h);
  EXPECT_NEAR(normal / ((w * h - n_hot) * T), 2.0, 0.2);
  EXPECT_NEAR(hot / (n_hot * T), 50.0, 5.0);
}

// Background activity: ON and OFF at half the rate each, more of it in the dark (v2e's factor
// 1 - 0.75 Y), independent of the signal (it leaves the reference where it is).
TEST(EventSimulator, ShotNoiseHasTheRateAndBothPolarities) {
  const int w = 40, h = 30;
  EsimConfig cfg;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0;
  cfg.shot_noise_hz = 4.0;
  auto run = [&](float log_level) {
    EventSimulator sim(w, h, cfg, 9);
    const std::vector<float> still(w * h, log_level);
    for (int k = 0; k <= 200; ++k) sim.add_frame(still, 10.0 * k / 200);
    return sim.take_events();
  };
  const auto dark = run(std::log(1e-3f));
  const auto bright = run(0.0f);  // Y = 1 - eps
  int on = 0;
  for (auto p : dark.p) on += p > 0;
  const double rate_dark = dark.size() / (w * h * 10.0), rate_bright = bright.size() / (w * h * 10.0);
  EXPECT_NEAR(rate_dark, 4.0, 0.3);
  EXPECT_NEAR(rate_bright, 1.0, 0.15);
  EXPECT_NEAR(on, dark.size() / 2.0, 4 * std::sqrt(dark.size()));
  for (size_t i = 1; i < dark.size(); ++i) ASSERT_LE(dark.t[i - 1], dark.t[i]);
}

// reset() with a random phase: the reference lies uniformly within (L - C, L + C), so the
// counts of a ramp by 1.0 at C = 0.3 are floor((1 + d) / 0.3), d ~ U(-0.3, 0.3): 2, 3 or 4, mean
// 17/6, where the reference at the frame gives 3 on every pixel.
TEST(EventSimulator, RandomResetPhaseDithersTheCounts) {
  const int w = 50, h = 40;
  EsimConfig cfg;
  cfg.c_pos = cfg.c_neg = 0.3;
  cfg.sigma_mismatch = 0;
  cfg.refractory_s = 0;
  for (bool random : {false, true}) {
    cfg.random_reset_phase = random;
    EventSimulator sim(w, h, cfg, 3);
    sim.reset(std::vector<float>(w * h, 0.0f), 0.0);
    sim.add_frame(std::vector<float>(w * h, 1.0f), 1.0);
    const auto ev = sim.take_events();
    std::vector<int> count(w * h, 0);
    for (size_t i = 0; i < ev.size(); ++i) count[ev.y[i] * w + ev.x[i]]++;
    std::map<int, int> histogram;
    for (int n : count) histogram[n]++;
    const double mean = ev.size() / double(w * h);
    if (random) {
      EXPECT_NEAR(mean, 17.0 / 6, 0.08);
      EXPECT_EQ(histogram.size(), 3u);
      EXPECT_GT(histogram[2], 0.25 * w * h);
      EXPECT_GT(histogram[4], 0.1 * w * h);
    } else {
      EXPECT_EQ(histogram.size(), 1u);
      EXPECT_EQ(histogram[3], w * h);
    }
  }
}

TEST(EventSimulator, QuantileDifferenceIgnoresAFewOutliers) {
  std::vector<float> a(100, 0.0f), b(100, 0.1f);
  b[3] = 5.0f;
  EXPECT_FLOAT_EQ(prism3d::events::max_abs_difference(a, b), 5.0f);
  EXPECT_NEAR(prism3d::events::quantile_abs_difference(a, b, 0.9), 0.1, 1e-6);
  EXPECT_NEAR(prism3d::events::quantile_abs_difference(a, b, 1.0), 5.0, 1e-6);
}

TEST(EventSimulator, LogLuminanceUsesLinearRgb) {
  prism3d::io::Image im;
  im.width = 2;
  im.height = 1;
  im.data = {0.5f, 0.5f, 0.5f, 0.0f, 0.0f, 0.0f};
  const auto l = prism3d::events::log_luminance(im, 1e-3);
  const double lin = std::pow((0.5 + 0.055) / 1.055, 2.4);
  EXPECT_NEAR(l[0], std::log(1e-3 + lin), 1e-5);
  EXPECT_NEAR(l[1], std::log(1e-3), 1e-5);
}

}  // namespace
