#pragma once
// A tiny synthetic blurry dataset with a known answer, built in memory: random Gaussians in
// front of a few cameras, blurred by averaging renders along a short sideways motion.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>
#include <cmath>
#include <random>

#include "core/render/rasterizer_factory.hpp"
#include "core/train/dataset.hpp"
#include "core/train/init_gaussians.hpp"

namespace prism3d::train::fixtures {

struct RandomPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint8_t, 3>> colours;
};

// n points uniform in [-sx, sx] x [-sy, sy] x [z - dz, z + dz], each colour channel uniform in
// 128 +- amplitude; the draws are those of the scenes' own loops, in the same order.
inline RandomPoints random_points(std::mt19937& rng, int n, double sx, double sy, double z, double dz,
                                  double amplitude) {
  std::uniform_real_distribution<double> U(-1, 1);
  RandomPoints out;
  for (int i = 0; i < n; ++i) {
    out.points.emplace_back(sx * U(rng), sy * U(rng), z + dz * U(rng));
    out.colours.push_back({static_cast<std::uint8_t>(128 + amplitude * U(rng)),
                           static_cast<std::uint8_t>(128 + amplitude * U(rng)),
                           static_cast<std::uint8_t>(128 + amplitude * U(rng))});
  }
  return out;
}

inline TrainDataset make_tiny_dataset(int views = 3, int width = 48, int height = 32) {
  TrainDataset ds;
  ds.camera.width = width;
  ds.camera.height = height;
  ds.camera.fx = ds.camera.fy = 40;
  ds.camera.cx = width / 2.0;
  ds.camera.cy = height / 2.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 150; ++i) {
    ds.points.emplace_back(1.2 * U(rng), 0.8 * U(rng), 4 + 0.5 * U(rng));
    ds.colors.push_back({static_cast<std::uint8_t>(128 + 120 * U(rng)), static_cast<std::uint8_t>(128 + 120 * U(rng)),
                         static_cast<std::uint8_t>(128 + 120 * U(rng))});
  }
  render::Gaussians truth = gaussians_from_points(ds.points, ds.colors, {0.8f, 0.6f});
  auto rast = render::make_rasterizer(render::Backend::kCpu, 1);
  for (int v = 0; v < views; ++v) {
    TrainView tv;
    tv.name = "v" + std::to_string(v) + ".png";
    tv.T_wc_init.block<3, 1>(0, 3) = Eigen::Vector3d(0.15 * v, 0.0, 0.0);
    tv.image.width = width;
    tv.image.height = height;
    tv.image.data.assign(static_cast<size_t>(width) * height * 3, 0.0f);
    const int sub = 5;
    for (int s = 0; s < sub; ++s) {
      Eigen::Matrix4d T = tv.T_wc_init;
      T(0, 3) += 0.04 * (s - (sub - 1) / 2.0);
      render::Render r = rast->forward(truth, camera_from_c2w(ds.camera, T), {});
      for (size_t i = 0; i < r.color.size(); ++i) tv.image.data[i] += r.color[i] / sub;
    }
    ds.views.push_back(std::move(tv));
  }
  // The initialiser's points are the truth, slightly perturbed.
  for (auto& p : ds.points) p += Eigen::Vector3d(0.02 * U(rng), 0.02 * U(rng), 0.02 * U(rng));
  ds.init_method = "test";
  return ds;
}

inline TrainConfig tiny_config() {
  TrainConfig c;
  c.iterations = 60;
  c.virtual_views = 3;
  c.control_points = 3;
  c.threads = 1;
  c.seed = 3;
  c.cap_max = 400;
  c.bg = BackgroundMode::kBlack;  // the synthetic truth is rendered over black
  return c;
}

}  // namespace prism3d::train::fixtures
