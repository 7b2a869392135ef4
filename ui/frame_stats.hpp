#pragma once
// Frame-time summaries (median / p95 / max in ms) for `view --frame-stats` and
// `screenshot --live-train`.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace prism3d::ui {

struct FrameStats {
  int frames = 0;
  double median_ms = 0, p95_ms = 0, max_ms = 0;
};

inline FrameStats summarize_frame_times(std::vector<double> ms) {
  FrameStats s;
  s.frames = int(ms.size());
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[std::min(ms.size() - 1, size_t(q * double(ms.size() - 1) + 0.5))]; };
  s.median_ms = at(0.5);
  s.p95_ms = at(0.95);
  s.max_ms = ms.back();
  return s;
}

inline std::string describe(const FrameStats& s) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "median %.1f ms, p95 %.1f ms, max %.1f ms over %d frames", s.median_ms, s.p95_ms,
                s.max_ms, s.frames);
  return buf;
}

}  // namespace prism3d::ui
