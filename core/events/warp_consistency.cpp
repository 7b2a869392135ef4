// Warp-consistency energy of the contrast-threshold search (see warp_consistency.hpp).
#include "core/events/warp_consistency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"
#include "core/events/contrast_search.hpp"

namespace prism3d::events {

WarpConsistency::WarpConsistency(const PixelEvents& events, double t_ref, std::vector<std::uint8_t> mask,
                                 const WarpConsistencyOptions& options)
    : width_(events.width), height_(events.height), options_(options), mask_(std::move(mask)) {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  if (!mask_.empty() && mask_.size() != n) throw Error("WarpConsistency: mask does not match the events' sensor");
  if (mask_.empty()) mask_.assign(n, 1);
  if (options_.tile < 2) throw Error("WarpConsistency: tile must be >= 2, got " + std::to_string(options_.tile));
  radius_ = std::max(1, std::min(options_.max_shift,
                                 static_cast<int>(std::ceil(options_.shift_fraction * std::max(width_, height_)))));
  e_start_.assign(n, 0.f);
  e_end_.assign(n, 0.f);
  for (std::size_t pix = 0; pix < n; ++pix)
    for (std::uint32_t k = events.offsets[pix]; k < events.offsets[pix + 1]; ++k) {
      if (events.t[k] <= t_ref)
        e_start_[pix] -= events.p[k];  // E(t_start) relative to t_ref: the events before t_ref, undone
      else
        e_end_[pix] += events.p[k];
    }
}

double WarpConsistency::evaluate(const std::vector<float>& latent, double c) const {
  const int w = width_, h = height_, r = radius_, tile = options_.tile;
  if (latent.size() != mask_.size()) throw Error("WarpConsistency: latent image size mismatch");
  // Log latents at t_ref and at both ends, low-passed alike (the shifts are compared on the same
  // smooth images, so bilinear sub-pixel sampling adds little, and single-pixel quantisation
  // errors of the events average out).
  std::vector<float> l(latent.size()), ends[2] = {std::vector<float>(l.size()), std::vector<float>(l.size())};
  for (std::size_t i = 0; i < l.size(); ++i) {
    l[i] = std::log(static_cast<float>(options_.log_offset) + latent[i]);
    ends[0][i] = l[i] + static_cast<float>(c) * e_start_[i];
    ends[1][i] = l[i] + static_cast<float>(c) * e_end_[i];
  }
  l = gaussian_blur(l, w, h, options_.smooth_px);
  for (auto& e : ends) e = gaussian_blur(e, w, h, options_.smooth_px);
  auto ref = [&](int x, int y) {
    return l[static_cast<std::size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
  };
  auto ref_at = [&](double x, double y) {  // bilinear, replicated border
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    return (1 - fy) * ((1 - fx) * ref(x0, y0) + fx * ref(x0 + 1, y0)) +
           fy * ((1 - fx) * ref(x0, y0 + 1) + fx * ref(x0 + 1, y0 + 1));
  };
  double residual = 0, predicted = 0;
  for (int end = 0; end < 2; ++end) {
    const std::vector<float>& e = end ? e_end_ : e_start_;
    const std::vector<float>& lk = ends[end];
    for (int ty = 0; ty < h; ty += tile)
      for (int tx = 0; tx < w; tx += tile) {
        const int x1 = std::min(w, tx + tile), y1 = std::min(h, ty + tile);
        double norm = 0;
        for (int y = ty; y < y1; ++y)
          for (int x = tx; x < x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            if (mask_[i]) norm += c * c * e[i] * e[i];
          }
        if (!(norm > 0)) continue;
        // Sum of squared differences over the tile's valid pixels (every `step`-th in x and y).
        auto cost_int = [&](int ux, int uy, int step) {
          double s = 0;
          for (int y = ty; y < y1; y += step)
            for (int x = tx; x < x1; x += step) {
              const std::size_t i = static_cast<std::size_t>(y) * w + x;
              if (!mask_[i]) continue;
              const double d = lk[i] - ref(x + ux, y + uy);
              s += d * d;
            }
          return s;
        };
        // Coarse: every shift on a quarter of the pixels; then the full tile around the best.
        double coarse = std::numeric_limits<double>::infinity();
        int bx = 0, by = 0;
        for (int uy = -r; uy <= r; ++uy)
          for (int ux = -r; ux <= r; ++ux) {
            const double s = cost_int(ux, uy, 2);
            if (s < coarse) coarse = s, bx = ux, by = uy;
          }
        double best = std::numeric_limits<double>::infinity();
        int cx = bx, cy = by;
        for (int uy = by - 1; uy <= by + 1; ++uy)
          for (int ux = bx - 1; ux <= bx + 1; ++ux) {
            const double s = cost_int(ux, uy, 1);
            if (s < best) best = s, cx = ux, cy = uy;
          }
        // Sub-pixel: the vertex of a parabola through the neighbours in x and in y.
        auto vertex = [](double m, double z, double p) {
          const double den = m - 2 * z + p;
          return den > 0 ? std::clamp(0.5 * (m - p) / den, -0.5, 0.5) : 0.0;
        };
        const double dx = vertex(cost_int(cx - 1, cy, 1), best, cost_int(cx + 1, cy, 1));
        const double dy = vertex(cost_int(cx, cy - 1, 1), best, cost_int(cx, cy + 1, 1));
        if (dx != 0 || dy != 0) {
          double s = 0;
          for (int y = ty; y < y1; ++y)
            for (int x = tx; x < x1; ++x) {
              const std::size_t i = static_cast<std::size_t>(y) * w + x;
              if (!mask_[i]) continue;
              const double d = lk[i] - ref_at(x + cx + dx, y + cy + dy);
              s += d * d;
            }
          best = std::min(best, s);
        }
        residual += best;
        predicted += norm;
      }
  }
  return predicted > 0 ? residual / predicted : 0;
}

}  // namespace prism3d::events
