// A tiny end-to-end PRISM3D run (the CI check): blurry images of a known scene, made by
// averaging sharp renders along a different straight motion per view, are trained with the
// default method (Bézier trajectories, MCMC, blur model); the render at mid-exposure must be
// closer to the true sharp image than the blurry input is, by a clear margin.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/eval/image_metrics.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/train/dataset.hpp"
#include "core/train/init_gaussians.hpp"
#include "core/train/training_session.hpp"
#include "session_test_util.hpp"

namespace prism3d::train {
namespace {

struct BlurScene {
  TrainDataset dataset;
  std::vector<io::Image> sharp;  // mid-exposure truth per view
};

BlurScene make_scene() {
  constexpr int kW = 64, kH = 48, kViews = 5, kSub = 9;
  BlurScene s;
  TrainDataset& ds = s.dataset;
  ds.camera.width = kW;
  ds.camera.height = kH;
  ds.camera.fx = ds.camera.fy = 56;
  ds.camera.cx = kW / 2.0;
  ds.camera.cy = kH / 2.0;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  const fixtures::RandomPoints cloud = fixtures::random_points(rng, 600, 1.5, 1.1, 3.5, 0.4, 125);
  std::vector<Eigen::Vector3d> pts = cloud.points;
  const std::vector<std::array<std::uint8_t, 3>> rgb = cloud.colours;
  const render::Gaussians truth = gaussians_from_points(pts, rgb, {0.9f, 0.5f});
  auto rast = render::make_rasterizer(render::Backend::kCpu, 1);
  for (int v = 0; v < kViews; ++v) {
    TrainView tv;
    tv.name = "v" + std::to_string(v) + ".png";
    tv.T_wc_init.block<3, 1>(0, 3) = Eigen::Vector3d(0.12 * (v - 2), 0.05 * (v % 2), 0.0);
    const double angle = 0.7 * v;  // a different blur direction per view
    const Eigen::Vector3d dir(std::cos(angle), std::sin(angle), 0.0);
    tv.image.width = kW;
    tv.image.height = kH;
    tv.image.data.assign(static_cast<size_t>(kW) * kH * 3, 0.0f);
    for (int k = 0; k < kSub; ++k) {
      Eigen::Matrix4d T = tv.T_wc_init;
      T.block<3, 1>(0, 3) += 0.45 * (k / (kSub - 1.0) - 0.5) * dir;  // ±3.6 px at the wall
      render::Render r = rast->forward(truth, camera_from_c2w(ds.camera, T), {});
      for (size_t i = 0; i < r.color.size(); ++i) tv.image.data[i] += r.color[i] / kSub;
    }
    io::Image sharp;
    sharp.width = kW;
    sharp.height = kH;
    sharp.data = rast->forward(truth, camera_from_c2w(ds.camera, tv.T_wc_init), {}).color;
    s.sharp.push_back(std::move(sharp));
    ds.views.push_back(std::move(tv));
  }
  // The oracle initialiser: the true surface points and colours, positions slightly perturbed.
  for (auto& p : pts) p += Eigen::Vector3d(0.01 * U(rng), 0.01 * U(rng), 0.01 * U(rng));
  ds.points = pts;
  ds.colors = rgb;
  ds.init_method = "test";
  return s;
}

TEST(EndToEnd, DeblurredMidExposureBeatsTheBlurryInput) {
  BlurScene scene = make_scene();
  TrainConfig c;
  c.iterations = 500;
  c.virtual_views = 7;
  c.threads = 1;
  c.seed = 2;
  c.cap_max = 1500;
  c.sh_degree = 0;
  c.bg = train::BackgroundMode::kBlack;  // the truth is rendered over black
  c.pose_lr = 2e-3;
  TrainingSession session(c, scene.dataset);
  for (int i = 0; i < c.iterations; ++i) session.run_iteration();
  double deblur = 0, input = 0;
  const int n = static_cast<int>(scene.sharp.size());
  for (int k = 0; k < n; ++k) {
    render::RenderOptions opt;
    opt.sh_degree = 0;
    render::Render r = session.rasterizer().forward(session.gaussians(), session.view_camera(k, 0.5), opt);
    const auto& gt = scene.sharp[k];
    deblur += eval::psnr(gt.width, gt.height, r.color.data(), gt.data.data()) / n;
    input += eval::psnr(gt.width, gt.height, scene.dataset.views[k].image.data.data(), gt.data.data()) / n;
  }
  std::printf("[e2e] deblur %.2f dB vs blurry input %.2f dB\n", deblur, input);
  EXPECT_GT(deblur, input + 1.5);
}

}  // namespace
}  // namespace prism3d::train
