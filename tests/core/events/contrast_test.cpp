// Contrast-threshold search (docs/method.md#contrast-threshold): Sobel / edge-map building blocks,
// the golden-section search, and the estimate of c on a small moving texture whose events were made with c = 0.25.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "core/events/contrast_search.hpp"
#include "core/events/edi.hpp"

namespace prism3d::events {
namespace {

TEST(ContrastParts, SobelOfAUnitStepIsOne) {
  const int w = 8, h = 5;
  std::vector<float> img(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img[y * w + x] = x >= 4 ? 1.f : 0.f;
  const auto mag = sobel_magnitude(img, w, h);
  EXPECT_NEAR(mag[2 * w + 3], 0.5f, 1e-6);  // the step lies between columns 3 and 4
  EXPECT_NEAR(mag[2 * w + 4], 0.5f, 1e-6);
  EXPECT_NEAR(mag[2 * w + 1], 0.f, 1e-6);
  const auto edges = edge_map(mag, {});
  EXPECT_EQ(edges[2 * w + 3], 1);
  EXPECT_EQ(edges[2 * w + 1], 0);
  // Masked pixels are never edges and a flat image has none.
  std::vector<std::uint8_t> mask(w * h, 1);
  mask[2 * w + 3] = 0;
  EXPECT_EQ(edge_map(mag, mask)[2 * w + 3], 0);
  for (auto e : edge_map(std::vector<float>(w * h, 0.3f), {})) EXPECT_EQ(e, 0);
}

TEST(ContrastParts, EnergiesOnAHandComputedStep) {
  const int w = 8, h = 5;
  auto step = [&](int at) {
    std::vector<float> img(w * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) img[y * w + x] = x >= at ? 1.f : 0.f;
    return img;
  };
  // 18 interior pixels; the step at 4 makes columns 3 and 4 edges (6 pixels, |grad| 0.5 each).
  const ContrastEnergy literal(w, h, step(4), {}, 0.15, ContrastEnergyKind::kEdgeAgreement);
  const auto t = literal.evaluate(step(4));
  EXPECT_NEAR(t.tv, 3.0 / 18.0, 1e-6);
  EXPECT_NEAR(t.agreement, 6.0 / 18.0, 1e-6);
  EXPECT_NEAR(t.energy, 0.15 * 3.0 / 18.0 - 6.0 / 18.0, 1e-6);
  // Events edges elsewhere: no agreement, only the TV term remains.
  const ContrastEnergy shifted(w, h, step(6), {}, 0.15, ContrastEnergyKind::kEdgeAgreement);
  EXPECT_NEAR(shifted.evaluate(step(4)).energy, 0.15 * 3.0 / 18.0, 1e-6);
  // Correlation energy: |grad L| equal (up to scale) to the event density gives -1.
  std::vector<float> density(w * h, 0.f);
  for (int y = 0; y < h; ++y) density[y * w + 3] = density[y * w + 4] = 7.f;
  const ContrastEnergy corr(w, h, density, {}, 0.15, ContrastEnergyKind::kEventCorrelation);
  EXPECT_NEAR(corr.evaluate(step(4)).energy, -1.0, 1e-6);
  EXPECT_GT(corr.evaluate(step(6)).energy, -0.1);
}

TEST(ContrastParts, GoldenSectionFindsTheMinimum) {
  int calls = 0;
  const auto r = golden_section_minimise(
      [&](double x) {
        ++calls;
        return (x - 0.3137) * (x - 0.3137) + 1.0;
      },
      0.1, 0.5, 15);
  EXPECT_EQ(calls, 15);
  EXPECT_EQ(r.evaluations, 15);
  EXPECT_NEAR(r.x, 0.3137, 1e-3);
  EXPECT_NEAR(r.value, 1.0, 1e-6);
  // A minimum at the interval's end.
  EXPECT_NEAR(golden_section_minimise([](double x) { return x; }, 0.1, 0.5, 15).x, 0.1, 2e-3);
}

// Block texture in linear intensity, moving during the exposure; per-pixel ESIM events
// (log-linear interpolation between sub-frames, reference moved by exactly c per event).
struct SynthScene {
  int w = 64, h = 48;
  io::Image blurry, sharp;
  io::EventStream events;
  io::Exposure exposure{"img.png", 1.0, 1.04};
};

SynthScene make_scene(double c, std::uint32_t seed) {
  SynthScene s;
  const int cell = 6, gw = 20, gh = 12;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uv(0.03f, 0.95f);
  std::vector<float> grid(gw * gh);  // 20x12 cells of 6 px
  for (auto& g : grid) g = uv(rng);
  // Blocks with sharp borders, box-filtered over each pixel (4x4 samples) like a rendered texture.
  auto block = [&](double u, double v) {
    const int i = static_cast<int>(std::floor(u / cell + 1.0)), j = static_cast<int>(std::floor(v / cell + 1.0));
    return grid[std::clamp(j, 0, gh - 1) * gw + std::clamp(i, 0, gw - 1)];
  };
  auto tex = [&](double u, double v) {
    double acc = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) acc += block(u + (a + 0.5) / 4 - 0.5, v + (b + 0.5) / 4 - 0.5);
    return acc / 16;
  };
  const double t0 = s.exposure.t_start, t1 = s.exposure.t_end, T = t1 - t0;
  const double vx = 7.0 / T, vy = 2.5 / T;  // pixels per second
  auto intensity = [&](int x, int y, double t) { return tex(x + vx * (t - t0), y + vy * (t - t0)); };
  const double t_sim = t0 - 0.3 * T;  // reference levels not aligned with the exposure start
  const int steps = 260, blur_samples = 200;
  s.blurry = {s.w, s.h, std::vector<float>(s.w * s.h * 3)};
  s.sharp = s.blurry;
  std::vector<std::tuple<double, int, int, int>> ev;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) {
      double acc = 0;
      for (int k = 0; k < blur_samples; ++k) acc += intensity(x, y, t0 + T * (k + 0.5) / blur_samples);
      const float b = static_cast<float>(acc / blur_samples);
      const float l = static_cast<float>(intensity(x, y, 0.5 * (t0 + t1)));
      for (int ch = 0; ch < 3; ++ch) {
        s.blurry.pixel(x, y)[ch] = b;
        s.sharp.pixel(x, y)[ch] = l;
      }
      double ref = std::log(intensity(x, y, t_sim)), tp = t_sim, lp = ref;
      for (int k = 1; k <= steps; ++k) {
        const double t = t_sim + (t1 + 0.2 * T - t_sim) * k / steps;  // also events after the exposure
        const double lg = std::log(intensity(x, y, t));
        while (lg >= ref + c) {
          ref += c;
          ev.emplace_back(tp + (ref - lp) / (lg - lp) * (t - tp), x, y, 1);
        }
        while (lg <= ref - c) {
          ref -= c;
          ev.emplace_back(tp + (ref - lp) / (lg - lp) * (t - tp), x, y, -1);
        }
        tp = t;
        lp = lg;
      }
    }
  std::stable_sort(ev.begin(), ev.end(), [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  s.events.width = s.w;
  s.events.height = s.h;
  for (const auto& [t, x, y, p] : ev) {
    s.events.t.push_back(t);
    s.events.x.push_back(static_cast<std::uint16_t>(x));
    s.events.y.push_back(static_cast<std::uint16_t>(y));
    s.events.p.push_back(static_cast<std::int8_t>(p));
  }
  return s;
}

double psnr(const io::Image& a, const io::Image& b) {
  double se = 0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    const double d = std::clamp(a.data[i], 0.f, 1.f) - std::clamp(b.data[i], 0.f, 1.f);
    se += d * d;
  }
  return 10 * std::log10(a.data.size() / se);
}

TEST(ContrastSearch, EstimatesTheSimulatedThreshold) {
  const double c_true = 0.25;
  double sum_c = 0;
  int n_c = 0;
  for (std::uint32_t seed : {1u, 2u}) {
    const SynthScene s = make_scene(c_true, seed);
    for (EdiMethod method : {EdiMethod::kExact, EdiMethod::kBinned}) {
      EdiOptions opt;
      opt.srgb = false;
      opt.method = method;
      const auto r = deblur_image(s.blurry, s.events, s.exposure, opt);
      const double p_blur = psnr(s.blurry, s.sharp), p_edi = psnr(r.image, s.sharp);
      std::printf("seed %u %s: c = %.4f (true %.2f), energy %.4f, events %zu, PSNR blurry %.2f -> EDI %.2f dB\n", seed,
                  method == EdiMethod::kExact ? "exact " : "binned", r.c, c_true, r.energy, r.events, p_blur, p_edi);
      EXPECT_NEAR(r.c, c_true, 0.08);
      sum_c += r.c;
      ++n_c;
      EXPECT_GT(p_edi, p_blur + 3.0);
      // With the true threshold fixed, EDI also beats the blurry input by a wide margin.
      opt.c = c_true;
      const auto rt = deblur_image(s.blurry, s.events, s.exposure, opt);
      std::printf("   fixed c = %.2f: energy %.4f, PSNR %.2f dB\n", c_true, rt.energy, psnr(rt.image, s.sharp));
      EXPECT_GT(psnr(rt.image, s.sharp), p_blur + 3.0);
    }
  }
  // Per image the estimate scatters with the scene content; on average it is close.
  EXPECT_NEAR(sum_c / n_c, c_true, 0.04);
}

}  // namespace
}  // namespace prism3d::events
