// Sharpness / event-edge agreement energy and the 1-D golden-section search (docs/method.md#contrast-threshold).
#include "core/events/contrast_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::events {

std::vector<float> sobel_magnitude(const std::vector<float>& image, int width, int height) {
  std::vector<float> out(static_cast<std::size_t>(width) * height, 0.f);
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, width - 1);
    y = std::clamp(y, 0, height - 1);
    return image[static_cast<std::size_t>(y) * width + x];
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float gx = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1)) -
                       (at(x - 1, y - 1) + 2 * at(x - 1, y) + at(x - 1, y + 1));
      const float gy = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1)) -
                       (at(x - 1, y - 1) + 2 * at(x, y - 1) + at(x + 1, y - 1));
      out[static_cast<std::size_t>(y) * width + x] = 0.125f * std::sqrt(gx * gx + gy * gy);
    }
  return out;
}

std::vector<float> gaussian_blur(const std::vector<float>& image, int width, int height, double sigma) {
  if (!(sigma > 0)) return image;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<float> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += k[i + r] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& v : k) v = static_cast<float>(v / sum);
  std::vector<float> tmp(image.size()), out(image.size());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -r; i <= r; ++i)
        acc += k[i + r] * image[static_cast<std::size_t>(y) * width + std::clamp(x + i, 0, width - 1)];
      tmp[static_cast<std::size_t>(y) * width + x] = static_cast<float>(acc);
    }
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double acc = 0;
      for (int i = -r; i <= r; ++i)
        acc += k[i + r] * tmp[static_cast<std::size_t>(std::clamp(y + i, 0, height - 1)) * width + x];
      out[static_cast<std::size_t>(y) * width + x] = static_cast<float>(acc);
    }
  return out;
}

std::vector<std::uint8_t> edge_map(const std::vector<float>& magnitude, const std::vector<std::uint8_t>& mask) {
  const std::size_t n = magnitude.size();
  std::vector<std::uint8_t> edges(n, 0);
  auto valid = [&](std::size_t i) { return mask.empty() || mask[i] != 0; };
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (valid(i)) {
      lo = std::min(lo, magnitude[i]);
      hi = std::max(hi, magnitude[i]);
      ++count;
    }
  if (count == 0 || !(hi > lo)) return edges;  // flat: no edges at all
  const double scale = 1.0 / (static_cast<double>(hi) - lo);
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (valid(i)) mean += (magnitude[i] - lo) * scale;
  mean /= static_cast<double>(count);
  const double threshold = mean + (1.0 - mean) / 3.0;
  for (std::size_t i = 0; i < n; ++i)
    if (valid(i) && (magnitude[i] - lo) * scale > threshold) edges[i] = 1;
  return edges;
}

std::vector<float> event_image(const PixelEvents& events, double t_ref, double decay_s, bool unsigned_events) {
  if (!(decay_s > 0)) throw Error("event_image: decay must be > 0, got " + std::to_string(decay_s));
  const std::size_t n_pix = static_cast<std::size_t>(events.width) * events.height;
  std::vector<float> out(n_pix, 0.f);
  for (std::size_t pix = 0; pix < n_pix; ++pix) {
    double acc = 0;
    for (std::uint32_t k = events.offsets[pix]; k < events.offsets[pix + 1]; ++k)
      acc += (unsigned_events ? 1 : events.p[k]) * std::exp(-std::abs(events.t[k] - t_ref) / decay_s);
    out[pix] = static_cast<float>(acc);
  }
  return out;
}

std::vector<float> far_event_weights(const PixelEvents& events, double t_ref, double near_s, int min_events) {
  const std::size_t n_pix = static_cast<std::size_t>(events.width) * events.height;
  std::vector<float> out(n_pix, 0.f);
  for (std::size_t pix = 0; pix < n_pix; ++pix) {
    float far = 0;
    bool near = false;
    for (std::uint32_t k = events.offsets[pix]; k < events.offsets[pix + 1] && !near; ++k) {
      if (std::abs(events.t[k] - t_ref) <= near_s)
        near = true;
      else
        far += 1;
    }
    out[pix] = near || far < min_events ? 0.f : far;
  }
  return out;
}

double normalised_cross_correlation(const std::vector<float>& a, const std::vector<float>& b,
                                    const std::vector<std::uint8_t>& mask) {
  double sa = 0, sb = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (mask.empty() || mask[i]) {
      sa += a[i];
      sb += b[i];
      ++n;
    }
  if (n == 0) return 0;
  sa /= n;
  sb /= n;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (mask.empty() || mask[i]) {
      const double x = a[i] - sa, y = b[i] - sb;
      ab += x * y;
      aa += x * x;
      bb += y * y;
    }
  if (!(aa > 0) || !(bb > 0)) return 0;
  return ab / std::sqrt(aa * bb);
}

ContrastEnergy::ContrastEnergy(int width, int height, std::vector<float> event_img, std::vector<std::uint8_t> mask,
                               double tv_weight, ContrastEnergyKind kind, double smooth_sigma)
    : width_(width), height_(height), tv_weight_(tv_weight), kind_(kind), smooth_sigma_(smooth_sigma) {
  const std::size_t n = static_cast<std::size_t>(width) * height;
  if (event_img.size() != n || (!mask.empty() && mask.size() != n))
    throw Error("ContrastEnergy: event image or mask does not match " + std::to_string(width) + "x" +
                std::to_string(height));
  mask_.assign(n, 0);
  for (int y = 1; y + 1 < height; ++y)
    for (int x = 1; x + 1 < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      mask_[i] = mask.empty() ? 1 : (mask[i] != 0);
    }
  if (kind_ == ContrastEnergyKind::kEdgeAgreement)
    event_edges_ = edge_map(sobel_magnitude(event_img, width, height), mask_);
  else if (kind_ == ContrastEnergyKind::kSparsity) {
    region_.assign(n, 0);
    for (int y = 1; y + 1 < height; ++y)
      for (int x = 1; x + 1 < width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * width + x;
        if (!mask_[i]) continue;
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy)
          for (int dx = -1; dx <= 1 && !near; ++dx) near = event_img[i + dy * width + dx] > 0;
        region_[i] = near;
      }
  } else
    event_img_ = std::move(event_img);
}

ContrastEnergyTerms ContrastEnergy::evaluate(const std::vector<float>& latent_grey) const {
  if (latent_grey.size() != mask_.size()) throw Error("ContrastEnergy: latent image size mismatch");
  ContrastEnergyTerms r;
  if (kind_ == ContrastEnergyKind::kSparsity) {
    const std::vector<float> mag = sobel_magnitude(latent_grey, width_, height_);
    double l1 = 0, l2 = 0;
    for (std::size_t i = 0; i < mag.size(); ++i)
      if (region_[i]) {
        l1 += mag[i];
        l2 += static_cast<double>(mag[i]) * mag[i];
      }
    r.tv = l1;
    r.energy = l2 > 0 ? l1 / std::sqrt(l2) : 0;
    return r;
  }
  if (kind_ == ContrastEnergyKind::kFarGradient) {
    const std::vector<float> mag =
        sobel_magnitude(gaussian_blur(latent_grey, width_, height_, smooth_sigma_), width_, height_);
    double tv = 0, count = 0, far = 0, weight = 0;
    for (std::size_t i = 0; i < mask_.size(); ++i)
      if (mask_[i]) {
        tv += mag[i];
        ++count;
        far += event_img_[i] * mag[i];
        weight += event_img_[i];
      }
    r.tv = count > 0 ? tv / count : 0;
    r.energy = weight > 0 ? far / weight : 0;
    return r;
  }
  const std::vector<float> mag = sobel_magnitude(latent_grey, width_, height_);
  if (kind_ == ContrastEnergyKind::kEventCorrelation) {
    double tv = 0, count = 0;
    for (std::size_t i = 0; i < mask_.size(); ++i)
      if (mask_[i]) {
        tv += mag[i];
        ++count;
      }
    r.tv = count > 0 ? tv / count : 0;
    r.agreement = normalised_cross_correlation(mag, event_img_, mask_);
    r.energy = -r.agreement;
    return r;
  }
  const std::vector<std::uint8_t> edges = edge_map(mag, mask_);
  double tv = 0, both = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < mask_.size(); ++i)
    if (mask_[i]) {
      tv += mag[i];
      both += edges[i] & event_edges_[i];
      ++count;
    }
  if (count == 0) return r;
  r.tv = tv / count;
  r.agreement = both / count;
  r.energy = tv_weight_ * r.tv - r.agreement;
  return r;
}

SearchResult golden_section_minimise(const std::function<double(double)>& f, double lo, double hi, int evaluations) {
  if (!(hi > lo) || evaluations < 2) throw Error("golden_section_minimise: need lo < hi and >= 2 evaluations");
  const double inv_phi = (std::sqrt(5.0) - 1.0) / 2.0;
  SearchResult best;
  best.value = std::numeric_limits<double>::infinity();
  auto eval = [&](double x) {
    const double v = f(x);
    ++best.evaluations;
    if (v < best.value || best.evaluations == 1) {
      best.value = v;
      best.x = x;
    }
    return v;
  };
  double a = lo, b = hi;
  double x1 = b - inv_phi * (b - a), x2 = a + inv_phi * (b - a);
  double f1 = eval(x1), f2 = eval(x2);
  while (best.evaluations < evaluations) {
    if (f1 <= f2) {  // minimum in [a, x2]
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - inv_phi * (b - a);
      f1 = eval(x1);
    } else {  // minimum in [x1, b]
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + inv_phi * (b - a);
      f2 = eval(x2);
    }
  }
  return best;
}

}  // namespace prism3d::events
