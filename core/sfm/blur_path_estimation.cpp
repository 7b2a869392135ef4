// Blur paths from the blurry images alone: normalised cross-relations of re-aligned pairs.
#include "core/sfm/blur_path_estimation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "core/sfm/pair_flow.hpp"

namespace prism3d::sfm {
namespace {

using Params = std::array<double, 6>;  // (x, y) of the linear, quadratic and cubic terms

BlurPath path_of(const Params& p, int samples) {
  BlurPath path;
  double mean_sq = 0;
  for (int j = 0; j < samples; ++j) {
    const double s = samples == 1 ? 0 : double(j) / (samples - 1) - 0.5;
    mean_sq += s * s / samples;
  }
  for (int j = 0; j < samples; ++j) {
    const double s = samples == 1 ? 0 : double(j) / (samples - 1) - 0.5;
    const double b[3] = {s, s * s - mean_sq, s * s * s};
    path.emplace_back(static_cast<float>(b[0] * p[0] + b[1] * p[2] + b[2] * p[4]),
                      static_cast<float>(b[0] * p[1] + b[1] * p[3] + b[2] * p[5]));
  }
  return centred(std::move(path));
}

// One image of a pair with its gradients, interleaved (value, d/dx, d/dy) so that one bilinear
// weight set serves all three.
struct Side {
  cv::Mat vg;  // CV_32FC3
};

Side side_of(const cv::Mat& img) {
  cv::Mat gx, gy, vg;
  cv::Sobel(img, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(img, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::merge(std::vector<cv::Mat>{img, gx, gy}, vg);
  return {vg};
}

inline cv::Vec3f sample3(const cv::Mat& m, float x, float y) {
  x = std::clamp(x, 0.0f, float(m.cols - 1));
  y = std::clamp(y, 0.0f, float(m.rows - 1));
  const int x0 = std::min(int(x), m.cols - 2), y0 = std::min(int(y), m.rows - 2);
  const float ax = x - x0, ay = y - y0;
  const auto* r0 = m.ptr<cv::Vec3f>(y0);
  const auto* r1 = m.ptr<cv::Vec3f>(y0 + 1);
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]);
}

struct AlignedPair {
  int a = 0, b = 0;
  Side first, second;  // image a, and image b warped onto a by the alignment flow
  std::vector<cv::Point2f> pixels;
};

struct Terms {
  double residual = 0, energy = 0;
};

// Sum over the pair's pixels of (a * k_b - warped b * k_a)^2, and of the two sides' gradient energy.
Terms terms(const AlignedPair& p, const BlurPath& path_a, const BlurPath& path_b) {
  Terms t;
  const float w = 1.0f / static_cast<float>(path_a.size());
  for (const auto& x : p.pixels) {
    cv::Vec3f s1(0, 0, 0), s2(0, 0, 0);
    for (const auto& d : path_b) s1 += sample3(p.first.vg, x.x - d.x, x.y - d.y);
    for (const auto& d : path_a) s2 += sample3(p.second.vg, x.x - d.x, x.y - d.y);
    const float r = w * (s1[0] - s2[0]);
    t.residual += double(r) * r;
    t.energy += double(w) * w * (s1[1] * s1[1] + s1[2] * s1[2] + s2[1] * s2[1] + s2[2] * s2[2]);
  }
  return t;
}

cv::Mat to_u8(const cv::Mat& f) {
  cv::Mat u;
  f.convertTo(u, CV_8U, 255.0);
  return u;
}

std::vector<AlignedPair> align(const std::vector<cv::Mat>& img, const std::vector<std::pair<int, int>>& edges,
                               const std::vector<BlurPath>& paths, const BlurPathEstimationOptions& o) {
  const int H = img[0].rows, W = img[0].cols;
  const int count = static_cast<int>(edges.size());
  std::vector<AlignedPair> aligned(count);
  // The pairs are independent and DIS is deterministic: `threads` at a time, a DIS each.
#pragma omp parallel num_threads(std::max(1, std::min(o.threads, count)))
  {
    auto dis = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < count; ++k) {
      const auto [a, b] = edges[k];
      const cv::Mat A = to_u8(blur_along(img[a], paths[b])), B = to_u8(blur_along(img[b], paths[a]));
      cv::Mat f, g;
      dis->calc(A, B, f);
      dis->calc(B, A, g);
      cv::Mat consistent = forward_backward_errors(f, g) < o.fb_threshold_px;  // CV_8U, 255 where kept
      cv::Mat map(H, W, CV_32FC2);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const cv::Vec2f v = f.at<cv::Vec2f>(y, x);
          map.at<cv::Vec2f>(y, x) = cv::Vec2f(x + v[0], y + v[1]);
        }
      if (o.erode_px > 1) cv::erode(consistent, consistent, cv::Mat::ones(o.erode_px, o.erode_px, CV_8U));
      AlignedPair& p = aligned[k];
      p.a = a, p.b = b;
      p.first = side_of(img[a]);
      cv::Mat warped;
      cv::remap(img[b], warped, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      p.second = side_of(warped);
      for (int y = 0; y < H; y += o.stride)
        for (int x = 0; x < W; x += o.stride)
          if (consistent.at<std::uint8_t>(y, x)) p.pixels.emplace_back(float(x), float(y));
    }
  }
  std::vector<AlignedPair> pairs;
  for (auto& p : aligned)
    if (p.pixels.size() >= 100) pairs.push_back(std::move(p));
  return pairs;
}

}  // namespace

namespace {

// Minimises f from x0 (Nelder-Mead, standard coefficients).
template <class F>
Params nelder_mead(const F& f, const Params& x0, double step, int iterations) {
  constexpr int k = 6;
  std::array<Params, k + 1> x;
  std::array<double, k + 1> fx;
  x[0] = x0;
  for (int j = 0; j < k; ++j) x[j + 1] = x0, x[j + 1][j] += step;
  for (int j = 0; j <= k; ++j) fx[j] = f(x[j]);
  auto along = [](const Params& c, const Params& from, double t) {
    Params r;
    for (int i = 0; i < k; ++i) r[i] = c[i] + t * (c[i] - from[i]);
    return r;
  };
  for (int it = 0; it < iterations; ++it) {
    std::array<int, k + 1> order;
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int p, int q) { return fx[p] < fx[q]; });
    std::array<Params, k + 1> xs;
    std::array<double, k + 1> fs;
    for (int j = 0; j <= k; ++j) xs[j] = x[order[j]], fs[j] = fx[order[j]];
    x = xs, fx = fs;
    Params c{};
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) c[i] += x[j][i] / k;
    const Params xr = along(c, x[k], 1.0);
    const double fr = f(xr);
    if (fr < fx[0]) {
      const Params xe = along(c, x[k], 2.0);
      const double fe = f(xe);
      if (fe < fr)
        x[k] = xe, fx[k] = fe;
      else
        x[k] = xr, fx[k] = fr;
    } else if (fr < fx[k - 1]) {
      x[k] = xr, fx[k] = fr;
    } else {
      const Params xc = along(c, x[k], -0.5);
      const double fc = f(xc);
      if (fc < fx[k]) {
        x[k] = xc, fx[k] = fc;
      } else {
        for (int j = 1; j <= k; ++j) {
          for (int i = 0; i < k; ++i) x[j][i] = x[0][i] + 0.5 * (x[j][i] - x[0][i]);
          fx[j] = f(x[j]);
        }
      }
    }
  }
  return x[std::min_element(fx.begin(), fx.end()) - fx.begin()];
}

double total_cost(const std::vector<AlignedPair>& pairs, const std::vector<BlurPath>& paths) {
  double r = 0, e = 0;
  for (const auto& p : pairs) {
    const Terms t = terms(p, paths[p.a], paths[p.b]);
    r += t.residual, e += t.energy;
  }
  return e > 0 ? r / e : 0;
}

}  // namespace

BlurPathEstimate estimate_blur_paths(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& edges,
                                     const BlurPathEstimationOptions& o) {
  const int n = static_cast<int>(grey.size());
  std::vector<cv::Mat> img(n);
  for (int i = 0; i < n; ++i) grey[i].convertTo(img[i], CV_32F, 1.0 / 255);
  std::vector<Params> params(n, Params{});
  for (int i = 0; i < n; ++i) {
    // Motion blur weakens the gradients along the motion: start along the weakest direction.
    cv::Mat gx, gy;
    cv::Sobel(img[i], gx, CV_32F, 1, 0, 3, 1.0 / 8);
    cv::Sobel(img[i], gy, CV_32F, 0, 1, 3, 1.0 / 8);
    const double xx = cv::mean(gx.mul(gx))[0], xy = cv::mean(gx.mul(gy))[0], yy = cv::mean(gy.mul(gy))[0];
    const double angle = 0.5 * std::atan2(2 * xy, xx - yy) + M_PI / 2;  // normal of the dominant gradient
    params[i][0] = o.initial_length_px * std::cos(angle);
    params[i][1] = o.initial_length_px * std::sin(angle);
  }
  std::vector<BlurPath> paths(n);
  for (int i = 0; i < n; ++i) paths[i] = path_of(params[i], o.samples);
  std::vector<AlignedPair> pairs = align(img, edges, paths, o);
  BlurPathEstimate out;
  out.cost_start = total_cost(pairs, paths);
  std::vector<std::vector<int>> of_view(n);
  for (int k = 0; k < static_cast<int>(pairs.size()); ++k)
    of_view[pairs[k].a].push_back(k), of_view[pairs[k].b].push_back(k);
  for (int sweep = 0; sweep < o.sweeps; ++sweep) {
    for (int i = 0; i < n; ++i) {
      if (of_view[i].empty()) continue;
      auto cost = [&](const Params& q) {
        const BlurPath pi = path_of(q, o.samples);
        const int m = static_cast<int>(of_view[i].size());
        std::vector<Terms> t(m);
#pragma omp parallel for schedule(dynamic)
        for (int j = 0; j < m; ++j) {
          const AlignedPair& p = pairs[of_view[i][j]];
          t[j] = terms(p, p.a == i ? pi : paths[p.a], p.b == i ? pi : paths[p.b]);
        }
        double r = 0, e = 0;  // summed in a fixed order: the same result on any thread count
        for (const Terms& x : t) r += x.residual, e += x.energy;
        return e > 0 ? r / e : 0.0;
      };
      params[i] = nelder_mead(cost, params[i], o.simplex_step_px, o.simplex_iterations);
      paths[i] = path_of(params[i], o.samples);
    }
    pairs = align(img, edges, paths, o);
    of_view.assign(n, {});
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k)
      of_view[pairs[k].a].push_back(k), of_view[pairs[k].b].push_back(k);
  }
  out.cost_end = total_cost(pairs, paths);
  out.paths = std::move(paths);
  return out;
}

}  // namespace prism3d::sfm
