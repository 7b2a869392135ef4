// EDI on synthetic pixels with a known latent intensity curve: exact and binned variants recover
// the mid-exposure intensity; colour, zero-length exposures and the sRGB round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <tuple>
#include <vector>

#include "core/common/error.hpp"
#include "core/events/binning.hpp"
#include "core/events/edi.hpp"

namespace prism3d::events {
namespace {

struct PixelSim {
  std::vector<double> t;
  std::vector<std::int8_t> p;
  double blurry = 0;      // mean of L over the exposure
  double latent_ref = 0;  // L at mid-exposure
};

// Events by thresholding log L with threshold c (ESIM: linear interpolation of log L between
// samples, the reference moves by exactly c per event). The simulation starts at t_sim so that the
// reference level is not aligned with the exposure start; only [t0, t1] defines B.
PixelSim simulate_pixel(const std::function<double(double)>& L, double t_sim, double t0, double t1, double c,
                        int steps = 20000) {
  PixelSim s;
  double ref = std::log(L(t_sim));
  double t_prev = t_sim, l_prev = ref;
  for (int k = 1; k <= steps; ++k) {
    const double t = t_sim + (t1 - t_sim) * k / steps;
    const double l = std::log(L(t));
    while (l >= ref + c) {
      ref += c;
      s.t.push_back(t_prev + (ref - l_prev) / (l - l_prev) * (t - t_prev));
      s.p.push_back(1);
    }
    while (l <= ref - c) {
      ref -= c;
      s.t.push_back(t_prev + (ref - l_prev) / (l - l_prev) * (t - t_prev));
      s.p.push_back(-1);
    }
    t_prev = t;
    l_prev = l;
  }
  const int n = 20000;  // midpoint rule for the blurry value
  double acc = 0;
  for (int k = 0; k < n; ++k) acc += L(t0 + (t1 - t0) * (k + 0.5) / n);
  s.blurry = acc / n;
  s.latent_ref = L(0.5 * (t0 + t1));
  return s;
}

// The events of one pixel inside [t0, t1] (what gather_pixel_events would hand over).
PixelSim window(const PixelSim& s, double t0, double t1) {
  PixelSim w = s;
  w.t.clear();
  w.p.clear();
  for (std::size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= t0 && s.t[i] <= t1) {
      w.t.push_back(s.t[i]);
      w.p.push_back(s.p[i]);
    }
  return w;
}

double latent_exact(const PixelSim& w, double t0, double t1, double c) {
  return w.blurry / edi_pixel_denominator_exact(w.t.data(), w.p.data(), w.t.size(), t0, t1, c);
}

double latent_binned(const PixelSim& w, double t0, double t1, double c, int bins) {
  std::vector<std::int32_t> counts(bins, 0);
  for (std::size_t i = 0; i < w.t.size(); ++i) {
    int b = static_cast<int>(std::floor((w.t[i] - t0) / ((t1 - t0) / bins)));
    counts[std::clamp(b, 0, bins - 1)] += w.p[i];
  }
  return w.blurry / edi_pixel_denominator_binned(counts.data(), bins, 1, c);
}

// A family of smooth latent curves (log-intensity swings of up to ~1.6 over the exposure).
std::vector<std::function<double(double)>> curves() {
  return {
      [](double t) { return 0.1 + 0.8 * t; },                                     // brightening ramp
      [](double t) { return 0.8 * std::exp(-2.0 * t); },                          // darkening
      [](double t) { return 0.3 * std::exp(0.8 * std::sin(6.0 * t + 0.4)); },     // oscillation
      [](double t) { return 0.2 + 0.6 / (1.0 + std::exp(-20.0 * (t - 0.45))); },  // passing edge
      [](double t) { return 0.7 - 0.6 / (1.0 + std::exp(-30.0 * (t - 0.7))); },   // edge after t_ref
  };
}

TEST(EdiPixel, StepLatentIsRecoveredExactly) {
  // L jumps by exactly exp(+-c) at the event times: the piecewise-constant model is then exact.
  const double c = 0.3, t0 = 0.0, t1 = 0.02;
  const std::vector<double> te = {0.001, 0.004, 0.0095, 0.013, 0.0131, 0.019};
  const std::vector<std::int8_t> pe = {1, 1, -1, 1, 1, -1};
  const double l0 = 0.2;
  auto L = [&](double t) {
    double l = l0;
    for (std::size_t i = 0; i < te.size(); ++i)
      if (te[i] <= t) l *= std::exp(c * pe[i]);
    return l;
  };
  double b = 0, prev = t0;
  for (std::size_t i = 0; i <= te.size(); ++i) {
    const double next = i < te.size() ? te[i] : t1;
    b += L(prev) * (next - prev);
    prev = next;
  }
  b /= (t1 - t0);
  const double d = edi_pixel_denominator_exact(te.data(), pe.data(), te.size(), t0, t1, c);
  EXPECT_NEAR(b / d, L(0.01), 1e-12);
  // Any other latent time follows from L(t_ref) * exp(c E(t)); with the wrong c it does not hold.
  const double d_wrong = edi_pixel_denominator_exact(te.data(), pe.data(), te.size(), t0, t1, 0.2);
  EXPECT_GT(std::abs(b / d_wrong - L(0.01)), 1e-3);
}

TEST(EdiPixel, NoEventsMeansNoChange) {
  EXPECT_DOUBLE_EQ(edi_pixel_denominator_exact(nullptr, nullptr, 0, 0.0, 1.0, 0.3), 1.0);
  const std::int32_t zeros[13] = {};
  EXPECT_DOUBLE_EQ(edi_pixel_denominator_binned(zeros, 13, 1, 0.3), 1.0);
  const double t[] = {0.5};
  const std::int8_t p[] = {1};
  EXPECT_DOUBLE_EQ(edi_pixel_denominator_exact(t, p, 1, 0.7, 0.7, 0.3), 1.0);  // zero-length
}

TEST(EdiPixel, SmoothCurvesRecoveredExactAndBinned) {
  const double c = 0.05, t0 = 0.0, t1 = 1.0;
  double worst_exact = 0, worst_binned = 0, worst_blurry = 0, worst_fine = 0;
  for (const auto& L : curves()) {
    const PixelSim w = window(simulate_pixel(L, -0.037, t0, t1, c), t0, t1);
    ASSERT_GT(w.t.size(), 3u);
    const double truth = w.latent_ref;
    worst_exact = std::max(worst_exact, std::abs(latent_exact(w, t0, t1, c) / truth - 1));
    worst_binned = std::max(worst_binned, std::abs(latent_binned(w, t0, t1, c, 13) / truth - 1));
    worst_fine = std::max(worst_fine, std::abs(latent_binned(w, t0, t1, c, 2001) / latent_exact(w, t0, t1, c) - 1));
    worst_blurry = std::max(worst_blurry, std::abs(w.blurry / truth - 1));
  }
  // Event quantisation bounds the log error by about c (exp(0.05) - 1 = 0.051).
  EXPECT_LT(worst_exact, 0.05);
  EXPECT_LT(worst_binned, 0.06);
  // Many bins converge to the exact integral (up to the boundary-sum vs integral difference).
  EXPECT_LT(worst_fine, 2e-3);
  EXPECT_GT(worst_blurry, 0.2);  // the blur itself is a large error
  RecordProperty("worst_rel_err_exact", std::to_string(worst_exact));
  RecordProperty("worst_rel_err_binned13", std::to_string(worst_binned));
  RecordProperty("worst_rel_err_blurry", std::to_string(worst_blurry));
}

TEST(EdiPixel, BinnedReferenceIsTheExposureCentre) {
  // One ON event in the first bin and one OFF event in the last: symmetric about the centre, so
  // D = (exp(-c) + 11 * 1 + ... ) must match a hand computation of the boundary mean.
  const int bins = 13;
  std::vector<std::int32_t> counts(bins, 0);
  counts[0] = 1;
  counts[12] = -1;
  const double c = 0.25;
  // Boundaries: E(b0)=0, E(b1..b12)=1, E(b13)=0; reference = 1 (centre inside bin 6).
  const double expected = (2 * std::exp(-c) + 12 * 1.0) / 14.0;
  EXPECT_NEAR(edi_pixel_denominator_binned(counts.data(), bins, 1, c), expected, 1e-12);
  // Event inside the centre bin: reference is half of it.
  std::fill(counts.begin(), counts.end(), 0);
  counts[6] = 2;
  const double expected_mid = (7 * std::exp(-c) + 7 * std::exp(c)) / 14.0;
  EXPECT_NEAR(edi_pixel_denominator_binned(counts.data(), bins, 1, c), expected_mid, 1e-12);
}

io::EventStream stream_from(const std::vector<std::tuple<double, int, int, int>>& ev, int w, int h) {
  auto sorted = ev;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
  io::EventStream s;
  s.width = w;
  s.height = h;
  for (const auto& [t, x, y, p] : sorted) {
    s.t.push_back(t);
    s.x.push_back(static_cast<std::uint16_t>(x));
    s.y.push_back(static_cast<std::uint16_t>(y));
    s.p.push_back(static_cast<std::int8_t>(p));
  }
  return s;
}

TEST(EdiImage, SameFactorOnAllChannelsAndClamped) {
  // 2x1 image: pixel 0 brightened by events, pixel 1 has none.
  io::Image img{2, 1, {0.2f, 0.4f, 0.1f, 0.5f, 0.6f, 0.7f}};
  const io::EventStream ev = stream_from({{0.25, 0, 0, -1}, {0.26, 0, 0, -1}, {0.9, 0, 0, 1}}, 2, 1);
  EdiOptions opt;
  opt.c = 0.3;
  opt.srgb = false;
  const auto r = deblur_image(img, ev, {"a.png", 0.0, 1.0}, opt);
  EXPECT_EQ(r.events, 3u);
  const float* p0 = r.image.pixel(0, 0);
  EXPECT_NEAR(p0[0] / p0[1], 0.5, 1e-5);
  EXPECT_NEAR(p0[2] / p0[1], 0.25, 1e-5);
  // E relative to t_ref = 0.5 (count -2 there): +2 before 0.25, +1 until 0.26, 0, +1 after 0.9.
  const double t[] = {0.25, 0.26, 0.9};
  const std::int8_t p[] = {-1, -1, 1};
  const double d_expected = edi_pixel_denominator_exact(t, p, 3, 0.0, 1.0, 0.3);
  const double hand = (0.25 * std::exp(0.6) + 0.01 * std::exp(0.3) + 0.64 * 1.0 + 0.1 * std::exp(0.3)) / 1.0;
  EXPECT_NEAR(d_expected, hand, 1e-12);
  EXPECT_NEAR(p0[1], std::min(1.0, 0.4 / hand), 1e-5);
  const float* p1 = r.image.pixel(1, 0);
  EXPECT_FLOAT_EQ(p1[0], 0.5f);
  EXPECT_FLOAT_EQ(p1[2], 0.7f);
  // A factor that would push a value above 1 is clamped.
  io::Image bright{1, 1, {0.9f, 0.9f, 0.9f}};
  const io::EventStream up = stream_from({{0.1, 0, 0, 1}, {0.2, 0, 0, 1}, {0.3, 0, 0, 1}}, 1, 1);
  opt.saturation = 0.999;
  const auto rb = deblur_image(bright, up, {"b.png", 0.0, 1.0}, opt);
  EXPECT_FLOAT_EQ(rb.image.data[0], 1.0f);
}

TEST(EdiImage, ZeroLengthExposureReturnsTheImage) {
  io::Image img{2, 2, std::vector<float>(12, 0.3f)};
  img.data[5] = 0.9f;
  const io::EventStream ev = stream_from({{0.5, 1, 1, 1}, {0.5, 0, 1, -1}}, 2, 2);
  for (bool auto_c : {false, true}) {
    EdiOptions opt;
    if (!auto_c) opt.c = 0.2;
    const auto r = deblur_image(img, ev, {"s.png", 0.5, 0.5}, opt);
    EXPECT_EQ(r.image.data, img.data);
    EXPECT_EQ(r.events, 0u);
  }
}

TEST(EdiImage, EventOutsideTheImageIsAnError) {
  io::Image img{2, 2, std::vector<float>(12, 0.3f)};
  const io::EventStream ev = stream_from({{0.5, 5, 1, 1}}, 0, 0);
  EdiOptions opt;
  opt.c = 0.2;
  try {
    deblur_image(img, ev, {"s.png", 0.0, 1.0}, opt);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("event 0"), std::string::npos) << e.what();
  }
  opt.c = -1.0;
  EXPECT_THROW(deblur_image(img, stream_from({}, 2, 2), {"s.png", 0.0, 1.0}, opt), Error);
}

TEST(EdiColour, SrgbRoundTrip) {
  for (float v = 0.f; v <= 1.f; v += 0.01f) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 2e-6);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5);
}

}  // namespace
}  // namespace prism3d::events
