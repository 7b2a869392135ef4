#include "core/events/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.hpp"
#include "core/common/hash.hpp"

namespace prism3d::events {
namespace {

std::uint64_t splitmix64(std::uint64_t x) { return prism3d::splitmix64(x); }

// A standard normal that is a pure function of its key (Box-Muller on two hashed uniforms).
double hashed_normal(std::uint64_t key) {
  const std::uint64_t a = splitmix64(key);
  const std::uint64_t b = splitmix64(a ^ 0xD1B54A32D192ED03ull);
  const double u1 = (static_cast<double>(a >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(b >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

float srgb_to_linear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

std::vector<float> log_lum(const io::Image& im, double eps, bool decode) {
  std::vector<float> out(static_cast<size_t>(im.width) * im.height);
  for (size_t i = 0; i < out.size(); ++i) {
    const float* p = im.data.data() + 3 * i;
    float r = p[0], g = p[1], b = p[2];
    if (decode) {
      r = srgb_to_linear(r);
      g = srgb_to_linear(g);
      b = srgb_to_linear(b);
    }
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    out[i] = static_cast<float>(std::log(eps + std::max(0.0, y)));
  }
  return out;
}

}  // namespace

std::vector<float> log_luminance(const io::Image& srgb, double log_eps) { return log_lum(srgb, log_eps, true); }
std::vector<float> log_luminance_linear(const io::Image& linear_rgb, double log_eps) {
  return log_lum(linear_rgb, log_eps, false);
}

double max_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0;
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) m = std::max(m, static_cast<double>(std::fabs(a[i] - b[i])));
  return m;
}

double quantile_abs_difference(const std::vector<float>& a, const std::vector<float>& b, double q) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0;
  std::vector<float> d(n);
  for (size_t i = 0; i < n; ++i) d[i] = std::fabs(a[i] - b[i]);
  const size_t k = std::min(n - 1, static_cast<size_t>(std::clamp(q, 0.0, 1.0) * (n - 1) + 0.5));
  std::nth_element(d.begin(), d.begin() + k, d.end());
  return d[k];
}

EventSimulator::EventSimulator(int width, int height, const EsimConfig& config, std::uint64_t seed)
    : width_(width), height_(height), config_(config), seed_(seed) {
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535)
    throw Error("event simulator: sensor size must be in 1..65535, got " + std::to_string(width) + "x" +
                std::to_string(height));
  if (config.c_pos <= 0 || config.c_neg <= 0) throw Error("event simulator: contrast thresholds must be positive");
  if (config.shot_noise_hz < 0 || config.leak_hz < 0 || config.hot_pixel_hz < 0 || config.refractory_s < 0 ||
      config.sigma_mismatch < 0 || config.sigma_noise < 0 || config.hot_pixel_fraction < 0 ||
      config.hot_pixel_fraction > 1)
    throw Error(
        "event simulator: noise rates, sigmas and the refractory period must be >= 0, the hot-pixel "
        "fraction in [0, 1]");
  const size_t n = static_cast<size_t>(width) * height;
  c_pos_.resize(n);
  c_neg_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t k = splitmix64(seed_ ^ 0x5EED5EED5EEDull) + 2 * i;
    c_pos_[i] = std::max(config.min_threshold, config.c_pos + config.sigma_mismatch * hashed_normal(k));
    c_neg_[i] = std::max(config.min_threshold, config.c_neg + config.sigma_mismatch * hashed_normal(k + 1));
  }
  next_pos_.resize(n);
  next_neg_.resize(n);
  draws_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    next_pos_[i] = draw_threshold(i, true);
    next_neg_[i] = draw_threshold(i, false);
  }
  last_event_t_.assign(n, -std::numeric_limits<double>::infinity());
  ref_.assign(n, 0.0);
  noise_draws_.assign(n, 0);
  leak_hz_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t k = splitmix64(seed_ ^ 0x1EA41EA41EA4ull) + 2 * i;
    const bool hot = config.hot_pixel_fraction > 0 &&
                     static_cast<double>(splitmix64(k) >> 11) * (1.0 / 9007199254740992.0) < config.hot_pixel_fraction;
    const double rate = hot ? config.hot_pixel_hz : config.leak_hz;
    // v2e's noise_rate_cov_decades = 0.1: a log-normal spread of the per-pixel rates.
    leak_hz_[i] = rate > 0 ? rate * std::exp(std::log(10.0) * 0.1 * hashed_normal(k + 1)) : 0.0;
  }
}

double EventSimulator::noise_uniform(std::size_t pixel) {
  const std::uint64_t key =
      splitmix64(seed_ ^ 0xBAC6BAC6BAC6ull) ^ (static_cast<std::uint64_t>(pixel) << 32) ^ noise_draws_[pixel]++;
  return static_cast<double>(splitmix64(key) >> 11) * (1.0 / 9007199254740992.0);
}

double EventSimulator::draw_threshold(std::size_t pixel, bool positive) {
  const double base = positive ? c_pos_[pixel] : c_neg_[pixel];
  if (config_.sigma_noise <= 0) return base;
  const std::uint64_t key =
      splitmix64(seed_ ^ 0xA5A5A5A5A5A5A5A5ull) ^ (static_cast<std::uint64_t>(pixel) << 32) ^ draws_[pixel]++;
  return std::max(config_.min_threshold, base + config_.sigma_noise * hashed_normal(key));
}

void EventSimulator::reset(const std::vector<float>& log_frame, double t) {
  if (log_frame.size() != ref_.size())
    throw Error("event simulator: frame has " + std::to_string(log_frame.size()) + " pixels, expected " +
                std::to_string(ref_.size()));
  if (started_ && t < last_time_)
    throw Error("event simulator: frame time " + std::to_string(t) + " is before the previous one");
  last_frame_ = log_frame;
  for (size_t i = 0; i < ref_.size(); ++i) {
    ref_[i] = log_frame[i];
    // Any level with no crossing pending: within (L - next ON threshold, L + next OFF threshold).
    if (config_.random_reset_phase) ref_[i] += -next_pos_[i] + noise_uniform(i) * (next_pos_[i] + next_neg_[i]);
  }
  last_time_ = t;
  started_ = true;
}

void EventSimulator::add_frame(const std::vector<float>& log_frame, double t) {
  if (!started_) {
    reset(log_frame, t);
    return;
  }
  if (log_frame.size() != ref_.size())
    throw Error("event simulator: frame has " + std::to_string(log_frame.size()) + " pixels, expected " +
                std::to_string(ref_.size()));
  if (t < last_time_) throw Error("event simulator: frame time " + std::to_string(t) + " is before the previous one");
  const double t0 = last_time_, dt = t - t0;
  struct Ev {
    double t;
    std::uint32_t pixel;
    std::int8_t p;
  };
  std::vector<Ev> batch;
  struct Noise {
    double t;
    std::int8_t p;
  };
  std::vector<Noise> noise;
  constexpr double kNever = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ref_.size(); ++i) {
    const double l0 = last_frame_[i], l1 = log_frame[i];
    // The leak lowers the reference linearly in time; in the frame of the reference that is a rise
    // of a(t) = L(t) + drift (t - t0) / dt, and the reference is moved back by the drift at the end.
    const double drift = leak_hz_[i] * c_pos_[i] * dt;
    const double a0 = l0, a1 = l1 + drift;
    noise.clear();
    if (config_.shot_noise_hz > 0 && dt > 0) {
      // Poisson count by inversion, times uniform in the interval, polarity a fair coin.
      const double y = std::clamp(std::exp(0.5 * (l0 + l1)) - config_.log_eps, 0.0, 1.0);
      const double lambda = config_.shot_noise_hz * (1.0 - 0.75 * y) * dt;
      const double u = noise_uniform(i);
      double p = std::exp(-lambda), cdf = p;
      int k = 0;
      while (u > cdf && k < 1000) {
        ++k;
        p *= lambda / k;
        cdf += p;
      }
      for (int j = 0; j < k; ++j) {
        const double tn = t0 + noise_uniform(i) * dt;
        noise.push_back({tn, static_cast<std::int8_t>(noise_uniform(i) < 0.5 ? 1 : -1)});
      }
      std::sort(noise.begin(), noise.end(), [](const Noise& x, const Noise& y) { return x.t < y.t; });
    }
    if (a1 == a0 && noise.empty()) continue;
    auto emit = [&](double te, std::int8_t pol) {
      if (last_event_t_[i] == kNever || te - last_event_t_[i] >= config_.refractory_s) {
        batch.push_back({std::clamp(te, t0, t), static_cast<std::uint32_t>(i), pol});
        last_event_t_[i] = te;
      }
    };
    // The crossings of the reference level while a runs linearly from as (at ts) to ae (at te);
    // the reference moves to each crossed level even when the refractory period drops the event.
    auto crossings = [&](double ts, double as, double te, double ae) {
      auto time_of = [&](double level) { return ae != as ? ts + (level - as) / (ae - as) * (te - ts) : ts; };
      if (ae > as) {
        while (ref_[i] + next_pos_[i] <= ae) {
          ref_[i] += next_pos_[i];
          next_pos_[i] = draw_threshold(i, true);
          emit(time_of(ref_[i]), +1);
        }
      } else if (ae < as) {
        while (ref_[i] - next_neg_[i] >= ae) {
          ref_[i] -= next_neg_[i];
          next_neg_[i] = draw_threshold(i, false);
          emit(time_of(ref_[i]), -1);
        }
      }
    };
    double ts = t0, as = a0;
    for (const Noise& n : noise) {
      const double an = a0 + (a1 - a0) * (n.t - t0) / dt;
      crossings(ts, as, n.t, an);
      emit(n.t, n.p);
      ts = n.t;
      as = an;
    }
    crossings(ts, as, t, a1);
    ref_[i] -= drift;
  }
  std::stable_sort(batch.begin(), batch.end(), [](const Ev& a, const Ev& b) { return a.t < b.t; });
  t_.reserve(t_.size() + batch.size());
  for (const Ev& e : batch) {
    t_.push_back(e.t);
    x_.push_back(static_cast<std::uint16_t>(e.pixel % width_));
    y_.push_back(static_cast<std::uint16_t>(e.pixel / width_));
    p_.push_back(e.p);
  }
  last_frame_ = log_frame;
  last_time_ = t;
}

io::EventStream EventSimulator::take_events() {
  io::EventStream s;
  s.width = width_;
  s.height = height_;
  s.t.swap(t_);
  s.x.swap(x_);
  s.y.swap(y_);
  s.p.swap(p_);
  return s;
}

}  // namespace prism3d::events
