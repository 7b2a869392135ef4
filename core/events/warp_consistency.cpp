// Warp-consistency energy of the contrast-threshold search (see warp_consistency.hpp).
#include "core/events/warp_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::events {

WarpConsistency::WarpConsistency(const PixelEvents& events, double t_ref, std::vector<std::uint8_t> mask,
                                 const WarpConsistencyOptions& options)
    : width_(events.width), height_(events.height), options_(options), mask_(std::move(mask)) {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  if (!mask_.empty() && mask_.size() != n) throw Error("WarpConsistency: mask does not match the events' sensor");
  if (mask_.empty()) mask_.assign(n, 1);
  if (options_.tile < 2) throw Error("WarpConsistency: tile must be >= 2");
  radius_ = std::max(1, std::min(options_.max_shift,
                                 static_cast<int>(std::ceil(options_.shift_fraction * std::max(width_, height_)))));
  e_start_.assign(n, 0.f);
  e_end_.assign(n, 0.f);
  for (std::size_t pix = 0; pix < n; ++pix)
    for (std::uint32_t k = events.offsets[pix]; k < events.offsets[pix + 1]; ++k) {
      if (events.t[k] <= t_ref)
        e_start_[pix] -= events.p[k];  // E(t_start) - E(t_ref): the events before t_ref, undone
      else
        e_end_[pix] += events.p[k];
    }
}

double WarpConsistency::evaluate(const std::vector<float>& latent, double c) const {
  const int w = width_, h = height_, r = radius_, tile = options_.tile;
  if (latent.size() != mask_.size()) throw Error("WarpConsistency: latent image size mismatch");
  std::vector<float> l(latent.size());
  for (std::size_t i = 0; i < l.size(); ++i) l[i] = std::log(static_cast<float>(options_.log_offset) + latent[i]);
  auto ref = [&](int x, int y) {
    return l[static_cast<std::size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
  };
  // Bilinear sample of the reference latent (replicated border).
  auto ref_at = [&](double x, double y) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    return (1 - fy) * ((1 - fx) * ref(x0, y0) + fx * ref(x0 + 1, y0)) +
           fy * ((1 - fx) * ref(x0, y0 + 1) + fx * ref(x0 + 1, y0 + 1));
  };
  double residual = 0, predicted = 0;
  for (const std::vector<float>* e : {&e_start_, &e_end_})
    for (int ty = 0; ty < h; ty += tile)
      for (int tx = 0; tx < w; tx += tile) {
        const int x1 = std::min(w, tx + tile), y1 = std::min(h, ty + tile);
        double norm = 0;
        for (int y = ty; y < y1; ++y)
          for (int x = tx; x < x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            if (mask_[i]) norm += c * c * (*e)[i] * (*e)[i];
          }
        if (!(norm > 0)) continue;
        auto cost = [&](double ux, double uy) {
          double s = 0;
          for (int y = ty; y < y1; ++y)
            for (int x = tx; x < x1; ++x) {
              const std::size_t i = static_cast<std::size_t>(y) * w + x;
              if (!mask_[i]) continue;
              const double d = l[i] + c * (*e)[i] - ref_at(x + ux, y + uy);
              s += d * d;
            }
          return s;
        };
        auto cost_int = [&](int ux, int uy) {
          double s = 0;
          for (int y = ty; y < y1; ++y)
            for (int x = tx; x < x1; ++x) {
              const std::size_t i = static_cast<std::size_t>(y) * w + x;
              if (!mask_[i]) continue;
              const double d = l[i] + c * (*e)[i] - ref(x + ux, y + uy);
              s += d * d;
            }
          return s;
        };
        double best = std::numeric_limits<double>::infinity();
        int bx = 0, by = 0;
        for (int uy = -r; uy <= r; ++uy)
          for (int ux = -r; ux <= r; ++ux) {
            const double s = cost_int(ux, uy);
            if (s < best) best = s, bx = ux, by = uy;
          }
        // Sub-pixel refinement: a parabola through the neighbours in x and in y.
        auto vertex = [](double m, double z, double p) {
          const double den = m - 2 * z + p;
          return den > 0 ? std::clamp(0.5 * (m - p) / den, -0.5, 0.5) : 0.0;
        };
        const double dx = vertex(cost_int(bx - 1, by), best, cost_int(bx + 1, by));
        const double dy = vertex(cost_int(bx, by - 1), best, cost_int(bx, by + 1));
        if (dx != 0 || dy != 0) best = std::min(best, cost(bx + dx, by + dy));
        residual += best;
        predicted += norm;
      }
  return predicted > 0 ? residual / predicted : 0;
}

}  // namespace prism3d::events
