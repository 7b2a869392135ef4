// Event term of PRISM3D-E: per-interval event targets at training resolution, the log-luminance
// change loss with its gradient, and the blur backward with extra per-view gradients.
#include "core/train/event_loss.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/common/error.hpp"
#include "core/io/scene.hpp"

namespace prism3d::train {
namespace {

// IEC 61966-2-1 decode and its derivative, on a value clamped to [0, 1] (zero slope outside).
double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
double srgb_decode_slope(double v) {
  if (v < 0 || v > 1) return 0;
  return v <= 0.04045 ? 1 / 12.92 : 2.4 / 1.055 * std::pow((v + 0.055) / 1.055, 1.4);
}
constexpr double kLuma[3] = {0.2126, 0.7152, 0.0722};

}  // namespace

EventTargets make_event_targets(const io::EventStream& events, double t_start, double t_end, int intervals,
                                int sensor_width, int sensor_height, int width, int height) {
  EventTargets out;
  out.width = width;
  out.height = height;
  if (width <= 0 || height <= 0 || sensor_width <= 0 || sensor_height <= 0)
    throw Error("event targets: sizes must be positive");
  if (intervals < 1 || !(t_end > t_start)) return out;
  out.intervals = intervals;
  out.counts.assign(static_cast<size_t>(intervals) * width * height, 0.f);
  const auto begin = std::lower_bound(events.t.begin(), events.t.end(), t_start) - events.t.begin();
  const auto end = std::upper_bound(events.t.begin(), events.t.end(), t_end) - events.t.begin();
  const double bin = (t_end - t_start) / intervals;
  // Training pixel X covers sensor columns [X*W/w, (X+1)*W/w); an event counts 1/area there.
  const double sx = static_cast<double>(width) / sensor_width, sy = static_cast<double>(height) / sensor_height;
  const float per_event = static_cast<float>(sx * sy);
  for (auto i = begin; i < end; ++i) {
    const int x = events.x[i], y = events.y[i];
    if (x >= sensor_width || y >= sensor_height)
      throw Error("event " + std::to_string(i) + " at (" + std::to_string(x) + ", " + std::to_string(y) +
                  ") lies outside the " + std::to_string(sensor_width) + "x" + std::to_string(sensor_height) +
                  " sensor");
    const int k = std::min(intervals - 1, static_cast<int>((events.t[i] - t_start) / bin));
    const int X = std::min(width - 1, static_cast<int>(x * sx)), Y = std::min(height - 1, static_cast<int>(y * sy));
    out.counts[(static_cast<size_t>(k) * height + Y) * width + X] += events.p[i] * per_event;
  }
  return out;
}

std::vector<EventTargets> load_event_targets(const std::filesystem::path& scene, const std::vector<std::string>& names,
                                             int intervals, int width, int height) {
  const io::SceneFolder s = io::load_scene(scene);
  if (!s.events)
    throw Error((scene / "events").string() + ": --event-loss needs events/events.h5 or events/events.txt");
  if (s.events->exposures_file.empty())
    throw Error((scene / "events" / "exposures.txt").string() + ": missing (the event loss needs each exposure)");
  std::map<std::string, io::Exposure> by_name;
  for (const auto& e : s.events->exposures) by_name[e.name] = e;
  const io::EventStream stream = io::read_events(s.events->events_file);
  const int sw = stream.width > 0 ? stream.width : s.width, sh = stream.height > 0 ? stream.height : s.height;
  std::vector<EventTargets> out;
  for (const auto& name : names) {
    auto it = by_name.find(name);
    if (it == by_name.end()) throw Error(s.events->exposures_file.string() + ": no exposure for image '" + name + "'");
    try {
      out.push_back(make_event_targets(stream, it->second.t_start, it->second.t_end, intervals, sw, sh, width, height));
    } catch (const Error& e) {
      throw Error(s.events->events_file.string() + ": " + e.what());
    }
  }
  return out;
}

EventLossResult event_loss(std::span<const float* const> renders, int width, int height, const EventTargets& targets,
                           const EventLossOptions& options) {
  EventLossResult out;
  const int n = static_cast<int>(renders.size());
  const size_t n_pix = static_cast<size_t>(width) * height;
  out.d_renders.assign(n, std::vector<float>(3 * n_pix, 0.f));
  if (targets.intervals == 0) return out;
  if (targets.intervals != n - 1 || targets.width != width || targets.height != height)
    throw Error("event loss: " + std::to_string(n) + " renders of " + std::to_string(width) + "x" +
                std::to_string(height) + " do not match targets with " + std::to_string(targets.intervals) +
                " intervals at " + std::to_string(targets.width) + "x" + std::to_string(targets.height));
  // Log luminance of every render and its derivative with respect to each channel.
  std::vector<double> logy(static_cast<size_t>(n) * n_pix);
  std::vector<float> dlog(static_cast<size_t>(n) * n_pix * 3);
  for (int k = 0; k < n; ++k)
    for (size_t i = 0; i < n_pix; ++i) {
      const float* px = renders[k] + 3 * i;
      double y = 0;
      for (int ch = 0; ch < 3; ++ch) y += kLuma[ch] * srgb_decode(std::clamp<double>(px[ch], 0.0, 1.0));
      const double inv = 1.0 / (options.log_eps + y);
      logy[k * n_pix + i] = std::log(options.log_eps + y);
      for (int ch = 0; ch < 3; ++ch)
        dlog[(k * n_pix + i) * 3 + ch] = static_cast<float>(kLuma[ch] * srgb_decode_slope(px[ch]) * inv);
    }
  const double scale = options.weight / (static_cast<double>(n_pix) * targets.intervals);
  double sum = 0;
  for (int k = 0; k + 1 < n; ++k)
    for (size_t i = 0; i < n_pix; ++i) {
      const double r = logy[(k + 1) * n_pix + i] - logy[k * n_pix + i] - options.c * targets.counts[k * n_pix + i];
      sum += r * r;
      const double g = 2 * scale * r;  // dL/dl_{k+1} = g, dL/dl_k = -g
      for (int ch = 0; ch < 3; ++ch) {
        out.d_renders[k + 1][3 * i + ch] += static_cast<float>(g * dlog[((k + 1) * n_pix + i) * 3 + ch]);
        out.d_renders[k][3 * i + ch] -= static_cast<float>(g * dlog[(k * n_pix + i) * 3 + ch]);
      }
    }
  out.value = scale * sum;
  return out;
}

}  // namespace prism3d::train
