#pragma once
// Scenes, cameras and comparisons shared by the rasterizer tests.
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "core/render/rasterizer.hpp"

namespace prism3d::render::test {

// Rodrigues: the tests do not depend on core/math.
inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double th = w.norm();
  Eigen::Matrix3d k;
  k << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + k;
  return Eigen::Matrix3d::Identity() + std::sin(th) / th * k + (1 - std::cos(th)) / (th * th) * k * k;
}

// V <- Exp(delta) V for a delta that is pure translation or pure rotation (exact for those).
inline Camera perturb_left(const Camera& c, const Eigen::Matrix<double, 6, 1>& d) {
  Camera o = c;
  const Eigen::Matrix3d r = so3_exp(d.tail<3>());
  o.R = r * c.R;
  o.t = r * c.t + d.head<3>();
  return o;
}

inline Camera make_camera(int w, int h, double f, const Eigen::Vector3d& rot_vec, const Eigen::Vector3d& t) {
  Camera c;
  c.width = w, c.height = h, c.fx = f, c.fy = f * 1.05, c.cx = 0.5 * w + 0.7, c.cy = 0.5 * h - 0.4;
  c.R = so3_exp(rot_vec);
  c.t = t;
  return c;
}

inline float logit(double p) { return float(std::log(p / (1 - p))); }

// Gaussian i placed at camera-space point pc of camera c (world = R^T (pc - t)).
inline void place(Gaussians& g, std::size_t i, const Camera& c, const Eigen::Vector3d& pc) {
  const Eigen::Vector3d w = c.R.transpose() * (pc - c.t);
  for (int k = 0; k < 3; ++k) g.means[3 * i + k] = float(w[k]);
}

// A random scene with the hard cases: behind the camera, across the border, tiny, huge,
// near-opaque (alpha clamp active), negative colours (colour clamp active).
inline Gaussians random_scene(std::mt19937& rng, const Camera& c, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  Gaussians g;
  g.resize(n);
  const double tanx = 0.5 * c.width / c.fx, tany = 0.5 * c.height / c.fy;
  for (int i = 0; i < n; ++i) {
    const int kind = i % 10;
    double z = 1.0 + 5.0 * u(rng);
    if (kind == 0) z = -0.5 - u(rng);          // behind
    if (kind == 1) z = 0.005 + 0.02 * u(rng);  // around the near plane
    double x = (2 * u(rng) - 1) * 1.2 * tanx * z, y = (2 * u(rng) - 1) * 1.2 * tany * z;
    if (kind == 2) x = (u(rng) < 0.5 ? -1 : 1) * tanx * z * (0.9 + 0.2 * u(rng));  // border
    place(g, i, c, {x, y, z});
    double ls = std::log(0.01 + 0.15 * u(rng));
    if (kind == 3) ls = std::log(0.0005);        // very small (eps2d dominates)
    if (kind == 4) ls = std::log(0.6 + u(rng));  // very large
    for (int k = 0; k < 3; ++k) g.log_scales[3 * i + k] = float(ls + 0.6 * (u(rng) - 0.5));
    for (int k = 0; k < 4; ++k) g.quats[4 * i + k] = float(2 * u(rng) - 1);
    g.quats[4 * i] += 0.2f;
    double o = 0.05 + 0.85 * u(rng);
    if (kind == 5 || kind == 6) o = 0.995 + 0.004 * u(rng);  // clamp at 0.99
    g.opacity_logits[i] = logit(o);
    for (int k = 0; k < 3; ++k) g.sh0[3 * i + k] = float(2.0 * (u(rng) - 0.5));
    if (kind == 7) g.sh0[3 * i] = -4.0f;  // red clamped to 0
    for (int k = 0; k < kShRestCoeffs * 3; ++k) g.sh_rest[kShRestCoeffs * 3 * i + k] = float(0.4 * (u(rng) - 0.5));
  }
  return g;
}

inline double rel_err(const std::vector<float>& a, const std::vector<float>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    den += double(b[i]) * b[i];
  }
  return std::sqrt(num) / std::max(std::sqrt(den), 1e-20);
}

inline double max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(double(a[i]) - b[i]));
  return m;
}

// The hard case the backend comparisons share: n random Gaussians (random_scene) in front of a
// camera whose image is not a multiple of the tile size when n is odd, SH degree `sh_degree`, and
// a coloured background so background gradients are exercised.
struct HardCase {
  int w = 0, h = 0;
  Camera cam;
  Gaussians g;
  RenderOptions opt;
};
inline HardCase hard_case(std::mt19937& rng, int n, int sh_degree) {
  HardCase c;
  const bool odd_size = n % 2 == 1;
  c.w = odd_size ? 50 : 64, c.h = odd_size ? 38 : 48;
  c.cam = make_camera(c.w, c.h, 55, {0.05, 0.1, -0.02}, {0.1, 0.2, -0.3});
  c.g = random_scene(rng, c.cam, n);
  c.opt.sh_degree = sh_degree;
  c.opt.background = Eigen::Vector3f(0.3f, 0.6f, 0.1f);
  return c;
}

struct Upstream {
  std::vector<float> d_color, d_alpha, d_depth;
  RenderGradIn in() const { return {d_color.data(), d_alpha.data(), d_depth.data()}; }
};

inline Upstream random_upstream(std::mt19937& rng, int w, int h) {
  std::normal_distribution<float> nd(0.f, 1.f);
  Upstream u;
  const std::size_t np = std::size_t(w) * h;
  u.d_color.resize(3 * np), u.d_alpha.resize(np), u.d_depth.resize(np);
  for (auto& v : u.d_color) v = nd(rng);
  for (auto& v : u.d_alpha) v = nd(rng);
  for (auto& v : u.d_depth) v = 0.1f * nd(rng);
  return u;
}

}  // namespace prism3d::render::test
