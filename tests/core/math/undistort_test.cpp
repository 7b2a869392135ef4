// Undistortion to PINHOLE: no invalid pixels, tight crop, focal kept, remapped images match the
// scene seen by the pinhole camera; the render::Camera helper.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "core/common/error.hpp"
#include "core/math/camera.hpp"
#include "core/math/render_camera.hpp"
#include "core/math/so3.hpp"
#include "core/math/undistort.hpp"

namespace prism3d::math {
namespace {

CameraIntrinsics make_cam(CameraModel m, std::vector<double> params, std::uint64_t w = 160, std::uint64_t h = 120) {
  CameraIntrinsics c;
  c.camera_id = 3;
  c.model = m;
  c.width = w;
  c.height = h;
  c.params = std::move(params);
  return c;
}

// A smooth pattern defined on viewing rays, so both cameras see the same scene.
float pattern(double u, double v) {
  return static_cast<float>(0.5 + 0.25 * std::sin(5 * u) + 0.2 * std::cos(4 * v + 0.3));
}

std::vector<CameraIntrinsics> distorted_models() {
  return {
      make_cam(CameraModel::kSimpleRadial, {130, 80, 60, -0.15}),
      make_cam(CameraModel::kRadial, {130, 80, 60, 0.12, 0.02}),
      make_cam(CameraModel::kOpenCV, {130, 135, 81, 59, -0.2, 0.04, 0.002, -0.001}),
      make_cam(CameraModel::kFullOpenCV, {130, 132, 80, 60, 0.1, 0.01, 0.001, 0.001, 0.0, 0.02, 0.0, 0.0}),
      make_cam(CameraModel::kOpenCVFisheye, {110, 112, 80, 60, 0.05, -0.01, 0.0, 0.0}),
      make_cam(CameraModel::kFOV, {120, 120, 80, 60, 0.8}),
      make_cam(CameraModel::kSimpleRadialFisheye, {110, 80, 60, 0.03}),
      make_cam(CameraModel::kRadialFisheye, {110, 80, 60, 0.03, -0.005}),
      make_cam(CameraModel::kThinPrismFisheye, {110, 111, 80, 60, 0.03, -0.01, 0.001, -0.001, 0, 0, 0.001, -0.001}),
  };
}

TEST(Undistort, NoInvalidPixelsTightCropAndMatchingImage) {
  for (const auto& cam : distorted_models()) {
    const std::string name(camera_model_info(cam.model).name);
    const UndistortMaps maps = make_undistort_maps(cam);
    const auto& k = maps.pinhole;
    ASSERT_EQ(k.model, CameraModel::kPinhole) << name;
    EXPECT_EQ(k.camera_id, cam.camera_id);
    EXPECT_EQ(k.params[0], cam.params[0]) << name;  // focal kept
    EXPECT_FALSE(maps.identity);
    ASSERT_EQ(maps.map_x.type(), CV_32FC1);
    ASSERT_EQ(maps.map_x.cols, static_cast<int>(k.width));
    ASSERT_EQ(maps.map_x.rows, static_cast<int>(k.height));
    double min_x, max_x, min_y, max_y;
    cv::minMaxLoc(maps.map_x, &min_x, &max_x);
    cv::minMaxLoc(maps.map_y, &min_y, &max_y);
    const double W = static_cast<double>(cam.width), H = static_cast<double>(cam.height);
    // Every output pixel samples inside the image (bilinear needs indices in [0, W−1])...
    EXPECT_GE(min_x, -1e-4) << name;
    EXPECT_LE(max_x, W - 1 + 1e-4) << name;
    EXPECT_GE(min_y, -1e-4) << name;
    EXPECT_LE(max_y, H - 1 + 1e-4) << name;
    // ...and the crop is the largest one: it reaches within a pixel of each border.
    EXPECT_LT(min_x, 1.0) << name;
    EXPECT_GT(max_x, W - 2.0) << name;
    EXPECT_LT(min_y, 1.0) << name;
    EXPECT_GT(max_y, H - 2.0) << name;

    // Render the pattern through the distorted camera, undistort, compare with the pinhole view.
    cv::Mat img(static_cast<int>(cam.height), static_cast<int>(cam.width), CV_32FC1);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const Eigen::Vector3d r = unproject(cam, Eigen::Vector2d(x + 0.5, y + 0.5));
        img.at<float>(y, x) = pattern(r(0) / r(2), r(1) / r(2));
      }
    const cv::Mat und = undistort_image(img, maps);
    ASSERT_EQ(und.cols, static_cast<int>(k.width));
    double worst = 0;
    for (int y = 0; y < und.rows; ++y)
      for (int x = 0; x < und.cols; ++x) {
        const double u = (x + 0.5 - k.params[2]) / k.params[0], v = (y + 0.5 - k.params[3]) / k.params[1];
        worst = std::max(worst, static_cast<double>(std::abs(und.at<float>(y, x) - pattern(u, v))));
      }
    EXPECT_LT(worst, 5e-3) << name;
    std::printf("[undistort] %-22s %lux%lu -> %lux%lu, worst pattern error %.2e\n", name.c_str(),
                (unsigned long)cam.width, (unsigned long)cam.height, (unsigned long)k.width, (unsigned long)k.height,
                worst);
  }
}

TEST(Undistort, PinholeIsIdentityAndSizeIsChecked) {
  const auto cam = make_cam(CameraModel::kSimplePinhole, {100, 80, 60});
  const UndistortMaps maps = make_undistort_maps(cam);
  EXPECT_TRUE(maps.identity);
  EXPECT_EQ(maps.pinhole.params, (std::vector<double>{100, 100, 80, 60}));
  EXPECT_EQ(maps.pinhole.width, 160u);
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_EQ(cv::norm(undistort_image(img, maps), img, cv::NORM_INF), 0.0);
  EXPECT_THROW(undistort_image(cv::Mat(10, 10, CV_8UC3), maps), Error);
  const UndistortMaps m2 = make_undistort_maps(make_cam(CameraModel::kSimpleRadial, {130, 80, 60, -0.1}));
  EXPECT_THROW(undistort_image(cv::Mat(10, 10, CV_32FC1), m2), Error);
  EXPECT_THROW(make_undistort_maps(make_cam(CameraModel::kSimpleRadial, {130, 80, 60})), Error);
}

TEST(Undistort, SizeCapForStrongBarrel) {
  // Strong barrel distortion would give a much larger output: capped at 2× per side.
  const auto cam = make_cam(CameraModel::kOpenCVFisheye, {65, 65, 80, 60, 0, 0, 0, 0});
  const CameraIntrinsics k = undistorted_pinhole(cam);
  EXPECT_LE(k.width, 321u);
  EXPECT_LE(k.height, 241u);
  EXPECT_GT(k.width, 300u);  // the cap binds
}

TEST(RenderCamera, FromPinholeAndQuaternion) {
  const Eigen::Vector4d q(0.9, 0.1, -0.3, 0.2);  // not unit: normalised on use
  const Eigen::Vector3d t(0.5, -1, 2);
  const render::Camera c = to_render_camera(make_cam(CameraModel::kPinhole, {100, 110, 80, 61}), q, t);
  EXPECT_EQ(c.width, 160);
  EXPECT_EQ(c.height, 120);
  EXPECT_EQ(c.fy, 110);
  EXPECT_EQ(c.cy, 61);
  EXPECT_LT((c.R - quaternion_to_rotation<double>(q)).norm(), 1e-15);
  EXPECT_LT((c.R * c.center() + c.t).norm(), 1e-14);
  const render::Camera s = to_render_camera(make_cam(CameraModel::kSimplePinhole, {100, 80, 60}), q, t);
  EXPECT_EQ(s.fx, 100);
  EXPECT_EQ(s.fy, 100);
  EXPECT_EQ(s.cx, 80);
  EXPECT_THROW(to_render_camera(make_cam(CameraModel::kSimpleRadial, {100, 80, 60, 0.1}), q, t), Error);
  EXPECT_THROW(to_render_camera(make_cam(CameraModel::kPinhole, {100, 110, 80, 61}), Eigen::Vector4d::Zero(), t),
               Error);
}

}  // namespace
}  // namespace prism3d::math
