#include "core/train/init_gaussians.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace prism3d::train {
namespace {

TEST(InitGaussians, KnnOnAGridGivesTheSpacing) {
  std::vector<Eigen::Vector3d> pts;
  const double h = 0.25;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k) pts.emplace_back(1.0 + h * i, -2.0 + h * j, 0.5 + h * k);
  const auto d = knn3_rms_distance(pts);
  ASSERT_EQ(d.size(), pts.size());
  // Every grid point, corners included, has at least 3 neighbours at exactly the spacing.
  for (float v : d) EXPECT_NEAR(v, h, 1e-6);
}

TEST(InitGaussians, KnnHandlesDuplicatesAndTinyClouds) {
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  const auto d = knn3_rms_distance(pts);
  EXPECT_NEAR(d[0], std::sqrt(1e-7), 1e-9);
  EXPECT_NEAR(d[4], 1.0, 1e-6);
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {0, 3, 4}};
  const auto d2 = knn3_rms_distance(two);
  EXPECT_NEAR(d2[0], 5.0, 1e-5);
  EXPECT_NEAR(d2[1], 5.0, 1e-5);
  EXPECT_EQ(knn3_rms_distance(std::vector<Eigen::Vector3d>{{1, 2, 3}}).size(), 1u);
}

TEST(InitGaussians, FromPointsSetsEveryAttribute) {
  std::vector<Eigen::Vector3d> pts{{0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}};
  std::vector<std::array<std::uint8_t, 3>> rgb{{255, 0, 128}, {0, 0, 0}, {10, 20, 30}, {1, 2, 3}};
  const auto g = gaussians_from_points(pts, rgb);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g.sh_rest.size(), 4u * 45u);
  EXPECT_NEAR(g.opacity_logits[1], 0.0f, 1e-7f);  // logit(0.5)
  EXPECT_NEAR(g.sh0[0], (1.0 - 0.5) / kShC0, 1e-5);
  EXPECT_NEAR(g.sh0[1], -0.5 / kShC0, 1e-5);
  EXPECT_NEAR(g.sh0[2], (128 / 255.0 - 0.5) / kShC0, 1e-5);
  // Point 0's 3 neighbours are all at 0.5.
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::exp(g.log_scales[a]), 0.1 * 0.5, 1e-7);
  // Point 1: neighbours at 0.5, sqrt(0.5), sqrt(0.5) -> rms sqrt((0.25 + 0.5 + 0.5) / 3).
  EXPECT_NEAR(std::exp(g.log_scales[3]), 0.1 * std::sqrt(1.25 / 3), 1e-6);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(g.quats[i * 4], 1.0f);
    EXPECT_EQ(g.quats[i * 4 + 3], 0.0f);
    EXPECT_EQ(g.means[i * 3 + 1], float(pts[i].y()));
  }
  for (float v : g.sh_rest) EXPECT_EQ(v, 0.0f);
  EXPECT_THROW(gaussians_from_points(pts, std::span(rgb).first(3)), std::invalid_argument);
}

TEST(InitGaussians, RandomInitIsInTheBoxAndSeeded) {
  Rng a(4), b(4);
  const Eigen::Vector3d c(1, 2, 3);
  const auto g = random_gaussians(500, c, 2.0, a);
  const auto h = random_gaussians(500, c, 2.0, b);
  ASSERT_EQ(g.size(), 500u);
  EXPECT_EQ(g.means, h.means);
  EXPECT_EQ(g.sh0, h.sh0);
  for (std::size_t i = 0; i < 500; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::fabs(g.means[i * 3 + k] - c[k]), 2.0 + 1e-5);
}

TEST(InitGaussians, SceneScaleIsRadiusOfCameraCentres) {
  const std::vector<Eigen::Vector3d> cams{{1, 0, 0}, {-1, 0, 0}, {0, 0.5, 0}, {0, -0.5, 0}};
  EXPECT_NEAR(scene_scale(cams), 1.1, 1e-12);
  const std::vector<Eigen::Vector3d> shifted{{11, 5, 0}, {9, 5, 0}};
  EXPECT_NEAR(scene_scale(shifted), 1.1, 1e-12);
  std::vector<render::Camera> views(2);
  views[0].t = Eigen::Vector3d(0, 0, 2);  // centre -R^T t = (0, 0, -2)
  views[1].t = Eigen::Vector3d(0, 0, -2);
  EXPECT_NEAR(scene_scale(views), 2.2, 1e-12);
}

TEST(InitGaussians, TopUpFillsASparseCloudAroundItsPoints) {
  // Two clusters 10 apart with spacing ~0.1: new points must stay near their cluster.
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::array<std::uint8_t, 3>> rgb;
  for (int i = 0; i < 20; ++i) {
    pts.emplace_back(0.1 * (i % 5), 0.1 * (i / 5), 0);
    rgb.push_back({10, 20, 30});
    pts.emplace_back(10 + 0.1 * (i % 5), 0.1 * (i / 5), 0);
    rgb.push_back({200, 100, 50});
  }
  const auto original = pts;
  Rng rng(3);
  top_up_points(pts, rgb, 500, rng);
  ASSERT_EQ(pts.size(), 500u);
  ASSERT_EQ(rgb.size(), 500u);
  for (std::size_t i = 0; i < original.size(); ++i) EXPECT_EQ(pts[i], original[i]);
  int near_left = 0;
  for (std::size_t i = original.size(); i < pts.size(); ++i) {
    const bool left = pts[i].x() < 5;
    near_left += left;
    const Eigen::Vector3d centre = left ? Eigen::Vector3d(0.2, 0.15, 0) : Eigen::Vector3d(10.2, 0.15, 0);
    EXPECT_LT((pts[i] - centre).norm(), 1.5) << i;  // within a few spacings of its cluster
    EXPECT_EQ(rgb[i][0], left ? 10 : 200);          // the colour of the point it came from
  }
  EXPECT_GT(near_left, 150);  // both clusters are filled
  EXPECT_LT(near_left, 310);
  // Deterministic for a seed; a large enough or empty cloud is left alone.
  std::vector<Eigen::Vector3d> again = original;
  auto rgb2 = std::vector<std::array<std::uint8_t, 3>>(rgb.begin(), rgb.begin() + 40);
  Rng rng2(3);
  top_up_points(again, rgb2, 500, rng2);
  EXPECT_EQ(again, pts);
  top_up_points(again, rgb2, 100, rng2);
  EXPECT_EQ(again.size(), 500u);
  std::vector<Eigen::Vector3d> none;
  std::vector<std::array<std::uint8_t, 3>> no_rgb;
  top_up_points(none, no_rgb, 100, rng2);
  EXPECT_TRUE(none.empty());
}

}  // namespace
}  // namespace prism3d::train
