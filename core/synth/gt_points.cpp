#include "core/synth/gt_points.hpp"

#include <algorithm>
#include <cmath>

#include "core/synth/rng.hpp"

namespace prism3d::synth {
namespace {

// Depth of a pixel when its 3x3 neighbourhood is one smooth surface (no silhouette edge).
bool stable_depth(const std::vector<float>& d, int w, int h, int x, int y, float& out) {
  if (x < 1 || y < 1 || x >= w - 1 || y >= h - 1) return false;
  const float c = d[static_cast<size_t>(y) * w + x];
  if (!std::isfinite(c)) return false;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const float n = d[static_cast<size_t>(y + dy) * w + x + dx];
      if (!std::isfinite(n) || std::fabs(n - c) > 0.03f * c) return false;
    }
  out = c;
  return true;
}

}  // namespace

void add_surface_points(io::ColmapModel& model, const Intrinsics& K, const std::vector<ViewObservation>& views,
                        int count, std::uint64_t seed) {
  if (count <= 0 || views.size() < 2) return;
  Rng rng(seed ^ 0x7017u);
  const int w = K.width, h = K.height;
  struct Candidate {
    Eigen::Vector3d X;
    std::vector<std::pair<int, Eigen::Vector2d>> obs;
    double rgb[3];
  };
  std::vector<Candidate> kept;
  const int per_view = std::max(8, 3 * count / static_cast<int>(views.size()));
  for (size_t v = 0; v < views.size(); ++v) {
    for (int k = 0; k < per_view; ++k) {
      const int x = static_cast<int>(rng.uniform() * w), y = static_cast<int>(rng.uniform() * h);
      float z;
      if (!stable_depth(*views[v].depth, w, h, x, y, z)) continue;
      const Eigen::Vector3d pc((x + 0.5 - K.cx) / K.fx * z, (y + 0.5 - K.cy) / K.fy * z, z);
      Candidate c;
      c.X = views[v].c2w * pc;
      c.rgb[0] = c.rgb[1] = c.rgb[2] = 0;
      for (size_t o = 0; o < views.size(); ++o) {
        const Eigen::Vector3d q = views[o].c2w.inverse() * c.X;
        if (q.z() <= 1e-6) continue;
        const double u = K.fx * q.x() / q.z() + K.cx, vv = K.fy * q.y() / q.z() + K.cy;
        const int px = static_cast<int>(std::floor(u)), py = static_cast<int>(std::floor(vv));
        if (px < 0 || py < 0 || px >= w || py >= h) continue;
        const float d = (*views[o].depth)[static_cast<size_t>(py) * w + px];
        if (!std::isfinite(d) || std::fabs(d - q.z()) > 0.03 * q.z()) continue;
        c.obs.emplace_back(static_cast<int>(o), Eigen::Vector2d(u, vv));
        const float* p = views[o].srgb->pixel(px, py);
        for (int ch = 0; ch < 3; ++ch) c.rgb[ch] += p[ch];
      }
      if (c.obs.size() >= 2) kept.push_back(std::move(c));
    }
  }
  // Deterministic subsample to `count` (Fisher-Yates on the seeded generator).
  for (size_t i = kept.size(); i > 1; --i) std::swap(kept[i - 1], kept[rng.next() % i]);
  if (kept.size() > static_cast<size_t>(count)) kept.resize(count);
  std::uint64_t id = 1;
  for (const Candidate& c : kept) {
    io::ColmapPoint3D P;
    P.point3d_id = id;
    P.xyz = c.X;
    for (int ch = 0; ch < 3; ++ch)
      P.rgb[ch] = static_cast<std::uint8_t>(std::lround(std::clamp(c.rgb[ch] / c.obs.size(), 0.0, 1.0) * 255));
    for (const auto& [view, uv] : c.obs) {
      io::ColmapImage& im = model.images.at(static_cast<std::uint32_t>(view + 1));
      P.track.push_back({im.image_id, static_cast<std::uint32_t>(im.xys.size())});
      im.xys.push_back(uv);
      im.point3d_ids.push_back(static_cast<std::int64_t>(id));
    }
    model.points[id] = std::move(P);
    ++id;
  }
}

}  // namespace prism3d::synth
