// The contrast search against the project's own ESIM simulator (threshold mismatch and noise,
// refractory period, log(eps + Y)) on small moving textures whose blurry image is the mean of
// discrete sub-frames, as `prism3d synth` makes them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/events/edi.hpp"
#include "core/events/simulator.hpp"

namespace prism3d::events {
namespace {

struct EsimScene {
  io::Image blurry, sharp;  // linear grey in RGB
  io::EventStream events;
  io::Exposure exposure{"img.png", 0.0, 0.1};
};

// Blocks of random linear intensity (box-filtered edges) sliding by (vx, vy) pixels over the
// exposure; 11 sub-frames averaged into the blurry image, the central one is the sharp image.
EsimScene make_esim_scene(double c, std::uint64_t seed, double vx, double vy, bool random_phase = false) {
  const int w = 64, h = 48, cell = 7, frames = 11, sim_steps = 8;  // 8 simulator steps per sub-frame
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  std::uniform_real_distribution<float> uv(0.05f, 0.9f);
  std::vector<float> grid(40 * 40);
  for (auto& g : grid) g = uv(rng);
  auto block = [&](double u, double v) {
    const int i = std::clamp(static_cast<int>(std::floor(u / cell + 2.0)), 0, 39);
    const int j = std::clamp(static_cast<int>(std::floor(v / cell + 2.0)), 0, 39);
    return grid[j * 40 + i];
  };
  auto frame = [&](double u) {  // u in [0, 1] over the exposure
    io::Image im{w, h, std::vector<float>(static_cast<size_t>(w) * h * 3)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double acc = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) acc += block(x + (a + 0.5) / 3 + vx * u, y + (b + 0.5) / 3 + vy * u);
        for (int ch = 0; ch < 3; ++ch) im.pixel(x, y)[ch] = static_cast<float>(acc / 9);
      }
    return im;
  };
  EsimScene s;
  EsimConfig cfg;
  cfg.c_pos = cfg.c_neg = c;
  cfg.sigma_mismatch = 0.03;
  cfg.sigma_noise = 0.02;
  cfg.random_reset_phase = random_phase;
  EventSimulator sim(w, h, cfg, seed);
  const double T = s.exposure.t_end - s.exposure.t_start;
  s.blurry = {w, h, std::vector<float>(static_cast<size_t>(w) * h * 3, 0.f)};
  for (int f = 0; f < frames; ++f) {
    const io::Image im = frame(static_cast<double>(f) / (frames - 1));
    for (size_t i = 0; i < im.data.size(); ++i) s.blurry.data[i] += im.data[i] / frames;
    if (f == frames / 2) s.sharp = im;
  }
  sim.reset(log_luminance_linear(frame(0), cfg.log_eps), s.exposure.t_start);
  for (int k = 1; k <= (frames - 1) * sim_steps; ++k) {
    const double u = static_cast<double>(k) / ((frames - 1) * sim_steps);
    sim.add_frame(log_luminance_linear(frame(u), cfg.log_eps), s.exposure.t_start + T * u);
  }
  s.events = sim.take_events();
  return s;
}

double psnr(const io::Image& a, const io::Image& b) {
  double se = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    const double d = std::clamp(a.data[i], 0.f, 1.f) - std::clamp(b.data[i], 0.f, 1.f);
    se += d * d;
  }
  return 10 * std::log10(a.data.size() / se);
}

TEST(ContrastSearch, FindsTheEsimThresholdOnSmallScenes) {
  const double c_true = 0.2;
  std::vector<double> estimates;
  const double motion[3][2] = {{9, 3}, {-4, 8}, {7, -6}};
  for (int i = 0; i < 3; ++i) {
    const EsimScene s = make_esim_scene(c_true, 7 + i, motion[i][0], motion[i][1]);
    EdiOptions opt;
    opt.srgb = false;
    const auto r = deblur_image(s.blurry, s.events, s.exposure, opt);
    const double p_blur = psnr(s.blurry, s.sharp), p_edi = psnr(r.image, s.sharp);
    std::printf("scene %d: c = %.3f (true %.2f), %zu events, PSNR blurry %.2f -> EDI %.2f dB\n", i, r.c, c_true,
                r.events, p_blur, p_edi);
    estimates.push_back(r.c);
    EXPECT_NEAR(r.c, c_true, 0.08);
    EXPECT_GT(p_edi, p_blur + 2.0);
  }
  std::sort(estimates.begin(), estimates.end());
  EXPECT_NEAR(estimates[1], c_true, 0.04);  // the scene median, what `--c scene` uses
}

// Several thresholds, as sensors are set from about 0.1 to 0.5: the median over three scenes of
// each must be within 10 % of the truth (a search pinned to one value fails all but one).
TEST(ContrastSearch, RecoversSeveralThresholds) {
  const double motion[3][2] = {{9, 3}, {-4, 8}, {7, -6}};
  for (double c_true : {0.1, 0.2, 0.3, 0.5}) {
    std::vector<double> estimates;
    for (int i = 0; i < 3; ++i) {
      const EsimScene s = make_esim_scene(c_true, 40 + i, motion[i][0], motion[i][1], true);
      EdiOptions opt;
      opt.srgb = false;
      opt.c_min = 0.03;
      opt.c_max = 1.5;
      estimates.push_back(deblur_image(s.blurry, s.events, s.exposure, opt).c);
    }
    std::sort(estimates.begin(), estimates.end());
    std::printf("true %.2f: estimates %.3f %.3f %.3f\n", c_true, estimates[0], estimates[1], estimates[2]);
    EXPECT_NEAR(estimates[1], c_true, 0.1 * c_true);
  }
}

// A far-gradient minimum at the bottom of the search range is no estimate (strong motion leaves
// almost no pixel without events near mid-exposure; strong-shake room at level 11: c = 0.10 on 18
// of 20 images for a true 0.2): the estimate then comes from the event-correlation energy. On
// this scene the far-gradient minimum is near 0.11: a range starting above it puts the minimum
// at the bottom.
TEST(ContrastSearch, FarMinimumAtTheRangeBottomFallsBackToCorrelation) {
  const EsimScene s = make_esim_scene(0.2, 28, 25, 5);
  EdiOptions opt;
  opt.srgb = false;
  opt.energy = ContrastEnergyKind::kFarGradient;
  opt.c_min = 0.05;
  opt.c_max = 0.5;
  const auto interior = deblur_image(s.blurry, s.events, s.exposure, opt);
  EXPECT_EQ(interior.energy_kind, ContrastEnergyKind::kFarGradient);
  EXPECT_GT(interior.c, opt.c_min + 0.02);

  opt.c_min = 0.15;
  const auto fallback = deblur_image(s.blurry, s.events, s.exposure, opt);
  EXPECT_EQ(fallback.energy_kind, ContrastEnergyKind::kEventCorrelation);
  EdiOptions ncc = opt;
  ncc.energy = ContrastEnergyKind::kEventCorrelation;
  const auto direct = deblur_image(s.blurry, s.events, s.exposure, ncc);
  EXPECT_EQ(fallback.c, direct.c);
  EXPECT_EQ(fallback.image.data, direct.image.data);
}

}  // namespace
}  // namespace prism3d::events
