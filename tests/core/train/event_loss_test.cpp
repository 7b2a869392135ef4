// The PRISM3D-E event term: targets per interval and training pixel, the loss value on a
// hand-made case, and its gradient against central finite differences.
#include "core/train/event_loss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/common/error.hpp"

namespace prism3d::train {
namespace {

io::EventStream stream(int w, int h, std::vector<std::tuple<double, int, int, int>> ev) {
  io::EventStream s;
  s.width = w;
  s.height = h;
  for (auto [t, x, y, p] : ev) {
    s.t.push_back(t);
    s.x.push_back(static_cast<std::uint16_t>(x));
    s.y.push_back(static_cast<std::uint16_t>(y));
    s.p.push_back(static_cast<std::int8_t>(p));
  }
  return s;
}

TEST(EventTargets, IntervalsAndBlockMeans) {
  // 4x2 sensor, 2x1 training grid (2x2 blocks), exposure [1, 2] in 4 intervals.
  const auto s = stream(4, 2,
                        {{0.5, 0, 0, 1},    // before the exposure: ignored
                         {1.0, 0, 0, 1},    // opening edge: interval 0
                         {1.3, 1, 1, -1},   // interval 1, block 0
                         {1.3, 3, 0, 1},    // interval 1, block 1
                         {1.6, 2, 1, 1},    // interval 2, block 1
                         {2.0, 3, 1, -1},   // closing edge: last interval
                         {2.1, 0, 0, 1}});  // after: ignored
  const EventTargets t = make_event_targets(s, 1.0, 2.0, 4, 4, 2, 2, 1);
  ASSERT_EQ(t.intervals, 4);
  EXPECT_FLOAT_EQ(t.at(0, 0, 0), 0.25f);
  EXPECT_FLOAT_EQ(t.at(0, 1, 0), 0.f);
  EXPECT_FLOAT_EQ(t.at(1, 0, 0), -0.25f);
  EXPECT_FLOAT_EQ(t.at(1, 1, 0), 0.25f);
  EXPECT_FLOAT_EQ(t.at(2, 1, 0), 0.25f);
  EXPECT_FLOAT_EQ(t.at(3, 1, 0), -0.25f);
  EXPECT_FLOAT_EQ(t.at(3, 0, 0), 0.f);
  // A zero-length exposure has no targets; an event outside the sensor is an error.
  EXPECT_EQ(make_event_targets(s, 1.0, 1.0, 4, 4, 2, 2, 1).intervals, 0);
  const auto bad = stream(2, 2, {{1.5, 2, 0, 1}});
  EXPECT_THROW(make_event_targets(bad, 1.0, 2.0, 2, 2, 2, 2, 2), Error);
}

// Grey renders whose log-luminance changes by exactly c per event give zero loss; one wrong
// interval gives the expected value.
TEST(EventLoss, ZeroWhenRendersMatchTheEvents) {
  const int w = 3, h = 2, n = 4;
  const double c = 0.25, eps = 1e-3;
  EventTargets t;
  t.width = w;
  t.height = h;
  t.intervals = n - 1;
  t.counts.assign(static_cast<size_t>(n - 1) * w * h, 0.f);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> count(-1, 1);
  for (auto& v : t.counts) v = static_cast<float>(count(rng));
  auto encode = [](double lin) { return lin <= 0.0031308 ? 12.92 * lin : 1.055 * std::pow(lin, 1 / 2.4) - 0.055; };
  std::vector<std::vector<float>> imgs(n, std::vector<float>(3 * w * h));
  for (int i = 0; i < w * h; ++i) {
    double logy = std::log(eps + 0.2);
    for (int k = 0; k < n; ++k) {
      if (k > 0) logy += c * t.counts[(k - 1) * w * h + i];
      const float v = static_cast<float>(encode(std::exp(logy) - eps));
      for (int ch = 0; ch < 3; ++ch) imgs[k][3 * i + ch] = v;
    }
  }
  std::vector<const float*> ptr;
  for (auto& im : imgs) ptr.push_back(im.data());
  EventLossOptions o;
  o.c = c;
  o.weight = 2.0;
  EXPECT_NEAR(event_loss(ptr, w, h, t, o).value, 0.0, 1e-9);
  // One extra event in interval 1 at pixel 4: residual -c there, loss = w * c^2 / (P * K).
  t.counts[1 * w * h + 4] += 1;
  EXPECT_NEAR(event_loss(ptr, w, h, t, o).value, 2.0 * c * c / (w * h * (n - 1)), 1e-6);
  // Targets with no intervals (sharp frame) contribute nothing.
  EXPECT_EQ(event_loss(ptr, w, h, EventTargets{w, h, 0, {}}, o).value, 0.0);
  // Mismatched sizes are an error.
  EXPECT_THROW(event_loss(std::span<const float* const>(ptr.data(), 3), w, h, t, o), Error);
}

TEST(EventLoss, GradientMatchesFiniteDifferences) {
  const int w = 5, h = 4, n = 5;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> val(0.08f, 0.92f);
  std::uniform_int_distribution<int> count(-2, 2);
  EventTargets t;
  t.width = w;
  t.height = h;
  t.intervals = n - 1;
  for (int i = 0; i < (n - 1) * w * h; ++i) t.counts.push_back(static_cast<float>(count(rng)) * 0.5f);
  std::vector<std::vector<float>> imgs(n, std::vector<float>(3 * w * h));
  for (auto& im : imgs)
    for (auto& v : im) v = val(rng);
  EventLossOptions o;
  o.c = 0.2;
  o.weight = 1.0;
  auto value = [&]() {
    std::vector<const float*> ptr;
    for (auto& im : imgs) ptr.push_back(im.data());
    return event_loss(ptr, w, h, t, o);
  };
  const EventLossResult base = value();
  ASSERT_EQ(base.d_renders.size(), static_cast<size_t>(n));
  double worst = 0;
  for (int k = 0; k < n; ++k)
    for (size_t i = 0; i < imgs[k].size(); i += 7) {
      const float keep = imgs[k][i];
      const float step = 1e-3f;
      imgs[k][i] = keep + step;
      const double up = value().value;
      imgs[k][i] = keep - step;
      const double down = value().value;
      imgs[k][i] = keep;
      const double fd = (up - down) / (2.0 * step);
      const double an = base.d_renders[k][i];
      const double rel = std::abs(fd - an) / std::max(1e-6, std::abs(fd) + std::abs(an));
      worst = std::max(worst, rel);
      EXPECT_NEAR(an, fd, 2e-3 * std::max(1e-4, std::abs(fd))) << "render " << k << " value " << i;
    }
  std::printf("event loss: worst relative finite-difference error %.2e\n", worst);
  // Clamped values have no gradient.
  imgs[0][0] = 1.5f;
  EXPECT_EQ(value().d_renders[0][0], 0.f);
}

}  // namespace
}  // namespace prism3d::train
