#pragma once
// The optional event term of PRISM3D-E (`--event-loss`, docs/method.md#event-loss): the
// predicted log-intensity change between the sharp renders at consecutive virtual-view times of
// an image's exposure trajectory against c times the signed events of that time interval.
//
// Renders k = 0..n-1 sit at u_k = k/(n-1) of the exposure [t_start, t_end], so the n-1 intervals
// [u_k, u_k+1] are the bins of the events. Per training pixel p and interval k:
//   l_k(p) = log(eps + Y(srgb_to_linear(I_k(p))))   (Rec. 709 luminance, as the sensor / ESIM)
//   r_k(p) = l_k+1(p) - l_k(p) - c * e_k(p)
//   L      = weight * mean_{p,k} r_k(p)^2
// e_k is the signed event count of the interval, averaged over the full-resolution pixels a
// training pixel covers (training may run downsampled).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/io/events.hpp"
#include "core/render/rasterizer.hpp"
#include "core/train/blur_model.hpp"

namespace prism3d::train {

struct EventTargets {
  int width = 0;  // training resolution
  int height = 0;
  int intervals = 0;          // n - 1
  std::vector<float> counts;  // [interval][y][x] signed counts (block means)
  float at(int k, int x, int y) const { return counts[(static_cast<size_t>(k) * height + y) * width + x]; }
};

// The events of [t_start, t_end] (an event on the closing edge goes into the last interval)
// split into `intervals` equal intervals, on a width x height grid covering the sensor
// (sensor_width x sensor_height). A zero-length exposure or intervals < 1 gives no targets
// (intervals = 0). Throws prism3d::Error for an event outside the sensor, naming its index.
EventTargets make_event_targets(const io::EventStream& events, double t_start, double t_end, int intervals,
                                int sensor_width, int sensor_height, int width, int height);

// Targets for the views `names` of SCENE (events/events.{h5,txt} + events/exposures.txt), one per
// name in that order. Throws prism3d::Error naming the file when the scene has no events, or an
// image has no exposure.
std::vector<EventTargets> load_event_targets(const std::filesystem::path& scene, const std::vector<std::string>& names,
                                             int intervals, int width, int height);

struct EventLossOptions {
  double c = 0.2;  // contrast threshold (log units per event)
  double weight = 0.1;
  double log_eps = 1e-3;  // as the simulator's log(eps + Y)
};

struct EventLossResult {
  double value = 0;
  std::vector<std::vector<float>> d_renders;  // dL/dI_k, [H][W][3] each, n of them
};

// renders: n = targets.intervals + 1 colour images [H][W][3] (display sRGB, unclamped values
// are clamped to [0, 1] with zero gradient outside). A target without intervals gives 0.
EventLossResult event_loss(std::span<const float* const> renders, int width, int height, const EventTargets& targets,
                           const EventLossOptions& options);

}  // namespace prism3d::train
