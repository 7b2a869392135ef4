// COLMAP camera models: project/unproject round trips for every model, formulas against OpenCV's
// own projectPoints (OPENCV, FULL_OPENCV, OPENCV_FISHEYE, thin prism) and closed forms, parameter
// validation, Jet instantiation of the projection.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <random>

#include "core/common/error.hpp"
#include "core/math/camera.hpp"

namespace prism3d::math {
namespace {

CameraIntrinsics make_cam(CameraModel m, std::vector<double> params, std::uint64_t w = 640, std::uint64_t h = 480) {
  CameraIntrinsics c;
  c.camera_id = 7;
  c.model = m;
  c.width = w;
  c.height = h;
  c.params = std::move(params);
  return c;
}

std::vector<CameraIntrinsics> all_models() {
  return {
      make_cam(CameraModel::kSimplePinhole, {500, 320, 240}),
      make_cam(CameraModel::kPinhole, {500, 520, 321, 239}),
      make_cam(CameraModel::kSimpleRadial, {500, 320, 240, -0.12}),
      make_cam(CameraModel::kRadial, {500, 320, 240, -0.15, 0.03}),
      make_cam(CameraModel::kOpenCV, {500, 510, 322, 238, -0.2, 0.05, 0.001, -0.002}),
      make_cam(CameraModel::kOpenCVFisheye, {300, 305, 320, 240, 0.05, -0.01, 0.002, -0.001}),
      make_cam(CameraModel::kFullOpenCV, {500, 505, 320, 240, -0.2, 0.05, 0.001, -0.001, 0.01, 0.02, -0.01, 0.005}),
      make_cam(CameraModel::kFOV, {400, 400, 320, 240, 0.9}),
      make_cam(CameraModel::kSimpleRadialFisheye, {300, 320, 240, 0.04}),
      make_cam(CameraModel::kRadialFisheye, {300, 320, 240, 0.04, -0.01}),
      make_cam(CameraModel::kThinPrismFisheye,
               {300, 302, 320, 240, 0.03, -0.01, 0.001, -0.002, 0.001, -0.0005, 0.0008, -0.0006}),
  };
}

TEST(Camera, ProjectUnprojectRoundTripEveryModel) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-0.6, 0.6);
  for (const auto& cam : all_models()) {
    const std::string name(camera_model_info(cam.model).name);
    double worst_ray = 0, worst_px = 0;
    for (int i = 0; i < 200; ++i) {
      const double z = 0.5 + 3 * std::abs(U(rng));
      const Eigen::Vector3d p(U(rng) * z, U(rng) * z, z);
      const Eigen::Vector2d px = project(cam, p);
      const Eigen::Vector3d ray = unproject(cam, px);
      ASSERT_NEAR(ray(2), 1.0, 0.0) << name;
      worst_ray = std::max(worst_ray, (ray.head<2>() - p.head<2>() / z).norm());
      // And from pixels: pixel → ray → pixel.
      const Eigen::Vector2d q(std::uniform_real_distribution<double>(0, 640)(rng),
                              std::uniform_real_distribution<double>(0, 480)(rng));
      worst_px = std::max(worst_px, (project(cam, unproject(cam, q)) - q).norm());
    }
    EXPECT_LT(worst_ray, 1e-10) << name;
    EXPECT_LT(worst_px, 1e-8) << name;
    std::printf("[camera] %-22s round trip: ray %.2e, pixel %.2e px\n", name.c_str(), worst_ray, worst_px);
  }
}

// OpenCV's projectPoints implements the same OPENCV / FULL_OPENCV / thin-prism polynomials.
TEST(Camera, MatchesOpenCVProjectPoints) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(U(rng), U(rng), 1.0 + std::abs(U(rng)));
  const auto check = [&](const CameraIntrinsics& cam, const std::vector<double>& dist,
                         const std::vector<cv::Point3d>& cv_pts, const std::vector<cv::Point3d>& ours_pts) {
    const auto& p = cam.params;
    const cv::Matx33d K(p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1);
    std::vector<cv::Point2d> out;
    cv::projectPoints(cv_pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, out);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Eigen::Vector2d px = project(cam, Eigen::Vector3d(ours_pts[i].x, ours_pts[i].y, ours_pts[i].z));
      EXPECT_NEAR(px(0), out[i].x, 1e-9) << camera_model_info(cam.model).name;
      EXPECT_NEAR(px(1), out[i].y, 1e-9);
    }
  };
  const auto ocv = make_cam(CameraModel::kOpenCV, {500, 510, 322, 238, -0.2, 0.05, 0.001, -0.002});
  check(ocv, {-0.2, 0.05, 0.001, -0.002}, pts, pts);
  const auto full =
      make_cam(CameraModel::kFullOpenCV, {500, 505, 320, 240, -0.2, 0.05, 0.001, -0.001, 0.01, 0.02, -0.01, 0.005});
  check(full, {-0.2, 0.05, 0.001, -0.001, 0.01, 0.02, -0.01, 0.005}, pts, pts);
  // THIN_PRISM_FISHEYE = equidistant map, then radial (k4 = 0 here) + tangential + prism s1, s3.
  const auto tp = make_cam(CameraModel::kThinPrismFisheye,
                           {300, 302, 320, 240, 0.03, -0.01, 0.001, -0.002, 0.004, 0.0, 0.0008, -0.0006});
  std::vector<cv::Point3d> equi;
  for (const auto& q : pts) {
    const double r = std::hypot(q.x / q.z, q.y / q.z), s = std::atan(r) / r;
    equi.emplace_back(q.x / q.z * s, q.y / q.z * s, 1.0);
  }
  check(tp, {0.03, -0.01, 0.001, -0.002, 0.004, 0, 0, 0, 0.0008, 0, -0.0006, 0}, equi, pts);
  // OPENCV_FISHEYE against cv::fisheye.
  const auto fe = make_cam(CameraModel::kOpenCVFisheye, {300, 305, 320, 240, 0.05, -0.01, 0.002, -0.001});
  std::vector<cv::Point2d> out;
  cv::fisheye::projectPoints(pts, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                             cv::Matx33d(300, 0, 320, 0, 305, 240, 0, 0, 1), cv::Vec4d(0.05, -0.01, 0.002, -0.001));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d px = project(fe, Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z));
    EXPECT_NEAR(px(0), out[i].x, 1e-9);
    EXPECT_NEAR(px(1), out[i].y, 1e-9);
  }
}

TEST(Camera, ClosedFormsOfRadialAndFovModels) {
  const Eigen::Vector3d p(0.3, -0.2, 1.5);
  const double u = 0.2, v = -0.2 / 1.5, r2 = u * u + v * v;
  const auto sr = make_cam(CameraModel::kSimpleRadial, {500, 320, 240, -0.12});
  EXPECT_NEAR(project(sr, p)(0), 500 * u * (1 - 0.12 * r2) + 320, 1e-12);
  const auto rad = make_cam(CameraModel::kRadial, {500, 320, 240, -0.15, 0.03});
  EXPECT_NEAR(project(rad, p)(1), 500 * v * (1 - 0.15 * r2 + 0.03 * r2 * r2) + 240, 1e-12);
  const double w = 0.9, r = std::sqrt(r2);
  const auto fov = make_cam(CameraModel::kFOV, {400, 410, 320, 240, w});
  const double rd = std::atan(2 * r * std::tan(w / 2)) / w;
  EXPECT_NEAR(project(fov, p)(0), 400 * u / r * rd + 320, 1e-10);
  EXPECT_NEAR(project(fov, p)(1), 410 * v / r * rd + 240, 1e-10);
  const auto srf = make_cam(CameraModel::kSimpleRadialFisheye, {300, 320, 240, 0.04});
  const double th = std::atan(r);
  EXPECT_NEAR(project(srf, p)(0), 300 * u / r * th * (1 + 0.04 * th * th) + 320, 1e-10);
  // FOV series seams (ω² = 1e-4, r² = 1e-4) are continuous.
  for (double rr : {1e-6, 0.3}) {
    EXPECT_NEAR(fov_distort_factor(0.01 * (1 - 1e-9), rr), fov_distort_factor(0.01 * (1 + 1e-9), rr), 1e-11);
    EXPECT_NEAR(fov_undistort_factor(0.01 * (1 - 1e-9), rr), fov_undistort_factor(0.01 * (1 + 1e-9), rr), 1e-11);
  }
  EXPECT_NEAR(fov_distort_factor(0.8, 1e-4 * (1 - 1e-9)), fov_distort_factor(0.8, 1e-4 * (1 + 1e-9)), 1e-11);
  EXPECT_NEAR(fov_undistort_factor(0.8, 1e-4 * (1 - 1e-9)), fov_undistort_factor(0.8, 1e-4 * (1 + 1e-9)), 1e-11);
}

TEST(Camera, FisheyeBeyondNinetyDegreesGivesBackwardRay) {
  const auto fe = make_cam(CameraModel::kOpenCVFisheye, {200, 200, 320, 240, 0, 0, 0, 0});
  const double theta = 100.0 * M_PI / 180;
  const Eigen::Vector3d ray = unproject(fe, Eigen::Vector2d(320 + 200 * theta, 240));
  EXPECT_NEAR(ray.normalized().z(), std::cos(theta), 1e-10);
  EXPECT_NEAR(ray.y(), 0, 1e-12);
  EXPECT_GT(ray.x(), 0);
}

TEST(Camera, ValidationNamesTheProblem) {
  auto cam = make_cam(CameraModel::kOpenCV, {500, 500, 320, 240, 0, 0, 0});
  try {
    validate_intrinsics(cam);
    FAIL() << "no throw";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("OPENCV"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected 8"), std::string::npos) << msg;
    EXPECT_NE(msg.find("camera 7"), std::string::npos) << msg;
  }
  EXPECT_THROW(project(cam, Eigen::Vector3d(0, 0, 1)), Error);
  EXPECT_THROW(validate_intrinsics(make_cam(CameraModel::kPinhole, {-1, 500, 320, 240})), Error);
  EXPECT_THROW(validate_intrinsics(make_cam(CameraModel::kPinhole, {500, NAN, 320, 240})), Error);
  EXPECT_THROW(validate_intrinsics(make_cam(static_cast<CameraModel>(42), {})), Error);
  for (const auto& c : all_models()) EXPECT_NO_THROW(validate_intrinsics(c));
}

TEST(Camera, JetProjectionDerivativesMatchFiniteDifferences) {
  using Jet = ceres::Jet<double, 12>;
  for (const auto& cam : all_models()) {
    const int n = static_cast<int>(cam.params.size());
    std::vector<Jet> pj(n);
    for (int i = 0; i < n; ++i) pj[i] = Jet(cam.params[i], i);
    const Eigen::Matrix<Jet, 3, 1> X(Jet(0.3), Jet(-0.2), Jet(1.4));
    const Vec2<Jet> px = project_point<Jet>(cam.model, pj.data(), X);
    for (int i = 0; i < n; ++i) {
      auto cp = cam, cm = cam;
      const double h = 1e-6 * std::max(1.0, std::abs(cam.params[i]));
      cp.params[i] += h;
      cm.params[i] -= h;
      const Eigen::Vector2d fd =
          (project(cp, Eigen::Vector3d(0.3, -0.2, 1.4)) - project(cm, Eigen::Vector3d(0.3, -0.2, 1.4))) / (2 * h);
      EXPECT_NEAR(px(0).v[i], fd(0), 1e-5 * std::max(1.0, std::abs(fd(0))))
          << camera_model_info(cam.model).name << " " << i;
      EXPECT_NEAR(px(1).v[i], fd(1), 1e-5 * std::max(1.0, std::abs(fd(1))));
    }
  }
}

}  // namespace
}  // namespace prism3d::math
