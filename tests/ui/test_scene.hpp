#pragma once
// Small seeded scenes and an independent double-precision splatting reference for the ui tests.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/io/image.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"

namespace prism3d::ui::test {

// n Gaussians in a box in front of the camera at the origin looking along +z.
inline render::Gaussians make_scene(int n, unsigned seed, int sh_degree = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  render::Gaussians g;
  g.resize(n);
  g.set_zero();
  for (int i = 0; i < n; ++i) {
    g.means[3 * i] = 1.2f * u(rng);
    g.means[3 * i + 1] = 0.9f * u(rng);
    g.means[3 * i + 2] = 4.0f + 1.5f * u(rng);
    Eigen::Vector4f q(u(rng), u(rng), u(rng), u(rng));
    q.normalize();
    for (int k = 0; k < 4; ++k) g.quats[4 * i + k] = q[k];
    for (int k = 0; k < 3; ++k) g.log_scales[3 * i + k] = std::log(0.05f + 0.12f * (0.5f + 0.5f * u(rng)));
    g.opacity_logits[i] = 2.0f * u(rng) + 0.5f;
    for (int c = 0; c < 3; ++c) g.sh0[3 * i + c] = 1.6f * u(rng);
    if (sh_degree > 0)
      for (int k = 0; k < render::kShRestCoeffs * 3; ++k) g.sh_rest[i * render::kShRestCoeffs * 3 + k] = 0.15f * u(rng);
  }
  return g;
}

inline render::Camera make_camera(int w, int h) {
  render::Camera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = 0.9 * w;
  c.cx = 0.5 * w + 0.7;
  c.cy = 0.5 * h - 0.4;
  // A small rotation and offset so nothing is axis-aligned.
  c.R = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  c.t = Eigen::Vector3d(0.05, -0.03, 0.1);
  return c;
}

// Brute-force reference written from docs/method.md#rasterizer (double precision, every pixel,
// front to back, T-stop 1e-4), independent of the GL shaders.
inline io::Image reference_render(const render::Gaussians& g, const render::Camera& cam, int sh_degree,
                                  const Eigen::Vector3d& bg) {
  struct Splat {
    double z, mx, my, a, b, c, o;
    int r;
    Eigen::Vector3d color;
  };
  std::vector<Splat> splats;
  const int n = static_cast<int>(g.size());
  const double C0 = 0.28209479177387814, C1 = 0.4886025119029199;
  const double C2[] = {1.0925484305920792, -1.0925484305920792, 0.31539156525252005, -1.0925484305920792,
                       0.5462742152960396};
  const double C3[] = {-0.5900435899266435, 2.890611442640554, -0.4570457994644658, 0.3731763325901154,
                       -0.4570457994644658, 1.445305721320277, -0.5900435899266435};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d mu(g.means[3 * i], g.means[3 * i + 1], g.means[3 * i + 2]);
    const Eigen::Vector3d p = cam.R * mu + cam.t;
    if (p.z() < 0.01) continue;
    Eigen::Quaterniond q(g.quats[4 * i], g.quats[4 * i + 1], g.quats[4 * i + 2], g.quats[4 * i + 3]);
    q.normalize();
    const Eigen::Vector3d s(std::exp(g.log_scales[3 * i]), std::exp(g.log_scales[3 * i + 1]),
                            std::exp(g.log_scales[3 * i + 2]));
    const Eigen::Matrix3d M = q.toRotationMatrix() * s.asDiagonal();
    const Eigen::Matrix3d Sc = cam.R * (M * M.transpose()) * cam.R.transpose();
    const double W = cam.width, H = cam.height, z = p.z();
    const double tfx = 0.5 * W / cam.fx, tfy = 0.5 * H / cam.fy;
    const double tx = z * std::clamp(p.x() / z, -(cam.cx / cam.fx + 0.3 * tfx), (W - cam.cx) / cam.fx + 0.3 * tfx);
    const double ty = z * std::clamp(p.y() / z, -(cam.cy / cam.fy + 0.3 * tfy), (H - cam.cy) / cam.fy + 0.3 * tfy);
    Eigen::Matrix<double, 2, 3> J;
    J << cam.fx / z, 0, -cam.fx * tx / (z * z), 0, cam.fy / z, -cam.fy * ty / (z * z);
    Eigen::Matrix2d S2 = J * Sc * J.transpose();
    S2(0, 0) += 0.3;
    S2(1, 1) += 0.3;
    const double det = S2.determinant();
    if (det <= 0) continue;
    const double mid = 0.5 * (S2(0, 0) + S2(1, 1));
    const double lambda = mid + std::sqrt(std::max(0.1, mid * mid - det));
    Splat sp;
    sp.z = z;
    sp.mx = cam.fx * p.x() / z + cam.cx;
    sp.my = cam.fy * p.y() / z + cam.cy;
    sp.a = S2(1, 1) / det;
    sp.b = -S2(0, 1) / det;
    sp.c = S2(0, 0) / det;
    sp.r = static_cast<int>(std::ceil(3.0 * std::sqrt(lambda)));
    sp.o = 1.0 / (1.0 + std::exp(-double(g.opacity_logits[i])));
    const Eigen::Vector3d d = (mu - cam.center()).normalized();
    const double x = d.x(), y = d.y(), zz_ = d.z(), xx = x * x, yy = y * y, zz = zz_ * zz_;
    const double Y[16] = {C0,
                          -C1 * y,
                          C1 * zz_,
                          -C1 * x,
                          C2[0] * x * y,
                          C2[1] * y * zz_,
                          C2[2] * (2 * zz - xx - yy),
                          C2[3] * x * zz_,
                          C2[4] * (xx - yy),
                          C3[0] * y * (3 * xx - yy),
                          C3[1] * x * y * zz_,
                          C3[2] * y * (4 * zz - xx - yy),
                          C3[3] * zz_ * (2 * zz - 3 * xx - 3 * yy),
                          C3[4] * x * (4 * zz - xx - yy),
                          C3[5] * zz_ * (xx - yy),
                          C3[6] * x * (xx - 3 * yy)};
    const int nc = (sh_degree + 1) * (sh_degree + 1);
    for (int ch = 0; ch < 3; ++ch) {
      double v = Y[0] * g.sh0[3 * i + ch];
      for (int k = 1; k < nc; ++k) v += Y[k] * g.sh_rest[(i * render::kShRestCoeffs + k - 1) * 3 + ch];
      sp.color[ch] = std::max(v + 0.5, 0.0);
    }
    splats.push_back(sp);
  }
  std::stable_sort(splats.begin(), splats.end(), [](const Splat& a, const Splat& b) { return a.z < b.z; });
  io::Image img;
  img.width = cam.width;
  img.height = cam.height;
  img.data.assign(static_cast<size_t>(cam.width) * cam.height * 3, 0.0f);
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      double T = 1.0;
      Eigen::Vector3d C = Eigen::Vector3d::Zero();
      for (const Splat& s : splats) {
        const double dx = s.mx - (px + 0.5), dy = s.my - (py + 0.5);
        if (std::abs(dx) > s.r || std::abs(dy) > s.r) continue;  // the 3-sigma quad
        const double sigma = 0.5 * (s.a * dx * dx + s.c * dy * dy) + s.b * dx * dy;
        if (sigma < 0) continue;
        const double alpha = std::min(0.99, s.o * std::exp(-sigma));
        if (alpha < 1.0 / 255.0) continue;
        const double Tn = T * (1 - alpha);
        if (Tn <= 1e-4) break;
        C += s.color * alpha * T;
        T = Tn;
      }
      C += T * bg;
      for (int ch = 0; ch < 3; ++ch) img.pixel(px, py)[ch] = static_cast<float>(C[ch]);
    }
  return img;
}

struct ImageDiff {
  double mean_abs = 0;  // over all channels, in [0,1] units
  double p99 = 0;
  double max_abs = 0;
};

inline ImageDiff compare(const io::Image& a, const io::Image& b) {
  std::vector<double> d(a.data.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = std::abs(double(a.data[i]) - double(b.data[i]));
  ImageDiff r;
  if (d.empty()) return r;
  r.mean_abs = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  std::vector<double> s = d;
  std::nth_element(s.begin(), s.begin() + (s.size() * 99) / 100, s.end());
  r.p99 = s[(s.size() * 99) / 100];
  r.max_abs = *std::max_element(d.begin(), d.end());
  return r;
}

}  // namespace prism3d::ui::test
