// The warp-consistency energy (core/events/warp_consistency.hpp) on a texture that moves by whole
// pixels, with events that count its log changes exactly in units of C: zero at C, positive at
// other thresholds, the same whatever the scale of C, and no event means no energy.
#include "core/events/warp_consistency.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace prism3d::events {
namespace {

// Blocks of log intensity on multiples of c inside a flat frame (so every change is a whole number of events),
// shifted by -s at t_start and +s at t_end (in x). Events: |k| events of the change's sign,
// before t_ref (t = 0.25) for the start and after it (t = 0.75) for the end.
struct Scene {
  std::vector<float> latent;  // at t_ref, linear
  PixelEvents events;
};
Scene make_scene(double c, int s, int w = 48, int h = 32) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> level(-6, 0);
  std::vector<int> blocks(64 * 64);
  for (int& b : blocks) b = level(rng);
  // A flat frame of 6 px: what the replicated border sees beyond the image is what is there.
  auto lv = [&](int x, int y) {
    if (x < 6 || x >= w - 6 || y < 6 || y >= h - 6) return 0;
    return blocks[(y / 4) * 64 + (x / 5)];
  };
  Scene sc;
  sc.latent.resize(static_cast<std::size_t>(w) * h);
  sc.events.width = w;
  sc.events.height = h;
  sc.events.t_start = 0;
  sc.events.t_end = 1;
  sc.events.offsets.push_back(0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      sc.latent[static_cast<std::size_t>(y) * w + x] = static_cast<float>(std::exp(c * lv(x, y)) - 1e-3);
      // The start latent at x is the t_ref latent at x - s; events before t_ref lead from it to x's own.
      const int before = lv(x, y) - lv(x - s, y), after = lv(x + s, y) - lv(x, y);
      for (int k = 0; k < std::abs(before); ++k) {
        sc.events.t.push_back(0.25);
        sc.events.p.push_back(before > 0 ? 1 : -1);
      }
      for (int k = 0; k < std::abs(after); ++k) {
        sc.events.t.push_back(0.75);
        sc.events.p.push_back(after > 0 ? 1 : -1);
      }
      sc.events.offsets.push_back(static_cast<std::uint32_t>(sc.events.t.size()));
    }
  return sc;
}

TEST(WarpConsistency, ZeroAtTheTrueThresholdAndPositiveElsewhere) {
  for (double c : {0.1, 0.45}) {
    const Scene sc = make_scene(c, 3);
    WarpConsistencyOptions o;
    o.smooth_px = 0;
    o.max_shift = 5;
    const WarpConsistency wc(sc.events, 0.5, {}, o);
    const double at_c = wc.evaluate(sc.latent, c);
    EXPECT_LT(at_c, 1e-6) << c;
    EXPECT_GT(wc.evaluate(sc.latent, 0.7 * c), 0.01) << c;
    EXPECT_GT(wc.evaluate(sc.latent, 1.4 * c), 0.01) << c;
    // Smoothing both sides alike keeps the exact match exact (up to the replicated border).
    o.smooth_px = 2;
    const WarpConsistency smooth(sc.events, 0.5, {}, o);
    EXPECT_LT(smooth.evaluate(sc.latent, c), smooth.evaluate(sc.latent, 0.7 * c)) << c;
    EXPECT_LT(smooth.evaluate(sc.latent, c), smooth.evaluate(sc.latent, 1.4 * c)) << c;
  }
}

TEST(WarpConsistency, NoEventsNoEnergy) {
  Scene sc = make_scene(0.2, 0);
  EXPECT_EQ(sc.events.count(), 0u);
  const WarpConsistency wc(sc.events, 0.5, {});
  EXPECT_EQ(wc.evaluate(sc.latent, 0.2), 0.0);
}

}  // namespace
}  // namespace prism3d::events
