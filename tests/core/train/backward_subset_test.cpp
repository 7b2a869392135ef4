// The stratified backward subset (docs/method.md#backward-subset): its weights are an unbiased
// estimate of "every view", and backward_blurred with weights is exactly the weighted sum of the
// per-view backward passes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numeric>
#include <random>

#include "core/render/rasterizer_factory.hpp"
#include "core/train/blur_model.hpp"
#include "core/train/dataset.hpp"
#include "core/train/init_gaussians.hpp"
#include "session_test_util.hpp"

namespace prism3d::train {
namespace {

TEST(BackwardSubset, WeightsDrawOneViewPerRunWeightedByItsLength) {
  for (int n : {1, 5, 9, 15, 16}) {
    for (int k : {0, 1, 3, 5, 15, 20}) {
      std::mt19937 rng(n * 31 + k);
      const auto w = stratified_view_weights(n, k, [&](int m) { return int(rng() % unsigned(m)); });
      ASSERT_EQ(int(w.size()), n);
      if (k <= 0 || k >= n) {
        for (float x : w) EXPECT_EQ(x, 1.0f);
        continue;
      }
      EXPECT_EQ(std::count_if(w.begin(), w.end(), [](float x) { return x != 0.0f; }), k) << n << " " << k;
      EXPECT_FLOAT_EQ(std::accumulate(w.begin(), w.end(), 0.0f), float(n)) << n << " " << k;
      // One nonzero per run [n r / k, n (r + 1) / k), equal to the run's length.
      for (int r = 0; r < k; ++r) {
        const int b = n * r / k, e = n * (r + 1) / k;
        int hits = 0;
        for (int i = b; i < e; ++i)
          if (w[i] != 0.0f) {
            ++hits;
            EXPECT_EQ(w[i], float(e - b));
          }
        EXPECT_EQ(hits, 1);
      }
    }
  }
}

TEST(BackwardSubset, ExpectedWeightOfEveryViewIsOne) {
  // Enumerate every draw of 5 of 15 (3^5 equally likely outcomes): the mean weight of each view
  // must be exactly 1, i.e. the weighted sum of view gradients is unbiased.
  const int n = 15, k = 5;
  std::vector<double> mean(n, 0.0);
  int outcomes = 0;
  for (int code = 0; code < 243; ++code) {
    int c = code;
    const auto w = stratified_view_weights(n, k, [&](int m) {
      const int d = c % m;
      c /= m;
      return d;
    });
    for (int i = 0; i < n; ++i) mean[i] += w[i];
    ++outcomes;
  }
  for (int i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(mean[i] / outcomes, 1.0) << "view " << i;
}

struct BlurFixture {
  render::Gaussians scene;
  render::Camera K;
  std::vector<render::Camera> cams;
};

BlurFixture make_fixture() {
  BlurFixture s;
  std::mt19937 rng(3);
  const fixtures::RandomPoints cloud = fixtures::random_points(rng, 400, 1.2, 0.9, 3.0, 0.3, 120);
  InitOptions io;
  io.init_opacity = 0.8f;
  io.init_scale = 0.5f;
  s.scene = gaussians_from_points(cloud.points, cloud.colours, io);
  s.K.width = 48, s.K.height = 32, s.K.fx = s.K.fy = 45, s.K.cx = 24, s.K.cy = 16;
  for (int v = 0; v < 6; ++v) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 3) = 0.01 * v;
    T.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.004 * v, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.cams.push_back(camera_from_c2w(s.K, T));
  }
  return s;
}

TEST(BackwardSubset, WeightedBackwardIsTheWeightedSumOfViewBackwards) {
  const BlurFixture s = make_fixture();
  auto rast = render::make_rasterizer(render::Backend::kCpu, 1);
  render::RenderOptions opt;
  opt.sh_degree = 1;
  const BlurRender fwd = render_blurred(*rast, s.scene, s.cams, opt);
  std::vector<float> d_blur(fwd.blurred.size());
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> G(-1, 1);
  for (float& x : d_blur) x = G(rng);
  const std::vector<float> weights = {0.f, 2.f, 0.f, 3.f, 1.f, 0.f};

  render::GaussianGrads sub;
  sub.resize(s.scene.size());
  sub.set_zero();
  const BlurBackward bs = backward_blurred(*rast, s.scene, s.cams, opt, fwd, d_blur, sub, nullptr, {}, weights);

  // The same by hand: each view alone, with its image gradient scaled by its weight.
  render::GaussianGrads ref;
  ref.resize(s.scene.size());
  ref.set_zero();
  const float inv_n = 1.0f / float(s.cams.size());
  for (size_t k = 0; k < s.cams.size(); ++k) {
    if (weights[k] == 0.f) {
      EXPECT_EQ(bs.d_pose[k].norm(), 0.0) << "view " << k;
      continue;
    }
    std::vector<float> dv(d_blur.size());
    for (size_t i = 0; i < dv.size(); ++i) dv[i] = weights[k] * (d_blur[i] * inv_n);
    render::RenderGradIn in;
    in.d_color = dv.data();
    const auto r = rast->backward(s.scene, s.cams[k], opt, fwd.views[k], in, ref, nullptr);
    EXPECT_EQ((bs.d_pose[k] - r.d_pose).norm(), 0.0) << "view " << k;
  }
  ASSERT_EQ(sub.means.size(), ref.means.size());
  for (size_t i = 0; i < ref.means.size(); ++i) ASSERT_EQ(sub.means[i], ref.means[i]) << i;
  for (size_t i = 0; i < ref.opacity_logits.size(); ++i) ASSERT_EQ(sub.opacity_logits[i], ref.opacity_logits[i]) << i;
  for (size_t i = 0; i < ref.sh0.size(); ++i) ASSERT_EQ(sub.sh0[i], ref.sh0[i]) << i;

  // All-ones weights are the plain backward, bit for bit.
  render::GaussianGrads plain, ones;
  plain.resize(s.scene.size()), ones.resize(s.scene.size());
  plain.set_zero(), ones.set_zero();
  const BlurBackward bp = backward_blurred(*rast, s.scene, s.cams, opt, fwd, d_blur, plain, nullptr);
  const std::vector<float> one(s.cams.size(), 1.0f);
  const BlurBackward bo = backward_blurred(*rast, s.scene, s.cams, opt, fwd, d_blur, ones, nullptr, {}, one);
  for (size_t k = 0; k < s.cams.size(); ++k) EXPECT_EQ((bp.d_pose[k] - bo.d_pose[k]).norm(), 0.0);
  for (size_t i = 0; i < plain.means.size(); ++i) ASSERT_EQ(plain.means[i], ones.means[i]) << i;
  // And the subset really moved something: its gradient differs from the full one.
  double diff = 0;
  for (size_t i = 0; i < plain.means.size(); ++i) diff += std::abs(plain.means[i] - sub.means[i]);
  EXPECT_GT(diff, 0.0);
}

}  // namespace
}  // namespace prism3d::train
