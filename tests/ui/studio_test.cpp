// Headless pictures on EGL and OSMesa against golden PNGs; GL splats against the CPU rasterizer;
// the studio layout; static scene edits and run-folder parsing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "core/common/error.hpp"
#include "tests/ui/context_fixture.hpp"
#include "tests/ui/golden.hpp"
#include "ui/headless.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio.hpp"
#include "ui/studio_export.hpp"
#if defined(PRISM3D_HAVE_CPU_RASTERIZER)
#include "core/render/cpu/cpu_rasterizer.hpp"
#endif

namespace prism3d::ui::test {
namespace {

// Five training views on an arc looking at the scene, each with a short sideways exposure.
std::vector<train::ImageTrajectory> make_trajectories() {
  std::vector<train::ImageTrajectory> out;
  for (int k = 0; k < 5; ++k) {
    train::ImageTrajectory tr;
    tr.name = "view_" + std::to_string(k) + ".png";
    const double a = -0.5 + 0.25 * k;
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(4.0 * std::sin(a), -0.3, 4.0 - 4.0 * std::cos(a));
    tr.init_pose = T;
    for (int i = 0; i < 7; ++i) {
      Eigen::Matrix4d Ti = T;
      Ti(0, 3) += 0.08 * (i / 6.0 - 0.5);
      Ti(1, 3) += 0.02 * std::sin(i);
      tr.virtual_poses.push_back(Ti);
    }
    tr.knots = {tr.virtual_poses.front(), tr.virtual_poses[3], tr.virtual_poses.back()};
    tr.last_loss = 0.01f * (k + 1);
    out.push_back(tr);
  }
  return out;
}

render::Camera train_intrinsics() {
  render::Camera c;
  c.width = 160;
  c.height = 120;
  c.fx = c.fy = 150;
  c.cx = 80;
  c.cy = 60;
  return c;
}

class StudioTest : public BackendTest {};

TEST_P(StudioTest, SplatsMatchGolden) {
  SplatStyle style;
  style.background = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  const io::Image img = render_gaussians(make_scene(300, 7), make_camera(96, 72), style);
  // A picture that is all background would pass trivially: most pixels must be covered.
  int covered = 0;
  for (int i = 0; i < img.width * img.height; ++i)
    covered += std::abs(img.data[3 * i] - 0.1f) + std::abs(img.data[3 * i + 2] - 0.3f) > 0.05f;
  EXPECT_GT(covered, img.width * img.height / 2);
  expect_matches_golden(img, "splats_96x72.png");
}

TEST_P(StudioTest, DepthModeMatchesGolden) {
  SplatStyle style;
  style.mode = RenderMode::kDepth;
  expect_matches_golden(render_gaussians(make_scene(300, 7), make_camera(96, 72), style), "depth_96x72.png");
}

#if defined(PRISM3D_HAVE_CPU_RASTERIZER)
TEST_P(StudioTest, SplatsMatchCpuRasterizer) {
  const auto g = make_scene(400, 21);
  const auto cam = make_camera(128, 96);
  SplatStyle style;
  style.background = Eigen::Vector3f(0.0f, 0.0f, 0.0f);
  const io::Image gl_img = render_gaussians(g, cam, style, true);
  render::RenderOptions opt;
  opt.sh_degree = 3;
  const auto cpu = render::make_cpu_rasterizer(1);
  const render::Render r = cpu->forward(g, cam, opt);
  io::Image ref;
  ref.width = r.width;
  ref.height = r.height;
  ref.data = r.color;
  const ImageDiff d = compare(gl_img, ref);
  std::printf("GL vs make_cpu_rasterizer: mean %.5f p99 %.5f max %.5f\n", d.mean_abs, d.p99, d.max_abs);
  EXPECT_LT(d.mean_abs, 1.0 / 255);
  EXPECT_LT(d.p99, 4.0 / 255);
}
#endif

TEST_P(StudioTest, StudioLayoutMatchesGolden) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded test scene", make_trajectories(), train_intrinsics());
  const io::Image img = render_studio_image(source, 800, 500, 3, 2, 0.5f);
  // The viewport (centre) shows splats and overlays, not only the panel background.
  double var = 0, mean = 0;
  const int x0 = 300, x1 = 600, y0 = 50, y1 = 300;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) mean += img.pixel(x, y)[1];
  mean /= (x1 - x0) * (y1 - y0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) var += std::pow(img.pixel(x, y)[1] - mean, 2);
  EXPECT_GT(var / ((x1 - x0) * (y1 - y0)), 1e-3);
  expect_matches_golden(img, "studio_800x500.png");
}

TEST_P(StudioTest, LookThroughImageShowsTheScene) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", make_trajectories(), train_intrinsics());
  const io::Image img = render_viewport_image(*source, 160, 120, 2, 0.5f);
  expect_matches_golden(img, "look_through_160x120.png");
}

INSTANTIATE_TEST_SUITE_P(Backends, StudioTest, ::testing::Values(app::Backend::kEgl, app::Backend::kOsmesa),
                         backend_name);

TEST(StaticSource, DeleteBumpsGaussiansVersionAndCropKeepsInside) {
  auto source = make_static_source(make_scene(100, 5), 3, "s");
  const auto before = source->snapshot();
  source->delete_gaussians({0, 5, 99, 1000, -1});
  const auto after = source->snapshot();
  EXPECT_EQ(after->gaussians->size(), 97u);
  EXPECT_GT(after->gaussians_version, before->gaussians_version);
  EXPECT_EQ(before->gaussians->size(), 100u);  // published snapshots never change
  EXPECT_EQ(after->gaussians->means[0], before->gaussians->means[3]);

  CropBox box;
  box.enabled = true;
  box.min = Eigen::Vector3f(-0.5f, -10, -10);
  box.max = Eigen::Vector3f(0.5f, 10, 10);
  const render::Gaussians kept = apply_crop(*after->gaussians, box);
  ASSERT_GT(kept.size(), 10u);
  ASSERT_LT(kept.size(), 90u);
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_LE(std::abs(kept.means[3 * i]), 0.5f);
  box.enabled = false;
  EXPECT_EQ(apply_crop(*after->gaussians, box).size(), 97u);
}

TEST(StaticSource, TumTrajectoriesGroupPerImageAndReportBadLines) {
  const auto dir = std::filesystem::path(PRISM3D_BINARY_DIR) / "ui_test_tum";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "good.tum");
    f << "# t tx ty tz qx qy qz qw\n0 0 0 0 0 0 0 1\n0.5 1 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n0 2 0 0 0 0 0 1\n";
  }
  const auto t = read_tum_trajectories(dir / "good.tum");
  ASSERT_EQ(t.size(), 2u);  // images 0 and 1
  EXPECT_EQ(t[0].virtual_poses.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0].virtual_poses[2](0, 3), 1.0);  // sorted by u (stable): x=0, x=2, then u=0.5
  {
    std::ofstream f(dir / "bad.tum");
    f << "0 0 0 0 0 0 0 1\n0.5 1 0 zero 0 0 0 1\n";
  }
  try {
    read_tum_trajectories(dir / "bad.tum");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prism3d::ui::test
