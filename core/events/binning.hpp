#pragma once
// Per-image event slicing and binning (docs/method.md#event-binning): the events of one exposure window found
// by binary search on the sorted timestamps, grouped per pixel or counted into equal time bins.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/io/events.hpp"

namespace prism3d::events {

// Indices [begin, end) of the events with t_start <= t <= t_end (both ends included, so an
// event on the closing edge belongs to the exposure, as binning clamps it into the last bin).
struct EventRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
};
EventRange slice_events(const io::EventStream& events, double t_start, double t_end);

// The events of one window grouped by pixel (CSR layout), each pixel's events in time order.
// A zero-length window holds no events (a sharp frame: nothing happens during it).
struct PixelEvents {
  int width = 0;
  int height = 0;
  double t_start = 0;
  double t_end = 0;
  std::vector<std::uint32_t> offsets;  // width*height + 1; pixel i owns [offsets[i], offsets[i+1])
  std::vector<double> t;
  std::vector<std::int8_t> p;
  std::size_t count() const { return t.size(); }
};
// Throws prism3d::Error naming the event index when an event lies outside width x height.
PixelEvents gather_pixel_events(const io::EventStream& events, double t_start, double t_end, int width, int height);

// Signed counts (+1 ON, -1 OFF) per bin and pixel over [t_start, t_end] split into `bins` equal
// bins: bin = floor((t - t_start) / ((t_end - t_start) / bins)), the closing edge in the last bin.
// A zero-length exposure gives all-zero counts.
struct EventBins {
  int width = 0;
  int height = 0;
  int bins = 0;
  double t_start = 0;
  double t_end = 0;
  std::vector<std::int32_t> counts;  // [bin][y][x]
  std::int32_t at(int bin, int x, int y) const {
    return counts[(static_cast<std::size_t>(bin) * height + y) * width + x];
  }
};
// Throws prism3d::Error for bins < 1 or an event outside width x height (naming its index).
EventBins bin_events(const io::EventStream& events, double t_start, double t_end, int bins, int width, int height);
// The same from already gathered events (no bounds to check).
EventBins bin_events(const PixelEvents& events, int bins);

}  // namespace prism3d::events
