// Double-precision brute-force rasterizer (docs/method.md#rasterizer): every pixel walks all visible
// Gaussians in depth order; backward replays the pixel's contributor list back to front.
#include "core/render/reference/reference_rasterizer.hpp"

#include <algorithm>
#include <numeric>

#include "core/common/error.hpp"
#include "core/render/splat_math.hpp"

namespace prism3d::render {
namespace {

using splat::Cam;
using splat::Projection;
using splat::V3;

struct Scene {
  Cam<double> cam;
  std::vector<Projection<double>> proj;
  std::vector<V3<double>> color;  // clamped
  std::vector<int> order;         // visible Gaussians by (depth, index)
};

Scene prepare(const Gaussians& g, const Camera& camera, const RenderOptions& opt) {
  if (opt.sh_degree < 0 || opt.sh_degree > 3) throw Error("render: sh_degree must be 0..3");
  Scene s;
  s.cam = splat::cast_camera<double>(camera);
  const std::size_t n = g.size();
  s.proj.resize(n);
  s.color.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.proj[i] = splat::project<double>(g, i, s.cam, opt.near_plane, opt.far_plane, opt.eps2d);
    if (!s.proj[i].visible) continue;
    s.color[i] = splat::sh_color_raw<double>(g, i, opt.sh_degree, s.cam.center).cwiseMax(0.0);
    s.order.push_back(int(i));
  }
  std::stable_sort(s.order.begin(), s.order.end(), [&](int a, int b) { return s.proj[a].p.z() < s.proj[b].p.z(); });
  return s;
}

// One pixel's front-to-back contributors.
struct Contribution {
  int id;
  double alpha, vis, T;  // T before this Gaussian
  double dx, dy;
};

struct PixelResult {
  std::vector<Contribution> list;
  V3<double> color = V3<double>::Zero();
  double depth_sum = 0;
  double T = 1;
};

PixelResult composite(const Scene& s, int x, int y) {
  PixelResult r;
  const int tx = x / splat::kTile, ty = y / splat::kTile;
  const double px = x + 0.5, py = y + 0.5;
  for (int id : s.order) {
    const auto& p = s.proj[id];
    if (tx < p.tile_min[0] || tx >= p.tile_max[0] || ty < p.tile_min[1] || ty >= p.tile_max[1]) continue;
    const double dx = p.mean2d[0] - px, dy = p.mean2d[1] - py;
    const double sigma = 0.5 * (p.conic[0] * dx * dx + p.conic[2] * dy * dy) + p.conic[1] * dx * dy;
    if (sigma < 0) continue;
    const double vis = std::exp(-sigma);
    const double alpha = std::min(splat::kMaxAlpha, p.opacity * vis);
    if (alpha < splat::kMinAlpha) continue;
    const double t_next = r.T * (1 - alpha);
    if (t_next <= splat::kTransmittanceStop) break;
    r.list.push_back({id, alpha, vis, r.T, dx, dy});
    r.color += s.color[id] * alpha * r.T;
    r.depth_sum += p.p.z() * alpha * r.T;
    r.T = t_next;
  }
  return r;
}

}  // namespace

ReferenceRasterizer::ImagesD ReferenceRasterizer::forward_double(const Gaussians& g, const Camera& cam,
                                                                 const RenderOptions& opt) const {
  const Scene s = prepare(g, cam, opt);
  ImagesD out;
  const std::size_t np = std::size_t(cam.width) * cam.height;
  out.color.resize(np * 3), out.alpha.resize(np), out.depth.resize(np);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const PixelResult r = composite(s, x, y);
      const std::size_t pix = std::size_t(y) * cam.width + x;
      for (int ch = 0; ch < 3; ++ch) out.color[3 * pix + ch] = r.color[ch] + r.T * double(opt.background[ch]);
      out.alpha[pix] = 1 - r.T;
      out.depth[pix] = r.depth_sum / std::max(1 - r.T, splat::kMinDepthAlpha);
    }
  return out;
}

Render ReferenceRasterizer::forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  const ImagesD d = forward_double(g, cam, opt);
  Render out;
  out.width = cam.width, out.height = cam.height;
  out.color.assign(d.color.begin(), d.color.end());
  out.alpha.assign(d.alpha.begin(), d.alpha.end());
  out.depth.assign(d.depth.begin(), d.depth.end());
  return out;
}

BackwardResult ReferenceRasterizer::backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt,
                                             const Render& fwd, const RenderGradIn& gin, GaussianGrads& grads,
                                             ScreenStats* stats) {
  if (grads.size() != g.size()) throw Error("render: gradient buffer has the wrong size");
  const Scene s = prepare(g, cam, opt);
  const std::size_t n = g.size();
  std::vector<splat::ScreenGrad<double>> sg(n);
  const V3<double> bg = opt.background.cast<double>();
  BackwardResult res;
  V3<double> d_bg = V3<double>::Zero();
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const std::size_t pix = std::size_t(y) * cam.width + x;
      const PixelResult r = composite(s, x, y);
      V3<double> gc = V3<double>::Zero();
      if (gin.d_color) gc = V3<double>(gin.d_color[3 * pix], gin.d_color[3 * pix + 1], gin.d_color[3 * pix + 2]);
      const double ga = gin.d_alpha ? gin.d_alpha[pix] : 0.0;
      const double gd = gin.d_depth ? gin.d_depth[pix] : 0.0;
      const double a_out = 1 - r.T;
      const double g_n = gd / std::max(a_out, splat::kMinDepthAlpha);
      double g_a = ga - bg.dot(gc);
      if (a_out > splat::kMinDepthAlpha) g_a += -gd * r.depth_sum / (a_out * a_out);
      d_bg += r.T * gc;
      V3<double> behind = V3<double>::Zero();
      double behind_z = 0;
      for (auto it = r.list.rbegin(); it != r.list.rend(); ++it) {
        const auto& p = s.proj[it->id];
        auto& q = sg[it->id];
        const V3<double>& col = s.color[it->id];
        const double z = p.p.z();
        const double w = it->alpha * it->T;
        for (int ch = 0; ch < 3; ++ch) q.color[ch] += w * gc[ch];
        q.depth += w * g_n;
        const double one_m = 1 - it->alpha;
        const double d_alpha =
            (col * it->T - behind / one_m).dot(gc) + (z * it->T - behind_z / one_m) * g_n + r.T / one_m * g_a;
        behind += col * w;
        behind_z += z * w;
        if (p.opacity * it->vis > splat::kMaxAlpha) continue;  // clamped: no gradient
        const double d_sigma = -p.opacity * it->vis * d_alpha;
        q.opacity += it->vis * d_alpha;
        const double dx = it->dx, dy = it->dy;
        q.conic[0] += 0.5 * dx * dx * d_sigma;
        q.conic[1] += dx * dy * d_sigma;
        q.conic[2] += 0.5 * dy * dy * d_sigma;
        q.mean2d[0] += d_sigma * (p.conic[0] * dx + p.conic[1] * dy);
        q.mean2d[1] += d_sigma * (p.conic[1] * dx + p.conic[2] * dy);
      }
    }
  res.d_background = d_bg.cast<float>();
  if (stats && stats->mean2d_grad_norm.size() != n) {
    stats->mean2d_grad_norm.assign(n, 0.0f);
    stats->visible_count.assign(n, 0);
    stats->max_radius.assign(n, 0.0f);
  }
  for (int id : s.order) {
    res.d_pose += splat::projection_backward<double>(g, id, s.cam, s.proj[id], opt.sh_degree, sg[id], grads);
    if (stats) {
      stats->mean2d_grad_norm[id] += float(std::hypot(sg[id].mean2d[0], sg[id].mean2d[1]));
      stats->visible_count[id] += 1;
      stats->max_radius[id] = std::max(stats->max_radius[id], float(s.proj[id].radius));
    }
  }
  (void)fwd;
  return res;
}

}  // namespace prism3d::render
