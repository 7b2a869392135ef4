// GL splats (EGL and OSMesa) against an independent double-precision CPU splatting of the same
// seeded scene, and the depth sort used for back-to-front blending.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "tests/ui/context_fixture.hpp"
#include "tests/ui/test_scene.hpp"
#include "ui/headless.hpp"
#include "ui/render/depth_sort.hpp"

namespace prism3d::ui::test {
namespace {

class SplatRenderTest : public BackendTest {};

TEST_P(SplatRenderTest, MatchesCpuReferenceSplatting) {
  const auto g = make_scene(300, 7);
  const auto cam = make_camera(96, 72);
  SplatStyle style;
  style.background = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  style.sh_degree = 3;
  const io::Image gl_img = render_gaussians(g, cam, style, /*float_output=*/true);
  const io::Image ref = reference_render(g, cam, 3, style.background.cast<double>());
  const ImageDiff d = compare(gl_img, ref);
  std::printf("[%s] GL vs CPU reference: mean %.5f, p99 %.5f, max %.5f\n", context_->description().c_str(), d.mean_abs,
              d.p99, d.max_abs);
  // Back-to-front blending equals front-to-back compositing except past the T-stop (1e-4),
  // where the CPU drops at most ~1% of a pixel's colour; float vs double adds ~1e-6.
  EXPECT_LT(d.mean_abs, 1.0 / 255);
  EXPECT_LT(d.p99, 4.0 / 255);
  EXPECT_LT(d.max_abs, 12.0 / 255);
}

TEST_P(SplatRenderTest, DegreeZeroAndBackgroundOnly) {
  auto g = make_scene(50, 3, 0);
  const auto cam = make_camera(64, 48);
  SplatStyle style;
  style.sh_degree = 0;
  style.background = Eigen::Vector3f(1, 1, 1);
  const ImageDiff d =
      compare(render_gaussians(g, cam, style, true), reference_render(g, cam, 0, Eigen::Vector3d(1, 1, 1)));
  EXPECT_LT(d.mean_abs, 1.0 / 255);
  // Everything behind the camera: the picture is the background.
  for (size_t i = 0; i < g.size(); ++i) g.means[3 * i + 2] = -g.means[3 * i + 2];
  const io::Image empty = render_gaussians(g, cam, style, true);
  for (float v : empty.data) ASSERT_FLOAT_EQ(v, 1.0f);
}

INSTANTIATE_TEST_SUITE_P(Backends, SplatRenderTest, ::testing::Values(app::Backend::kEgl, app::Backend::kOsmesa),
                         backend_name);

TEST(DepthSort, RadixAndComparisonSortAgree) {
  const auto g = make_scene(5000, 11);
  DepthSortInput in;
  in.means = g.means.data();
  in.count = g.size();
  in.view_row_z = Eigen::Vector3f(0.1f, -0.2f, 0.97f).normalized();
  in.view_t_z = -3.5f;  // puts some Gaussians behind the near plane
  const auto a = sort_back_to_front(in, false);
  const auto b = sort_back_to_front(in, true);
  ASSERT_EQ(a, b);
  ASSERT_GT(a.size(), 100u);
  ASSERT_LT(a.size(), g.size());
  float prev = 1e30f;
  for (auto i : a) {
    const float z =
        in.view_row_z.dot(Eigen::Vector3f(g.means[3 * i], g.means[3 * i + 1], g.means[3 * i + 2])) + in.view_t_z;
    ASSERT_GE(z, in.near_plane);
    ASSERT_LE(z, prev);
    prev = z;
  }
}

TEST(DepthSort, MillionGaussiansBackToFront) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  std::vector<float> means(3u << 20);
  for (float& m : means) m = u(rng);
  DepthSortInput in;
  in.means = means.data();
  in.count = means.size() / 3;
  in.view_t_z = 6.0f;
  const auto t0 = std::chrono::steady_clock::now();
  const auto order = sort_back_to_front(in);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("radix depth sort of %zu Gaussians: %.1f ms\n", in.count, ms);
  ASSERT_EQ(order.size(), in.count);                                         // all in front of the near plane
  auto z = [&](size_t k) { return means[3 * order[k] + 2] + in.view_t_z; };  // the sort key, in float
  for (size_t i = 1; i < order.size(); ++i) ASSERT_GE(z(i - 1), z(i));
}

}  // namespace
}  // namespace prism3d::ui::test
