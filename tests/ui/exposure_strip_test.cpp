// The exposure strip's images: the EDI image of a PRISM3D-E run (RUN/edi/images/NAME) sits beside
// the blurry input at the strip's size; runs without one have none; a run folder opened in the
// studio knows its run folder.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "tests/ui/test_scene.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/views/exposure_strip.hpp"

namespace prism3d::ui::test {
namespace {
namespace fs = std::filesystem;

// A 160x120 image whose red channel ramps left to right (a resize keeps a ramp a ramp).
io::Image ramp(float green) {
  io::Image im;
  im.width = 160;
  im.height = 120;
  im.data.resize(size_t(im.width) * im.height * 3);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      float* p = &im.data[3 * (size_t(y) * im.width + x)];
      p[0] = (x + 0.5f) / im.width;
      p[1] = green;
      p[2] = 0.5f;
    }
  return im;
}

train::Snapshot one_view_snapshot() {
  train::Snapshot snap;
  snap.gaussians = std::make_shared<render::Gaussians>(make_scene(100, 3, 0));
  snap.sh_degree = 0;
  snap.intrinsics.width = 160;
  snap.intrinsics.height = 120;
  snap.intrinsics.fx = snap.intrinsics.fy = 150;
  snap.intrinsics.cx = 80;
  snap.intrinsics.cy = 60;
  train::ImageTrajectory tr;
  tr.name = "view_0.png";
  tr.init_pose = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 3) = 0.02 * (i - 1);
    tr.virtual_poses.push_back(T);
  }
  tr.knots = tr.virtual_poses;
  snap.trajectories = {tr};
  return snap;
}

TEST(ExposureStrip, EdiImageOfTheRunSitsBesideTheInputAtTheStripsSize) {
  const fs::path root = fs::path(PRISM3D_BINARY_DIR) / "ui_test_strip_edi";
  fs::remove_all(root);
  io::write_image(root / "scene" / "images" / "view_0.png", ramp(0.1f));
  io::write_image(root / "run" / "edi" / "images" / "view_0.png", ramp(0.8f));
  const train::Snapshot snap = one_view_snapshot();

  const StripImages s = compute_strip(snap, 0, 0.5f, root / "scene", 80, root / "run");
  ASSERT_TRUE(s.sharp && s.blurry && s.edi);
  EXPECT_EQ(s.edi->width, s.sharp->width);
  EXPECT_EQ(s.edi->height, s.sharp->height);
  ASSERT_EQ(s.edi->width, 80);
  // The EDI file's content (green 0.8, the input's is 0.1), its ramp halved in resolution.
  for (int x : {0, 39, 79}) {
    const float* p = &s.edi->data[3 * (size_t(30) * 80 + x)];
    EXPECT_NEAR(p[0], (x + 0.5f) / 80, 1.5f / 255) << x;
    EXPECT_NEAR(p[1], 0.8f, 1.0f / 255);
  }
  EXPECT_NEAR(s.blurry->data[1], 0.1f, 1.0f / 255);

  EXPECT_FALSE(compute_strip(snap, 0, 0.5f, root / "scene", 80).edi);                  // no run folder
  EXPECT_FALSE(compute_strip(snap, 0, 0.5f, root / "scene", 80, root / "scene").edi);  // a run without EDI
}

TEST(ExposureStrip, ARunFolderOpenedInTheStudioKnowsItsRunFolder) {
  const fs::path run = fs::path(PRISM3D_BINARY_DIR) / "ui_test_strip_run";
  fs::remove_all(run);
  fs::create_directories(run);
  io::write_gaussian_ply(run / "point_cloud.ply", make_scene(20, 5, 0));
  EXPECT_EQ(open_static_source(run)->run_dir(), run);
  EXPECT_TRUE(open_static_source(run / "point_cloud.ply")->run_dir().empty());
}

}  // namespace
}  // namespace prism3d::ui::test
