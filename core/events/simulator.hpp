#pragma once
// ESIM-style event simulation from a sequence of sharp frames (docs/method.md#event-simulator): per-pixel log
// intensity, linear interpolation in log space between frames, ON and OFF thresholds with per-pixel
// mismatch and per-event noise, refractory period, and v2e's noise models: background activity
// (shot noise), leak events, and hot pixels (pixels with a high leak rate). Time-sorted output.
#include <cstdint>
#include <vector>

#include "core/io/events.hpp"
#include "core/io/image.hpp"

namespace prism3d::events {

// Names follow v2e's EventEmulator (pos_thres, neg_thres, sigma_thres, refractory_period_s,
// shot_noise_rate_hz, leak_rate_hz) and rpg_esim (contrast_threshold_pos/neg/sigma); all rates are
// per pixel.
struct EsimConfig {
  double c_pos = 0.2;            // nominal ON threshold (log units; v2e pos_thres)
  double c_neg = 0.2;            // nominal OFF threshold (v2e neg_thres)
  double sigma_mismatch = 0.03;  // per-pixel fixed deviation of the thresholds (v2e sigma_thres)
  double sigma_noise = 0.0;      // per-event threshold noise (rpg_esim contrast_threshold_sigma)
  double min_threshold = 0.01;   // thresholds are clamped at this (as rpg_esim does)
  double refractory_s = 1e-4;    // an event closer than this to the pixel's last one is dropped
  double log_eps = 1e-3;         // Lg = log(eps + I)
  // Background activity (v2e shot_noise_rate_hz): ON and OFF events at this total rate, half each,
  // scaled by (1 - 0.75 Y) as v2e does (dark pixels are noisier). They leave the reference level
  // where it is (uncorrelated with the signal; v2e adds them to its memorised level).
  double shot_noise_hz = 0.0;
  // Leak (v2e leak_rate_hz): the reference level drifts down by leak_hz * c_pos per second, so a
  // static pixel fires ON events at about this rate. Per-pixel rates spread log-normally by 0.1
  // decades (v2e noise_rate_cov_decades).
  double leak_hz = 0.0;
  // Hot pixels: this fraction of the pixels leaks at hot_pixel_hz instead of leak_hz.
  double hot_pixel_fraction = 0.0;
  double hot_pixel_hz = 0.0;
  // reset(): false sets the reference level to the frame (ESIM and v2e start so); true draws it
  // uniformly within a threshold of the frame, as if the sensor had been watching all along.
  bool random_reset_phase = false;
};

// Luminance (Rec. 709 weights on linear RGB) of an sRGB-encoded image, then log(eps + Y).
std::vector<float> log_luminance(const io::Image& srgb, double log_eps);
// Same from an image already in linear RGB.
std::vector<float> log_luminance_linear(const io::Image& linear_rgb, double log_eps);
// max over pixels of |a - b|.
double max_abs_difference(const std::vector<float>& a, const std::vector<float>& b);
// The q-quantile (q in [0,1]) over pixels of |a - b| (a robust adaptive-sampling criterion:
// the few pixels on a sharp silhouette edge always jump, whatever the time step).
double quantile_abs_difference(const std::vector<float>& a, const std::vector<float>& b, double q);

class EventSimulator {
 public:
  // Thresholds of each pixel are drawn once from seed (sensor mismatch); per-event noise is a
  // hash of (seed, pixel, crossing count), so the output does not depend on thread scheduling.
  EventSimulator(int width, int height, const EsimConfig& config, std::uint64_t seed);

  // Starts a new segment: the reference level of every pixel becomes this frame (no events).
  void reset(const std::vector<float>& log_frame, double t);
  // Emits the events between the previous frame and this one (t must not decrease).
  void add_frame(const std::vector<float>& log_frame, double t);
  bool started() const { return started_; }

  // The events so far, sorted by time (ties keep generation order); clears the buffer.
  io::EventStream take_events();
  std::size_t pending() const { return t_.size(); }

  // Per-pixel nominal thresholds after mismatch (for tests and diagnostics).
  double pixel_c_pos(int x, int y) const { return c_pos_[idx(x, y)]; }
  double pixel_c_neg(int x, int y) const { return c_neg_[idx(x, y)]; }
  // Per-pixel leak rate (leak_hz, or hot_pixel_hz for a hot pixel, times the spread), in Hz.
  double pixel_leak_hz(int x, int y) const { return leak_hz_[idx(x, y)]; }

 private:
  std::size_t idx(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }
  double draw_threshold(std::size_t pixel, bool positive);
  // A uniform in [0, 1) that is a pure function of (seed, pixel, the pixel's noise counter).
  double noise_uniform(std::size_t pixel);

  int width_, height_;
  EsimConfig config_;
  std::uint64_t seed_;
  bool started_ = false;
  double last_time_ = 0;
  std::vector<float> last_frame_;
  std::vector<double> ref_;                  // current reference level per pixel
  std::vector<double> c_pos_, c_neg_;        // per-pixel thresholds (after mismatch)
  std::vector<double> next_pos_, next_neg_;  // threshold the next ON / OFF crossing will use
  std::vector<double> last_event_t_;         // -inf when the pixel has not fired yet
  std::vector<double> leak_hz_;              // per-pixel leak rate
  std::vector<std::uint32_t> draws_;         // per-pixel threshold-noise counter
  std::vector<std::uint32_t> noise_draws_;   // per-pixel background-activity counter
  // Output buffer (unsorted within the current frame interval; sorted when appended).
  std::vector<double> t_;
  std::vector<std::uint16_t> x_, y_;
  std::vector<std::int8_t> p_;
};

}  // namespace prism3d::events
