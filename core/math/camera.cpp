// Checked projection/unprojection for CameraIntrinsics; the formulas live in camera.hpp.
#include "core/math/camera.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::math {

std::string_view camera_param_names(CameraModel model) {
  switch (model) {
    case CameraModel::kSimplePinhole: return "f, cx, cy";
    case CameraModel::kPinhole: return "fx, fy, cx, cy";
    case CameraModel::kSimpleRadial: return "f, cx, cy, k";
    case CameraModel::kRadial: return "f, cx, cy, k1, k2";
    case CameraModel::kOpenCV: return "fx, fy, cx, cy, k1, k2, p1, p2";
    case CameraModel::kOpenCVFisheye: return "fx, fy, cx, cy, k1, k2, k3, k4";
    case CameraModel::kFullOpenCV: return "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6";
    case CameraModel::kFOV: return "fx, fy, cx, cy, omega";
    case CameraModel::kSimpleRadialFisheye: return "f, cx, cy, k";
    case CameraModel::kRadialFisheye: return "f, cx, cy, k1, k2";
    case CameraModel::kThinPrismFisheye: return "fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1";
  }
  return "";
}

void validate_intrinsics(const CameraIntrinsics& cam) {
  const int id = static_cast<int>(cam.model);
  if (id < 0 || id >= static_cast<int>(kCameraModels.size()))
    throw Error("camera " + std::to_string(cam.camera_id) + ": unknown camera model id " + std::to_string(id));
  const CameraModelInfo& info = camera_model_info(cam.model);
  const std::string where = "camera " + std::to_string(cam.camera_id) + " (" + std::string(info.name) + ")";
  if (static_cast<int>(cam.params.size()) != info.num_params)
    throw Error(where + ": expected " + std::to_string(info.num_params) + " parameters (" +
                std::string(camera_param_names(cam.model)) + "), got " + std::to_string(cam.params.size()));
  for (double p : cam.params)
    if (!std::isfinite(p)) throw Error(where + ": parameters must be finite");
  const int num_focals = has_single_focal(cam.model) ? 1 : 2;
  for (int i = 0; i < num_focals; ++i)
    if (!(cam.params[i] > 0))
      throw Error(where + ": focal length must be positive, got " + std::to_string(cam.params[i]));
}

Eigen::Vector2d project(const CameraIntrinsics& cam, const Eigen::Vector3d& p_cam) {
  validate_intrinsics(cam);
  return project_point<double>(cam.model, cam.params.data(), p_cam);
}

Eigen::Vector2d project_normalized(const CameraIntrinsics& cam, const Eigen::Vector2d& uv) {
  return project(cam, Eigen::Vector3d(uv(0), uv(1), 1.0));
}

namespace {

// Newton on f(x) = target with a central-difference Jacobian (f is smooth and close to identity).
template <class F>
Eigen::Vector2d solve_newton(F f, const Eigen::Vector2d& target) {
  constexpr int kMaxIterations = 100;
  Eigen::Vector2d x = target;
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::Vector2d r = f(x) - target;
    if (r.norm() < 1e-14 * std::max(1.0, target.norm())) break;
    Eigen::Matrix2d J;
    for (int i = 0; i < 2; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(x(i)));
      Eigen::Vector2d xp = x, xm = x;
      xp(i) += h;
      xm(i) -= h;
      J.col(i) = (f(xp) - f(xm)) / (2 * h);
    }
    const Eigen::Vector2d step = J.partialPivLu().solve(r);
    if (!step.allFinite()) break;
    x -= step;
    if (step.norm() < 1e-16 * std::max(1.0, x.norm())) break;
  }
  return x;
}

}  // namespace

Eigen::Vector3d unproject(const CameraIntrinsics& cam, const Eigen::Vector2d& pixel) {
  validate_intrinsics(cam);
  const double* p = cam.params.data();
  const double* extra = p + extra_params_offset(cam.model);
  Eigen::Vector2d d;
  if (has_single_focal(cam.model))
    d = Eigen::Vector2d((pixel(0) - p[1]) / p[0], (pixel(1) - p[2]) / p[0]);
  else
    d = Eigen::Vector2d((pixel(0) - p[2]) / p[0], (pixel(1) - p[3]) / p[1]);

  switch (cam.model) {
    case CameraModel::kSimplePinhole:
    case CameraModel::kPinhole: return Eigen::Vector3d(d(0), d(1), 1.0);
    case CameraModel::kFOV: {
      const Eigen::Vector2d uv = d * fov_undistort_factor<double>(extra[0], d.squaredNorm());
      return Eigen::Vector3d(uv(0), uv(1), 1.0);
    }
    default: break;
  }
  if (!is_fisheye(cam.model)) {
    const Eigen::Vector2d uv =
        solve_newton([&](const Eigen::Vector2d& x) { return distort_normalized<double>(cam.model, extra, x); }, d);
    return Eigen::Vector3d(uv(0), uv(1), 1.0);
  }
  // Fisheye: solve in equidistant coordinates (well conditioned up to and beyond 90°), then map
  // θ back to the z = 1 plane.
  const FisheyeCoeffs<double> c = fisheye_coeffs<double>(cam.model, extra);
  const Eigen::Vector2d xe =
      solve_newton([&](const Eigen::Vector2d& x) { return fisheye_distort_equidistant<double>(c, x); }, d);
  const double theta2 = xe.squaredNorm();
  if (theta2 < 1e-10) {
    const Eigen::Vector2d uv = xe * (1 + theta2 / 3);  // tanθ/θ series
    return Eigen::Vector3d(uv(0), uv(1), 1.0);
  }
  const double theta = std::sqrt(theta2);
  constexpr double kHalfPi = 1.57079632679489661923;
  if (theta < kHalfPi - 1e-9) {
    const Eigen::Vector2d uv = xe * (std::tan(theta) / theta);
    return Eigen::Vector3d(uv(0), uv(1), 1.0);
  }
  const Eigen::Vector2d dir = xe * (std::sin(theta) / theta);
  return Eigen::Vector3d(dir(0), dir(1), std::cos(theta));
}

}  // namespace prism3d::math
