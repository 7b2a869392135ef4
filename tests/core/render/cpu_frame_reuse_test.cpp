// The fast rasterizer recycles its per-view buffers (frames, binning scratch, gradient slots):
// a view rendered after others of different sizes and scenes must equal a fresh instance's.
#include <gtest/gtest.h>

#include <random>

#include "core/render/cpu/cpu_rasterizer.hpp"
#include "tests/core/render/render_test_util.hpp"

namespace prism3d::render {
namespace {

struct Result {
  Render r;
  GaussianGrads g;
  BackwardResult b;
};

Result render_and_backward(CpuRasterizer& rast, const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  std::mt19937 rng(11);
  const test::Upstream up = test::random_upstream(rng, cam.width, cam.height);
  Result o;
  o.r = rast.forward(g, cam, opt);
  o.g.resize(g.size());
  o.g.set_zero();
  o.b = rast.backward(g, cam, opt, o.r, up.in(), o.g);
  return o;
}

TEST(CpuRasterizerReuse, RecycledFramesMatchAFreshInstance) {
  std::mt19937 rng(3);
  const Camera cam = test::make_camera(80, 56, 70, {0.03, 0.02, -0.01}, {0.1, 0.0, 0.1});
  const Camera big = test::make_camera(150, 110, 120, {-0.02, 0.04, 0.0}, {0.0, -0.1, 0.3});
  const Gaussians g = test::random_scene(rng, cam, 600);
  const Gaussians other = test::random_scene(rng, big, 1500);
  RenderOptions opt;
  opt.background = Eigen::Vector3f(0.3f, 0.1f, 0.2f);
  for (int threads : {1, 2}) {
    CpuRasterizer fresh(threads);
    const Result want = render_and_backward(fresh, g, cam, opt);
    CpuRasterizer warm(threads);
    // Larger and smaller views first, so every recycled buffer has stale content and a
    // different size; the frame of each is released before the next forward.
    (void)render_and_backward(warm, other, big, opt);
    (void)render_and_backward(warm, g, big, opt);
    (void)render_and_backward(warm, other, cam, opt);
    const Result got = render_and_backward(warm, g, cam, opt);
    EXPECT_EQ(got.r.color, want.r.color) << threads;
    EXPECT_EQ(got.r.depth, want.r.depth) << threads;
    EXPECT_EQ(got.g.means, want.g.means) << threads;
    EXPECT_EQ(got.g.quats, want.g.quats) << threads;
    EXPECT_EQ(got.g.log_scales, want.g.log_scales) << threads;
    EXPECT_EQ(got.g.opacity_logits, want.g.opacity_logits) << threads;
    EXPECT_EQ(got.g.sh_rest, want.g.sh_rest) << threads;
    EXPECT_EQ(got.b.d_pose, want.b.d_pose) << threads;
    EXPECT_EQ(got.b.d_background, want.b.d_background) << threads;
  }
}

}  // namespace
}  // namespace prism3d::render
