#include "core/train/init_gaussians.hpp"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <stdexcept>

namespace prism3d::train {

namespace {

struct CloudAdaptor {
  std::span<const Eigen::Vector3d> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class Bbox>
  bool kdtree_get_bbox(Bbox&) const {
    return false;
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::size_t>;

const double kMinDist2 = 1e-7;

}  // namespace

std::vector<float> knn3_rms_distance(std::span<const Eigen::Vector3d> points) {
  const std::size_t n = points.size();
  std::vector<float> out(n, static_cast<float>(std::sqrt(kMinDist2)));
  if (n < 2) return out;
  CloudAdaptor adaptor{points};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  const std::size_t k = std::min<std::size_t>(4, n);  // the query point itself + 3 neighbours
#pragma omp parallel for schedule(static) if (n > 4096)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    std::size_t idx[4];
    double d2[4];
    const std::size_t found = tree.knnSearch(points[i].data(), k, idx, d2);
    // Results are sorted by distance; the first is the point itself (or a duplicate of it at
    // distance 0, which is equivalent).
    double sum = 0.0;
    for (std::size_t j = 1; j < found; ++j) sum += d2[j];
    const double mean = found > 1 ? sum / double(found - 1) : kMinDist2;
    out[i] = static_cast<float>(std::sqrt(std::max(mean, kMinDist2)));
  }
  return out;
}

render::Gaussians gaussians_from_points(std::span<const Eigen::Vector3d> points,
                                        std::span<const std::array<std::uint8_t, 3>> rgb, const InitOptions& options) {
  if (rgb.size() != points.size())
    throw std::invalid_argument("gaussians_from_points: points and colours differ in length");
  if (!(options.init_opacity > 0.0f && options.init_opacity < 1.0f) || !(options.init_scale > 0.0f))
    throw std::invalid_argument("gaussians_from_points: opacity must be in (0,1), scale > 0");
  const std::size_t n = points.size();
  render::Gaussians g;
  g.resize(n);
  g.set_zero();
  const auto dist = knn3_rms_distance(points);
  const float opacity_logit = std::log(options.init_opacity / (1.0f - options.init_opacity));
  for (std::size_t i = 0; i < n; ++i) {
    const float log_s = std::log(options.init_scale * dist[i]);
    for (int a = 0; a < 3; ++a) {
      g.means[i * 3 + a] = static_cast<float>(points[i][a]);
      g.log_scales[i * 3 + a] = log_s;
      g.sh0[i * 3 + a] = static_cast<float>((rgb[i][a] / 255.0 - 0.5) / kShC0);
    }
    g.quats[i * 4] = 1.0f;
    g.opacity_logits[i] = opacity_logit;
  }
  return g;
}

void top_up_points(std::vector<Eigen::Vector3d>& points, std::vector<std::array<std::uint8_t, 3>>& rgb,
                   std::size_t min_count, Rng& rng) {
  const std::size_t n = points.size();
  if (n == 0 || n >= min_count) return;
  const std::vector<float> spacing = knn3_rms_distance(points);
  points.reserve(min_count);
  rgb.reserve(min_count);
  while (points.size() < min_count) {
    const std::size_t k = rng.next_u64() % n;
    const double s = spacing[k];
    const Eigen::Vector3d offset(rng.normal(), rng.normal(), rng.normal());
    points.push_back(points[k] + s * offset);
    rgb.push_back(rgb[k]);
  }
}

render::Gaussians random_gaussians(std::size_t count, const Eigen::Vector3d& centre, double extent, Rng& rng,
                                   const InitOptions& options) {
  std::vector<Eigen::Vector3d> pts(count);
  std::vector<std::array<std::uint8_t, 3>> rgb(count);
  for (std::size_t i = 0; i < count; ++i) {
    for (int a = 0; a < 3; ++a) pts[i][a] = centre[a] + extent * (2.0 * rng.uniform() - 1.0);
    for (int a = 0; a < 3; ++a)
      rgb[i][a] = static_cast<std::uint8_t>(std::min(255.0, std::floor(rng.uniform() * 256.0)));
  }
  return gaussians_from_points(pts, rgb, options);
}

double scene_scale(std::span<const Eigen::Vector3d> camera_centres) {
  if (camera_centres.empty()) return 1.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : camera_centres) mean += c;
  mean /= double(camera_centres.size());
  double r = 0.0;
  for (const auto& c : camera_centres) r = std::max(r, (c - mean).norm());
  return 1.1 * r;
}

double scene_scale(std::span<const render::Camera> cameras) {
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(cameras.size());
  for (const auto& c : cameras) centres.push_back(c.center());
  return scene_scale(std::span<const Eigen::Vector3d>(centres));
}

}  // namespace prism3d::train
