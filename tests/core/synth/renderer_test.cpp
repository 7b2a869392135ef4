// The VTK renderer: exact pinhole projection in OpenCV axes, unlit texture colours, determinism.
// Needs an X display (run under xvfb-run); skips otherwise.
#include "core/synth/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/common/error.hpp"
#include "core/synth/colour.hpp"
#include "core/synth/mesh_builder.hpp"

namespace {

using namespace prism3d::synth;

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}
#define REQUIRE_DISPLAY() \
  if (!have_display()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a -s \"-screen 0 1280x800x24\""

TextureImage flat_texture(std::uint8_t v) {
  TextureImage t;
  t.width = t.height = 4;
  t.rgb.assign(4 * 4 * 3, v);
  return t;
}

TEST(SceneRenderer, ThrowsAClearErrorWithoutDisplay) {
  if (have_display()) GTEST_SKIP() << "DISPLAY is set";
  Scene s;
  EXPECT_THROW({ SceneRenderer r(s, 64, 48); }, prism3d::Error);
}

TEST(SceneRenderer, BrightSpheresProjectWhereKRtSays) {
  REQUIRE_DISPLAY();
  const std::vector<Eigen::Vector3d> pts = {{0.3, -0.2, 0.1}, {-0.9, 0.5, 0.4}, {0.8, 0.7, -0.3}};
  const Intrinsics K = intrinsics_from_hfov(64, 48, 60);
  // A rotated, translated camera (not axis aligned) looking roughly at the origin.
  const Eigen::Isometry3d c2w = look_at({0.7, -3.2, 1.1}, {0.05, 0.1, 0.0}, {0.1, 0.2, 1.0});
  const auto cam = make_camera(K, c2w);
  double worst = 0;
  for (const auto& X : pts) {
    Scene s;
    s.background = {0, 0, 0};
    s.textures.push_back(flat_texture(255));
    s.objects.push_back({MeshBuilder().ellipsoid(X, {0.06, 0.06, 0.06}, 1, 32).build(), 0});
    SceneRenderer r(s, 64, 48, 4);
    const auto f = r.render(K, c2w, true);
    double sw = 0, su = 0, sv = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        const double w = f.linear.pixel(x, y)[0];
        sw += w;
        su += w * (x + 0.5);
        sv += w * (y + 0.5);
      }
    ASSERT_GT(sw, 0.5) << "sphere not visible";
    const Eigen::Vector3d pc = cam.R * X + cam.t;
    const double u = K.fx * pc.x() / pc.z() + K.cx, v = K.fy * pc.y() / pc.z() + K.cy;
    EXPECT_NEAR(su / sw, u, 0.5);
    EXPECT_NEAR(sv / sw, v, 0.5);
    worst = std::max({worst, std::fabs(su / sw - u), std::fabs(sv / sw - v)});
    // The depth buffer gives camera-frame z (front of the sphere, radius 0.03).
    const float d = f.depth[static_cast<int>(v) * 64 + static_cast<int>(u)];
    EXPECT_NEAR(d, pc.z() - 0.06, 0.03);
  }
  std::printf("worst projection error: %.3f px\n", worst);
}

TEST(SceneRenderer, UnlitTextureColourIsExactAndDeterministic) {
  REQUIRE_DISPLAY();
  Scene s;
  s.textures.push_back(flat_texture(128));
  s.objects.push_back({MeshBuilder().quad({-5, -5, 3}, {10, 0, 0}, {0, 10, 0}, 10).build(), 0});
  SceneRenderer r(s, 32, 24, 2);
  const Intrinsics K = intrinsics_from_hfov(32, 24, 60);
  const auto a = r.render(K, Eigen::Isometry3d::Identity());
  const auto b = r.render(K, Eigen::Isometry3d::Identity());
  EXPECT_EQ(a.linear.data, b.linear.data);
  for (float v : a.linear.data) EXPECT_NEAR(linear_to_srgb(v), 128 / 255.0, 0.6 / 255.0);
}

}  // namespace
