// The blur model's central promise, end to end through rasterizer, blur model, pose gradients,
// trajectory backward and Adam: with the scene held fixed, a Bézier trajectory started at the
// static reference pose must spread out to the true exposure motion and explain the blur.
// A first-order argument says the spread starts at a saddle (the mean of u − ½ is zero), so this
// also checks that the tiny random init plus Adam escapes it.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/math/trajectory.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/train/adam.hpp"
#include "core/train/blur_model.hpp"
#include "core/train/dataset.hpp"
#include "core/train/init_gaussians.hpp"
#include "core/train/loss.hpp"

namespace prism3d::train {
namespace {

render::Gaussians textured_wall(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::array<std::uint8_t, 3>> rgb;
  for (int i = 0; i < 1500; ++i) {
    pts.emplace_back(1.6 * U(rng), 1.2 * U(rng), 3.0 + 0.3 * U(rng));
    rgb.push_back({static_cast<std::uint8_t>(128 + 127 * U(rng)), static_cast<std::uint8_t>(128 + 127 * U(rng)),
                   static_cast<std::uint8_t>(128 + 127 * U(rng))});
  }
  InitOptions io;
  io.init_opacity = 0.9f;
  io.init_scale = 0.6f;
  return gaussians_from_points(pts, rgb, io);
}

struct Fit {
  double first_loss = 0, last_loss = 0;
  double span_true = 0, span_learned = 0, mid_error = 0;
};

Fit fit_trajectory(int iterations, int straight_warmup) {
  std::mt19937 rng(11);
  const render::Gaussians scene = textured_wall(rng);
  render::Camera K;
  K.width = 64;
  K.height = 48;
  K.fx = K.fy = 60;
  K.cx = 32;
  K.cy = 24;
  const Eigen::Matrix4d T0 = Eigen::Matrix4d::Identity();
  // True motion: sideways + a little roll, curved (Bézier knots with distinct values).
  auto truth = math::make_trajectory("bezier", 4, T0);
  truth->params() = {-0.06, 0.01, 0, 0, 0, -0.01, -0.02, 0.03,  0, 0, 0, 0.0,
                     0.03,  0.02, 0, 0, 0, 0.01,  0.07,  -0.01, 0, 0, 0, 0.02};
  const int n = 9;
  auto rast = render::make_rasterizer(render::Backend::kCpu, 1);
  render::RenderOptions opt;
  opt.sh_degree = 0;
  std::vector<render::Camera> true_cams;
  for (const auto& T : truth->poses(n)) true_cams.push_back(camera_from_c2w(K, T));
  const BlurRender target = render_blurred(*rast, scene, true_cams, opt);

  auto traj = math::make_trajectory("bezier", 9, T0);
  std::mt19937 trng(5);
  traj->init_random(trng, 1e-5);
  AdamConfig ac;
  ac.lr = 2e-3f;
  ac.eps = 1e-15f;
  AdamGroup adam(6, ac);
  adam.resize_rows(traj->num_params() / 6);
  PhotometricLoss loss;
  render::GaussianGrads grads;
  Fit fit;
  for (int it = 0; it < iterations; ++it) {
    std::vector<render::Camera> cams;
    for (const auto& T : traj->poses(n)) cams.push_back(camera_from_c2w(K, T));
    BlurRender fwd = render_blurred(*rast, scene, cams, opt);
    PhotometricLossResult l = loss.compute(fwd.width, fwd.height, fwd.blurred.data(), target.blurred.data());
    if (it == 0) fit.first_loss = l.value;
    fit.last_loss = l.value;
    grads.resize(scene.size());
    grads.set_zero();
    BlurBackward bb = backward_blurred(*rast, scene, cams, opt, fwd, l.d_image, grads, nullptr);
    std::vector<math::Vector6d> deps;
    for (const auto& d : bb.d_pose) deps.push_back(math::world_to_camera_left_to_c2w_right(d));
    std::vector<double> g = traj->backward(math::Trajectory::sample_times(n), deps);
    adam.step(std::span<double>(traj->params()), std::span<const double>(g));
    if (it < straight_warmup) traj->project_to_straight_motion();
  }
  auto centre = [](const Eigen::Matrix4d& T) -> Eigen::Vector3d { return T.block<3, 1>(0, 3); };
  fit.span_true = (centre(truth->pose(1)) - centre(truth->pose(0))).norm();
  fit.span_learned = (centre(traj->pose(1)) - centre(traj->pose(0))).norm();
  fit.mid_error = (centre(traj->pose(0.5)) - centre(truth->pose(0.5))).norm();
  return fit;
}

TEST(TrajectoryRecovery, BezierSpreadsToExplainTheBlurOfAFixedScene) {
  const Fit f = fit_trajectory(200, 80);
  std::printf("[traj-recovery] loss %.4f -> %.4f, span true %.4f learned %.4f, mid error %.4f\n", f.first_loss,
              f.last_loss, f.span_true, f.span_learned, f.mid_error);
  EXPECT_LT(f.last_loss, 0.35 * f.first_loss);
  EXPECT_GT(f.span_learned, 0.6 * f.span_true);
  EXPECT_LT(f.span_learned, 1.4 * f.span_true);
  // The mid-exposure pose is what the deblurred image is rendered at: without the straight
  // warm-up this curve folds and u = ½ lands 0.26 spans off centre (measured).
  EXPECT_LT(f.mid_error, 0.1 * f.span_true);
}

}  // namespace
}  // namespace prism3d::train
