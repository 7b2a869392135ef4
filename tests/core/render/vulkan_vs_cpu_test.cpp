// The Vulkan rasterizer against the fast CPU one on the hard-case scenes of the CPU tests
// (behind the camera, near plane, image border, tiny, huge, alpha clamp, colour clamp), SH
// degrees 0-3, image sizes that are and are not multiples of the tile, 1 and 15 virtual views.
// They run on whatever device Device::shared() picks (lavapipe in CI) and skip, saying why,
// where the build has no Vulkan or no usable device exists (PRISM3D_REQUIRE_VULKAN=1: fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

#include "core/render/cpu/cpu_rasterizer.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/render/splat_math.hpp"
#include "tests/core/render/render_test_util.hpp"
#ifdef PRISM3D_HAVE_VULKAN
#include "core/render/vulkan/vulkan_device.hpp"
#include "core/render/vulkan/vulkan_rasterizer.hpp"
#endif

namespace prism3d::render {
namespace {

// The Vulkan rasterizer, or the reason there is none.
std::unique_ptr<Rasterizer> vulkan_or_skip_reason(std::string& why) {
#ifdef PRISM3D_HAVE_VULKAN
  try {
    return std::make_unique<vulkan::VulkanRasterizer>();
  } catch (const Error& e) {
    why = e.what();
  }
#else
  why = "this build has no Vulkan backend";
#endif
  return nullptr;
}

#define VULKAN_OR_SKIP(var)                                                         \
  std::string why_##var;                                                            \
  auto var = vulkan_or_skip_reason(why_##var);                                      \
  if (!var) {                                                                       \
    const char* req = std::getenv("PRISM3D_REQUIRE_VULKAN");                        \
    if (req && std::string(req) == "1") FAIL() << "Vulkan required: " << why_##var; \
    GTEST_SKIP() << "no Vulkan backend here: " << why_##var;                        \
  }

// Where the compositing rule is discontinuous within float rounding in this view: pixels where
// some Gaussian's alpha is within 2e-4 (relative) of the 1/255 cut, or the transmittance after
// it within 2e-4 of the 1e-4 stop (found in double, as the reference composites). Two float
// implementations may decide those either way and both be right up to rounding: the comparisons
// leave out such pixels and Gaussians, and the tests bound how many there are.
struct Ties {
  std::vector<char> pixel, gaussian;
  int pixels = 0, gaussians = 0;
};
Ties threshold_ties(const Gaussians& g, const Camera& camera, const RenderOptions& opt) {
  const auto cam = splat::cast_camera<double>(camera);
  std::vector<splat::Projection<double>> proj(g.size());
  std::vector<int> order;
  for (std::size_t i = 0; i < g.size(); ++i) {
    proj[i] = splat::project<double>(g, i, cam, opt.near_plane, opt.far_plane, opt.eps2d);
    if (proj[i].visible) order.push_back(int(i));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return proj[a].p.z() < proj[b].p.z(); });
  Ties t;
  t.pixel.assign(std::size_t(camera.width) * camera.height, 0);
  t.gaussian.assign(g.size(), 0);
  auto near = [](double v, double cut) { return std::abs(v / cut - 1.0) < 2e-4; };
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      double T = 1;
      const int tx = x / splat::kTile, ty = y / splat::kTile;
      for (int id : order) {
        const auto& p = proj[id];
        if (tx < p.tile_min[0] || tx >= p.tile_max[0] || ty < p.tile_min[1] || ty >= p.tile_max[1]) continue;
        const double dx = p.mean2d[0] - (x + 0.5), dy = p.mean2d[1] - (y + 0.5);
        const double sigma = 0.5 * (p.conic[0] * dx * dx + p.conic[2] * dy * dy) + p.conic[1] * dx * dy;
        if (sigma < 0) continue;
        const double alpha = std::min(splat::kMaxAlpha, p.opacity * std::exp(-sigma));
        const double tn = T * (1 - alpha);
        const bool tie =
            near(alpha, splat::kMinAlpha) || (alpha >= splat::kMinAlpha && near(tn, splat::kTransmittanceStop));
        if (tie) {
          t.pixel[std::size_t(y) * camera.width + x] = 1;
          t.gaussian[id] = 1;
        }
        if (alpha < splat::kMinAlpha) continue;
        if (tn <= splat::kTransmittanceStop) break;
        T = tn;
      }
    }
  for (char c : t.pixel) t.pixels += c;
  for (char c : t.gaussian) t.gaussians += c;
  return t;
}

// The images without the pixels at a tie; a tie's Gaussians' gradient entries set to zero in both.
std::vector<float> without(const std::vector<float>& img, const std::vector<char>& tie_pixel, int channels) {
  std::vector<float> out = img;
  for (std::size_t p = 0; p < tie_pixel.size(); ++p)
    if (tie_pixel[p])
      for (int c = 0; c < channels; ++c) out[channels * p + c] = 0.f;
  return out;
}
void drop_ties(GaussianGrads& gr, const std::vector<char>& tie_gaussian) {
  for (std::size_t i = 0; i < tie_gaussian.size(); ++i) {
    if (!tie_gaussian[i]) continue;
    for (auto* v : {&gr.means, &gr.quats, &gr.log_scales, &gr.opacity_logits, &gr.sh0, &gr.sh_rest}) {
      const std::size_t w = v->size() / tie_gaussian.size();
      std::fill(v->begin() + w * i, v->begin() + w * (i + 1), 0.f);
    }
  }
}

double max_depth_err(const std::vector<float>& a, const std::vector<float>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(double(a[i]) - b[i]) / std::max(1.0, std::abs(double(b[i]))));
  return m;
}

// Per-element relative error |a - b| / (|b| + 1e-3 max|b|): the 99th percentile and the worst.
// The floor keeps entries that are zero up to rounding (sums that cancel) from dominating. The
// percentile is the lower one (index floor(0.99 (n - 1)) of the sorted errors): with fewer than
// 100 non-zero entries (view 9 of the batch test: 52 quaternion entries, 13 of 300 Gaussians) the upper
// one is the worst entry, and the worst of a cancelling sum differs between two runs of the
// Vulkan path itself by as much as from the CPU (atomics add in another order each run).
struct ElementErr {
  double p99 = 0, worst = 0;
};
ElementErr element_err(const std::vector<float>& a, const std::vector<float>& b) {
  double scale = 0;
  for (float v : b) scale = std::max(scale, std::abs(double(v)));
  std::vector<double> e;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == 0.f && b[i] == 0.f) continue;
    e.push_back(std::abs(double(a[i]) - b[i]) / (std::abs(double(b[i])) + 1e-3 * scale + 1e-30));
  }
  if (e.empty()) return {};
  std::sort(e.begin(), e.end());
  return {e[std::size_t(0.99 * double(e.size() - 1))], e.back()};
}

const std::pair<const char*, std::vector<float> Gaussians::*> kGroups[] = {
    {"means", &Gaussians::means},
    {"quats", &Gaussians::quats},
    {"log_scales", &Gaussians::log_scales},
    {"opacity_logits", &Gaussians::opacity_logits},
    {"sh0", &Gaussians::sh0},
    {"sh_rest", &Gaussians::sh_rest}};

struct ForwardErr {
  double color, alpha, depth;
};
ForwardErr expect_forward_equal(const Render& rv, const Render& rc, const Ties& ties, const char* what) {
  const ForwardErr e{test::max_abs_diff(without(rv.color, ties.pixel, 3), without(rc.color, ties.pixel, 3)),
                     test::max_abs_diff(without(rv.alpha, ties.pixel, 1), without(rc.alpha, ties.pixel, 1)),
                     max_depth_err(without(rv.depth, ties.pixel, 1), without(rc.depth, ties.pixel, 1))};
  EXPECT_LE(e.color, 1e-4) << what;
  EXPECT_LE(e.alpha, 1e-4) << what;
  EXPECT_LE(e.depth, 1e-4) << what;
  // Ties are rare: at most 0.5 % of the pixels.
  EXPECT_LE(ties.pixels, int(ties.pixel.size() / 200)) << what;
  return e;
}

class VulkanVsCpu : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(VulkanVsCpu, ForwardAndGradientsMatch) {
  VULKAN_OR_SKIP(vk);
  const auto [n, degree] = GetParam();
  std::mt19937 rng(2000 + n * 7 + degree);
  const test::HardCase hc = test::hard_case(rng, n, degree);
  const int w = hc.w, h = hc.h;
  const Camera& cam = hc.cam;
  const Gaussians& g = hc.g;
  const RenderOptions& opt = hc.opt;
  CpuRasterizer cpu(2);
  const Render rc = cpu.forward(g, cam, opt);
  const Render rv = vk->forward(g, cam, opt);
  const Ties ties = threshold_ties(g, cam, opt);
  const ForwardErr ef = expect_forward_equal(rv, rc, ties, "forward");

  const test::Upstream up = test::random_upstream(rng, w, h);
  GaussianGrads gc, gv;
  gc.resize(n), gv.resize(n);
  gc.set_zero(), gv.set_zero();
  ScreenStats sc, sv;
  const BackwardResult bc = cpu.backward(g, cam, opt, rc, up.in(), gc, &sc);
  const BackwardResult bv = vk->backward(g, cam, opt, rv, up.in(), gv, &sv);
  drop_ties(gc, ties.gaussian), drop_ties(gv, ties.gaussian);
  double worst_p99 = 0, worst = 0;
  for (const auto& [name, member] : kGroups) {
    const ElementErr e = element_err(gv.*member, gc.*member);
    worst_p99 = std::max(worst_p99, e.p99), worst = std::max(worst, e.worst);
    EXPECT_LE(e.p99, 1e-3) << name;
    EXPECT_LE(e.worst, 1e-2) << name;
    EXPECT_LE(test::rel_err(gv.*member, gc.*member), 1e-3) << name;
  }
  const std::vector<float> bgv(bv.d_background.data(), bv.d_background.data() + 3);
  const std::vector<float> bgc(bc.d_background.data(), bc.d_background.data() + 3);
  std::vector<float> pv(6), pc(6);
  for (int k = 0; k < 6; ++k) pv[k] = float(bv.d_pose[k]), pc[k] = float(bc.d_pose[k]);
  const ElementErr e_bg = element_err(bgv, bgc), e_pose = element_err(pv, pc);
  EXPECT_LE(e_bg.worst, 1e-3);
  EXPECT_LE(e_pose.worst, 1e-3);
  EXPECT_EQ(sv.visible_count, sc.visible_count);
  EXPECT_EQ(sv.max_radius, sc.max_radius);
  EXPECT_LE(test::rel_err(sv.mean2d_grad_norm, sc.mean2d_grad_norm), 1e-3);
  std::printf(
      "  n=%d deg=%d: fwd col %.2g alpha %.2g depth %.2g | grads p99 %.2g worst %.2g bg %.2g pose %.2g | ties: %d px "
      "%d "
      "Gaussians\n",
      n, degree, ef.color, ef.alpha, ef.depth, worst_p99, worst, e_bg.worst, e_pose.worst, ties.pixels, ties.gaussians);
}

INSTANTIATE_TEST_SUITE_P(Scenes, VulkanVsCpu,
                         ::testing::Combine(::testing::Values(51, 200, 499), ::testing::Values(0, 1, 2, 3)));

// The trainer's case: only dL/dcolor, n virtual views through forward_batch.
TEST(VulkanVsCpuBatch, VirtualViewsMatch) {
  VULKAN_OR_SKIP(vk);
  std::mt19937 rng(77);
  const Camera cam = test::make_camera(48, 40, 45, {0.02, -0.1, 0.03}, {-0.1, 0.1, 0.2});
  const Gaussians g = test::random_scene(rng, cam, 300);
  RenderOptions opt;
  opt.background = Eigen::Vector3f(0.2f, 0.4f, 0.7f);
  CpuRasterizer cpu(2);
  for (int views : {1, 15}) {
    std::vector<Camera> cams;
    for (int k = 0; k < views; ++k) {
      Eigen::Matrix<double, 6, 1> d;
      d << 0.004 * k, -0.002 * k, 0.001 * k, 0.002 * k, -0.001 * k, 0.0005 * k;
      cams.push_back(test::perturb_left(cam, d));
    }
    const std::vector<Render> rc = cpu.forward_batch(g, cams, opt);
    std::vector<Render> rv;
    vk->forward_batch_into(g, cams, opt, rv);
    ASSERT_EQ(rv.size(), cams.size());
    for (int k = 0; k < views; ++k) {
      const Ties ties = threshold_ties(g, cams[k], opt);
      expect_forward_equal(rv[k], rc[k], ties, "batch view");
      const test::Upstream up = test::random_upstream(rng, cam.width, cam.height);
      const RenderGradIn in{up.d_color.data(), nullptr, nullptr};
      GaussianGrads gc, gv;
      gc.resize(g.size()), gv.resize(g.size());
      gc.set_zero(), gv.set_zero();
      const BackwardResult bc = cpu.backward(g, cams[k], opt, rc[k], in, gc);
      const BackwardResult bv = vk->backward(g, cams[k], opt, rv[k], in, gv);
      drop_ties(gc, ties.gaussian), drop_ties(gv, ties.gaussian);
      if (ties.gaussians) std::printf("  view %d: %d Gaussians at a threshold tie left out\n", k, ties.gaussians);
      for (const auto& [name, member] : kGroups) {
        const ElementErr e = element_err(gv.*member, gc.*member);
        EXPECT_LE(e.p99, 1e-3) << name << " view " << k;
        EXPECT_LE(e.worst, 1e-2) << name << " view " << k;
      }
      std::vector<float> pv(6), pc(6);
      for (int j = 0; j < 6; ++j) pv[j] = float(bv.d_pose[j]), pc[j] = float(bc.d_pose[j]);
      EXPECT_LE(element_err(pv, pc).worst, 1e-3) << "pose view " << k;
    }
  }
}

// Atomics make the gradient sums order-dependent; the images are not. Prints the run-to-run
// variation of the gradients.
TEST(VulkanRasterizer, ImagesRepeatBitwiseGradientsWithinRounding) {
  VULKAN_OR_SKIP(vk);
  std::mt19937 rng(42);
  const Camera cam = test::make_camera(64, 48, 55, {0.02, -0.05, 0.01}, {0.0, 0.1, 0.2});
  const Gaussians g = test::random_scene(rng, cam, 400);
  RenderOptions opt;
  const test::Upstream up = test::random_upstream(rng, cam.width, cam.height);
  auto run = [&](GaussianGrads& gr) {
    Render r = vk->forward(g, cam, opt);
    gr.resize(g.size());
    gr.set_zero();
    vk->backward(g, cam, opt, r, up.in(), gr);
    return r;
  };
  GaussianGrads ga, gb;
  const Render a = run(ga), b = run(gb);
  EXPECT_EQ(a.color, b.color);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.depth, b.depth);
  double var = 0;
  for (const auto& [name, member] : kGroups) {
    const double e = test::rel_err(ga.*member, gb.*member);
    var = std::max(var, e);
    EXPECT_LE(e, 1e-5) << name;
  }
  std::printf("  run-to-run gradient variation (relative L2, worst group): %.2g\n", var);
}

TEST(VulkanRasterizer, EmptySceneAndEmptyViewGiveBackground) {
  VULKAN_OR_SKIP(vk);
  const Camera cam = test::make_camera(20, 17, 30, {0, 0, 0}, {0, 0, 0});
  RenderOptions opt;
  opt.background = Eigen::Vector3f(0.25f, 0.5f, 0.75f);
  Gaussians none;
  const Render r = vk->forward(none, cam, opt);
  ASSERT_EQ(r.color.size(), std::size_t(3 * 20 * 17));
  for (std::size_t p = 0; p < r.alpha.size(); ++p) {
    EXPECT_EQ(r.alpha[p], 0.f);
    EXPECT_EQ(r.color[3 * p + 2], 0.75f);
  }
  Gaussians behind;
  behind.resize(3);
  behind.set_zero();
  for (int i = 0; i < 3; ++i) behind.means[3 * i + 2] = -1.f, behind.quats[4 * i] = 1.f;
  const Render rb = vk->forward(behind, cam, opt);
  EXPECT_EQ(rb.color, r.color);
  GaussianGrads gr;
  gr.resize(3);
  gr.set_zero();
  const std::vector<float> d(3 * 20 * 17, 1.f);
  const BackwardResult br = vk->backward(behind, cam, opt, rb, {d.data(), nullptr, nullptr}, gr);
  for (float v : gr.means) EXPECT_EQ(v, 0.f);
  EXPECT_EQ(br.d_pose, (Eigen::Matrix<double, 6, 1>::Zero()));
}

}  // namespace
}  // namespace prism3d::render
