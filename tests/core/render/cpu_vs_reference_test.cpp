// The fast CPU rasterizer against the double reference on random scenes with the hard cases
// (behind the camera, near plane, image border, tiny, huge, alpha clamp, colour clamp), both
// SIMD kernels, several SH degrees, image sizes that are and are not multiples of the tile.
#include <gtest/gtest.h>

#include <cstdio>
#include <tuple>

#include "core/render/cpu/cpu_rasterizer.hpp"
#include "core/render/reference/reference_rasterizer.hpp"
#include "tests/core/render/render_test_util.hpp"

namespace prism3d::render {
namespace {

struct Case {
  int n, width, height, degree;
  CpuIsa isa;
};

class CpuVsReference : public ::testing::TestWithParam<std::tuple<int, int, CpuIsa>> {};

double max_depth_err(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(double(a[i]) - b[i]) / std::max(1.0, std::abs(double(b[i]))));
  return m;
}

TEST_P(CpuVsReference, ForwardAndGradientsMatch) {
  const auto [n, degree, isa] = GetParam();
  if (isa == CpuIsa::kAvx512 && !cpu_has_avx512()) GTEST_SKIP() << "no AVX-512 here";
  std::mt19937 rng(1000 + n * 7 + degree);
  const test::HardCase hc = test::hard_case(rng, n, degree);
  const int w = hc.w, h = hc.h;
  const Camera& cam = hc.cam;
  const Gaussians& g = hc.g;
  const RenderOptions& opt = hc.opt;
  ReferenceRasterizer ref;
  CpuRasterizer fast(2, isa);
  const Render rr = ref.forward(g, cam, opt);
  const Render rf = fast.forward(g, cam, opt);
  const double e_col = test::max_abs_diff(rf.color, rr.color);
  const double e_alpha = test::max_abs_diff(rf.alpha, rr.alpha);
  const double e_depth = max_depth_err(rf.depth, rr.depth);
  EXPECT_LE(e_col, 1e-4);
  EXPECT_LE(e_alpha, 1e-4);
  EXPECT_LE(e_depth, 1e-4);

  const test::Upstream up = test::random_upstream(rng, w, h);
  GaussianGrads gr, gf;
  gr.resize(n), gf.resize(n);
  gr.set_zero(), gf.set_zero();
  ScreenStats sr, sf;
  const BackwardResult br = ref.backward(g, cam, opt, rr, up.in(), gr, &sr);
  const BackwardResult bf = fast.backward(g, cam, opt, rf, up.in(), gf, &sf);
  const std::pair<const char*, std::vector<float> Gaussians::*> groups[] = {
      {"means", &Gaussians::means},
      {"quats", &Gaussians::quats},
      {"log_scales", &Gaussians::log_scales},
      {"opacity_logits", &Gaussians::opacity_logits},
      {"sh0", &Gaussians::sh0},
      {"sh_rest", &Gaussians::sh_rest}};
  double worst = 0;
  for (const auto& [name, member] : groups) {
    const double e = test::rel_err(gf.*member, gr.*member);
    worst = std::max(worst, e);
    EXPECT_LE(e, 1e-3) << name;
  }
  const std::vector<float> bgf(bf.d_background.data(), bf.d_background.data() + 3);
  const std::vector<float> bgr(br.d_background.data(), br.d_background.data() + 3);
  const double e_bg = test::rel_err(bgf, bgr);
  std::vector<float> pf(6), pr(6);
  for (int k = 0; k < 6; ++k) pf[k] = float(bf.d_pose[k]), pr[k] = float(br.d_pose[k]);
  const double e_pose = test::rel_err(pf, pr);
  EXPECT_LE(e_bg, 1e-3);
  EXPECT_LE(e_pose, 1e-3);
  EXPECT_EQ(sf.visible_count, sr.visible_count);
  EXPECT_EQ(sf.max_radius, sr.max_radius);
  const double e_stats = test::rel_err(sf.mean2d_grad_norm, sr.mean2d_grad_norm);
  EXPECT_LE(e_stats, 1e-3);
  std::printf(
      "  n=%d deg=%d %s: fwd col %.2g alpha %.2g depth %.2g | grads worst %.2g bg %.2g "
      "pose %.2g stats %.2g\n",
      n, degree, isa == CpuIsa::kAvx512 ? "avx512" : "avx2", e_col, e_alpha, e_depth, worst, e_bg, e_pose, e_stats);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CpuVsReference,
                         ::testing::Combine(::testing::Values(51, 200, 499), ::testing::Values(0, 1, 3),
                                            ::testing::Values(CpuIsa::kAvx2, CpuIsa::kAvx512)));

// The trainer passes only dL/dcolor (no alpha or depth gradient), which takes the kernels'
// colour-only path; it must agree with the reference as the full path does.
TEST(CpuVsReferenceColourOnly, GradientsMatch) {
  for (CpuIsa isa : {CpuIsa::kAvx2, CpuIsa::kAvx512}) {
    if (isa == CpuIsa::kAvx512 && !cpu_has_avx512()) continue;
    std::mt19937 rng(77);
    const Camera cam = test::make_camera(64, 48, 55, {0.02, -0.1, 0.03}, {-0.1, 0.1, 0.2});
    const Gaussians g = test::random_scene(rng, cam, 300);
    RenderOptions opt;
    opt.background = Eigen::Vector3f(0.2f, 0.4f, 0.7f);
    ReferenceRasterizer ref;
    CpuRasterizer fast(2, isa);
    const Render rr = ref.forward(g, cam, opt);
    const Render rf = fast.forward(g, cam, opt);
    const test::Upstream up = test::random_upstream(rng, cam.width, cam.height);
    const RenderGradIn in{up.d_color.data(), nullptr, nullptr};
    GaussianGrads gr, gf;
    gr.resize(g.size()), gf.resize(g.size());
    gr.set_zero(), gf.set_zero();
    const BackwardResult br = ref.backward(g, cam, opt, rr, in, gr);
    const BackwardResult bf = fast.backward(g, cam, opt, rf, in, gf);
    for (auto member : {&Gaussians::means, &Gaussians::quats, &Gaussians::log_scales, &Gaussians::opacity_logits,
                        &Gaussians::sh0, &Gaussians::sh_rest})
      EXPECT_LE(test::rel_err(gf.*member, gr.*member), 1e-3);
    std::vector<float> pf(6), pr(6);
    for (int k = 0; k < 6; ++k) pf[k] = float(bf.d_pose[k]), pr[k] = float(br.d_pose[k]);
    EXPECT_LE(test::rel_err(pf, pr), 1e-3);
    const std::vector<float> bgf(bf.d_background.data(), bf.d_background.data() + 3);
    const std::vector<float> bgr(br.d_background.data(), br.d_background.data() + 3);
    EXPECT_LE(test::rel_err(bgf, bgr), 1e-3);
  }
}

Gaussians determinism_scene(Camera& cam) {
  std::mt19937 rng(42);
  cam = test::make_camera(96, 72, 80, {0.02, -0.05, 0.01}, {0.0, 0.1, 0.2});
  return test::random_scene(rng, cam, 800);
}

TEST(CpuRasterizerDeterminism, RepeatableAndThreadCountIndependent) {
  Camera cam;
  const Gaussians g = determinism_scene(cam);
  RenderOptions opt;
  opt.background = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  std::mt19937 rng(5);
  const test::Upstream up = test::random_upstream(rng, cam.width, cam.height);
  struct Out {
    Render r;
    GaussianGrads g;
    BackwardResult b;
  };
  auto run = [&](int threads) {
    CpuRasterizer fast(threads);
    Out o;
    o.r = fast.forward(g, cam, opt);
    o.g.resize(g.size());
    o.g.set_zero();
    o.b = fast.backward(g, cam, opt, o.r, up.in(), o.g);
    return o;
  };
  const Out a = run(2), b = run(2), c = run(1), d = run(3);
  for (const Out* o : {&b, &c, &d}) {
    EXPECT_EQ(o->r.color, a.r.color);
    EXPECT_EQ(o->r.alpha, a.r.alpha);
    EXPECT_EQ(o->r.depth, a.r.depth);
    EXPECT_EQ(o->g.means, a.g.means);
    EXPECT_EQ(o->g.quats, a.g.quats);
    EXPECT_EQ(o->g.log_scales, a.g.log_scales);
    EXPECT_EQ(o->g.opacity_logits, a.g.opacity_logits);
    EXPECT_EQ(o->g.sh0, a.g.sh0);
    EXPECT_EQ(o->g.sh_rest, a.g.sh_rest);
    EXPECT_EQ(o->b.d_pose, a.b.d_pose);
    EXPECT_EQ(o->b.d_background, a.b.d_background);
  }
}

TEST(CpuRasterizer, ForwardBatchEqualsSeparateForwards) {
  Camera cam;
  const Gaussians g = determinism_scene(cam);
  RenderOptions opt;
  std::vector<Camera> cams;
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix<double, 6, 1> d;
    d << 0.01 * k, -0.005 * k, 0.002 * k, 0.003 * k, -0.002 * k, 0.001 * k;
    cams.push_back(test::perturb_left(cam, d));
  }
  CpuRasterizer fast(2);
  const std::vector<Render> batch = fast.forward_batch(g, cams, opt);
  ASSERT_EQ(batch.size(), cams.size());
  for (std::size_t k = 0; k < cams.size(); ++k) {
    const Render one = fast.forward(g, cams[k], opt);
    EXPECT_EQ(batch[k].color, one.color);
    EXPECT_EQ(batch[k].alpha, one.alpha);
    EXPECT_EQ(batch[k].depth, one.depth);
  }
}

}  // namespace
}  // namespace prism3d::render
