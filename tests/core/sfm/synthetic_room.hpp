#pragma once
// A procedural test scene for the SfM tests: a textured box room (multi-scale value noise on
// five planes) rendered per pixel by ray-plane intersection, optionally motion-blurred by
// averaging renders along a small camera motion. Everything is computed here (no VTK).
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/image.hpp"

namespace prism3d::sfm::test {

// 8-bit grey copy of a rendered RGB float image, as the SfM's working images are.
inline cv::Mat to_grey(const io::Image& img) {
  cv::Mat rgb(img.height, img.width, CV_32FC3, const_cast<float*>(img.data.data())), rgb8, grey;
  rgb.convertTo(rgb8, CV_8UC3, 255.0);
  cv::cvtColor(rgb8, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

struct Plane {
  Eigen::Vector3d point, normal, axis_u, axis_v;
  Eigen::Vector3d tint;
  std::uint32_t seed;
};

struct PinholeView {
  Eigen::Matrix3d R;  // world -> camera
  Eigen::Vector3d t;
  Eigen::Vector3d centre() const { return -R.transpose() * t; }
};

inline double hash01(int x, int y, std::uint32_t seed) {
  std::uint32_t h =
      static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u + seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return (h & 0xFFFFFF) / double(0xFFFFFF);
}

inline double value_noise(double x, double y, std::uint32_t seed) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  double fx = x - ix, fy = y - iy;
  fx = fx * fx * (3 - 2 * fx);
  fy = fy * fy * (3 - 2 * fy);
  const double a = hash01(ix, iy, seed), b = hash01(ix + 1, iy, seed);
  const double c = hash01(ix, iy + 1, seed), d = hash01(ix + 1, iy + 1, seed);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

inline double fbm(double x, double y, std::uint32_t seed) {
  double sum = 0, amp = 0.5, freq = 1.5, norm = 0;
  for (int o = 0; o < 4; ++o) {
    sum += amp * value_noise(x * freq, y * freq, seed + 17 * o);
    norm += amp;
    amp *= 0.6;
    freq *= 2;
  }
  return sum / norm;
}

class SyntheticRoom {
 public:
  SyntheticRoom() {
    auto add = [&](Eigen::Vector3d p, Eigen::Vector3d n, Eigen::Vector3d u, Eigen::Vector3d tint, std::uint32_t seed) {
      planes_.push_back({p, n.normalized(), u.normalized(), n.cross(u).normalized(), tint, seed});
    };
    add({0, 0, 6}, {0, 0, -1}, {1, 0, 0}, {1.0, 0.9, 0.8}, 11);    // back wall
    add({0, 1.5, 0}, {0, -1, 0}, {1, 0, 0}, {0.7, 0.9, 1.0}, 23);  // floor (y down)
    add({0, -1.5, 0}, {0, 1, 0}, {1, 0, 0}, {0.9, 1.0, 0.7}, 37);  // ceiling
    add({-3, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1.0, 0.7, 0.8}, 41);    // left
    add({3, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0.8, 0.8, 1.0}, 53);    // right
  }

  // Nearest surface point along the ray, and the plane hit.
  std::optional<std::pair<Eigen::Vector3d, int>> intersect(const Eigen::Vector3d& origin,
                                                           const Eigen::Vector3d& dir) const {
    double best = 1e30;
    int hit = -1;
    for (int i = 0; i < static_cast<int>(planes_.size()); ++i) {
      const double denom = planes_[i].normal.dot(dir);
      if (std::abs(denom) < 1e-12) continue;
      const double s = planes_[i].normal.dot(planes_[i].point - origin) / denom;
      if (s > 1e-6 && s < best) {
        best = s;
        hit = i;
      }
    }
    if (hit < 0) return std::nullopt;
    return std::make_pair(Eigen::Vector3d(origin + best * dir), hit);
  }

  Eigen::Vector3d colour(const Eigen::Vector3d& X, int plane) const {
    const Plane& p = planes_[plane];
    const double u = (X - p.point).dot(p.axis_u), v = (X - p.point).dot(p.axis_v);
    const double g = fbm(u, v, p.seed), h = fbm(u + 7.3, v - 2.1, p.seed + 101);
    Eigen::Vector3d c = p.tint * (0.15 + 0.75 * g);
    c.z() = c.z() * 0.7 + 0.3 * h;
    return c.cwiseMin(1.0).cwiseMax(0.0);
  }

  // Ray through pixel (x, y) in COLMAP convention (pixel centres at +0.5).
  Eigen::Vector3d ray(const PinholeView& v, double f, double cx, double cy, double x, double y) const {
    return v.R.transpose() * Eigen::Vector3d((x - cx) / f, (y - cy) / f, 1.0).normalized();
  }

  io::Image render(const std::vector<PinholeView>& exposure, int W, int H, double f, int ss = 3) const {
    io::Image img;
    img.width = W;
    img.height = H;
    img.data.assign(static_cast<size_t>(W) * H * 3, 0.0f);
    const double weight = 1.0 / (exposure.size() * ss * ss);
    for (const auto& view : exposure) {
      const Eigen::Vector3d C = view.centre();
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          Eigen::Vector3d acc = Eigen::Vector3d::Zero();
          for (int sy = 0; sy < ss; ++sy)
            for (int sx = 0; sx < ss; ++sx) {
              const auto hit = intersect(C, ray(view, f, W / 2.0, H / 2.0, x + (sx + 0.5) / ss, y + (sy + 0.5) / ss));
              if (hit) acc += colour(hit->first, hit->second);
            }
          float* px = img.pixel(x, y);
          for (int c = 0; c < 3; ++c) px[c] += static_cast<float>(acc(c) * weight);
        }
    }
    return img;
  }

 private:
  std::vector<Plane> planes_;
};

inline PinholeView look_at(const Eigen::Vector3d& C, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - C).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d(0, 1, 0).cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  PinholeView v;
  v.R.row(0) = x;
  v.R.row(1) = y;
  v.R.row(2) = z;
  v.t = -v.R * C;
  return v;
}

// A sideways sweep of n cameras looking at the back of the room.
inline std::vector<PinholeView> sweep_views(int n) {
  std::vector<PinholeView> views;
  for (int k = 0; k < n; ++k) {
    const double a = n > 1 ? double(k) / (n - 1) - 0.5 : 0.0;  // -0.5 .. 0.5
    const Eigen::Vector3d C(1.6 * a, 0.15 * std::sin(3 * a), 0.4 * a * a);
    const Eigen::Vector3d target(0.6 * a, 0.1, 5.0);
    views.push_back(look_at(C, target));
  }
  return views;
}

// Sub-frame poses of a motion-blurred exposure around view k: a short sideways shift and yaw.
inline std::vector<PinholeView> blurred_exposure(const PinholeView& mid, double shift, int sub) {
  std::vector<PinholeView> out;
  const Eigen::Vector3d C = mid.centre();
  const Eigen::Vector3d right = mid.R.row(0).transpose(), forward = mid.R.row(2).transpose();
  for (int s = 0; s < sub; ++s) {
    const double u = sub > 1 ? double(s) / (sub - 1) - 0.5 : 0.0;
    const Eigen::Vector3d Cs = C + u * shift * right;
    out.push_back(look_at(Cs, C + 5.0 * forward + u * shift * 0.3 * right));
  }
  return out;
}

// Sub-frame poses of a hand-shaken exposure around view k: a curved path whose direction turns
// from view to view, so that no two images share a blur kernel (as in `prism3d synth`).
inline std::vector<PinholeView> shaken_exposure(const PinholeView& mid, int k, double amplitude, int sub) {
  std::vector<PinholeView> out;
  const Eigen::Vector3d C = mid.centre();
  const Eigen::Vector3d right = mid.R.row(0).transpose(), up = mid.R.row(1).transpose();
  const Eigen::Vector3d forward = mid.R.row(2).transpose();
  const double turn = 1.17 * k;
  const Eigen::Vector3d d1 = std::cos(turn) * right + std::sin(turn) * up;
  const Eigen::Vector3d d2 = -std::sin(turn) * right + std::cos(turn) * up;
  for (int s = 0; s < sub; ++s) {
    const double u = sub > 1 ? double(s) / (sub - 1) - 0.5 : 0.0;
    const Eigen::Vector3d offset = amplitude * (u * d1 + 1.2 * (u * u - 1.0 / 12) * d2);
    out.push_back(look_at(C + 0.2 * offset, C + 5.0 * forward + 1.5 * offset));
  }
  return out;
}

}  // namespace prism3d::sfm::test
