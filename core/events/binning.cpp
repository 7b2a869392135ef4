// Event slicing by exposure window and per-pixel / per-bin accumulation.
#include "core/events/binning.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::events {

namespace {

void check_window(double t_start, double t_end) {
  if (!std::isfinite(t_start) || !std::isfinite(t_end) || t_end < t_start)
    throw Error("event window [" + std::to_string(t_start) + ", " + std::to_string(t_end) +
                "]: expected finite t_start <= t_end");
}

void check_bounds(const io::EventStream& events, std::size_t i, int width, int height) {
  if (events.x[i] >= width || events.y[i] >= height)
    throw Error("event " + std::to_string(i) + " at (" + std::to_string(events.x[i]) + ", " +
                std::to_string(events.y[i]) + "): outside the " + std::to_string(width) + "x" + std::to_string(height) +
                " image");
}

int bin_of(double t, double t_start, double t_end, int bins) {
  const double u = (t - t_start) / ((t_end - t_start) / bins);
  const int b = static_cast<int>(std::floor(u));
  return std::clamp(b, 0, bins - 1);
}

}  // namespace

EventRange slice_events(const io::EventStream& events, double t_start, double t_end) {
  check_window(t_start, t_end);
  const auto first = std::lower_bound(events.t.begin(), events.t.end(), t_start);
  const auto last = std::upper_bound(first, events.t.end(), t_end);
  return {static_cast<std::size_t>(first - events.t.begin()), static_cast<std::size_t>(last - events.t.begin())};
}

PixelEvents gather_pixel_events(const io::EventStream& events, double t_start, double t_end, int width, int height) {
  if (width <= 0 || height <= 0) throw Error("gather_pixel_events: empty image size");
  PixelEvents out;
  out.width = width;
  out.height = height;
  out.t_start = t_start;
  out.t_end = t_end;
  const std::size_t n_pix = static_cast<std::size_t>(width) * height;
  out.offsets.assign(n_pix + 1, 0);
  EventRange r = slice_events(events, t_start, t_end);
  if (t_end == t_start) r.end = r.begin;
  for (std::size_t i = r.begin; i < r.end; ++i) {
    check_bounds(events, i, width, height);
    ++out.offsets[static_cast<std::size_t>(events.y[i]) * width + events.x[i] + 1];
  }
  for (std::size_t k = 0; k < n_pix; ++k) out.offsets[k + 1] += out.offsets[k];
  out.t.resize(r.size());
  out.p.resize(r.size());
  std::vector<std::uint32_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  // A stable pass in stream order keeps each pixel's events sorted by time.
  for (std::size_t i = r.begin; i < r.end; ++i) {
    const std::size_t pix = static_cast<std::size_t>(events.y[i]) * width + events.x[i];
    const std::uint32_t k = fill[pix]++;
    out.t[k] = events.t[i];
    out.p[k] = events.p[i] > 0 ? 1 : -1;
  }
  return out;
}

EventBins bin_events(const io::EventStream& events, double t_start, double t_end, int bins, int width, int height) {
  if (bins < 1) throw Error("bin_events: need at least 1 bin, got " + std::to_string(bins));
  if (width <= 0 || height <= 0) throw Error("bin_events: empty image size");
  EventBins out;
  out.width = width;
  out.height = height;
  out.bins = bins;
  out.t_start = t_start;
  out.t_end = t_end;
  out.counts.assign(static_cast<std::size_t>(bins) * width * height, 0);
  const EventRange r = slice_events(events, t_start, t_end);
  if (t_end == t_start) return out;
  for (std::size_t i = r.begin; i < r.end; ++i) {
    check_bounds(events, i, width, height);
    const int b = bin_of(events.t[i], t_start, t_end, bins);
    out.counts[(static_cast<std::size_t>(b) * height + events.y[i]) * width + events.x[i]] += events.p[i] > 0 ? 1 : -1;
  }
  return out;
}

EventBins bin_events(const PixelEvents& events, int bins) {
  if (bins < 1) throw Error("bin_events: need at least 1 bin, got " + std::to_string(bins));
  EventBins out;
  out.width = events.width;
  out.height = events.height;
  out.bins = bins;
  out.t_start = events.t_start;
  out.t_end = events.t_end;
  const std::size_t n_pix = static_cast<std::size_t>(events.width) * events.height;
  out.counts.assign(static_cast<std::size_t>(bins) * n_pix, 0);
  if (events.t_end == events.t_start) return out;
  for (std::size_t pix = 0; pix < n_pix; ++pix)
    for (std::uint32_t k = events.offsets[pix]; k < events.offsets[pix + 1]; ++k) {
      const int b = bin_of(events.t[k], events.t_start, events.t_end, bins);
      out.counts[static_cast<std::size_t>(b) * n_pix + pix] += events.p[k];
    }
  return out;
}

}  // namespace prism3d::events
