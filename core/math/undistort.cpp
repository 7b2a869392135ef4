// Undistortion to PINHOLE: border unprojection for the valid crop, then remap maps.
#include "core/math/undistort.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/common/error.hpp"
#include "core/math/camera.hpp"

namespace prism3d::math {

namespace {

struct Focals {
  double fx, fy, cx, cy;
};
Focals focals_of(const CameraIntrinsics& cam) {
  const auto& p = cam.params;
  if (has_single_focal(cam.model)) return {p[0], p[0], p[1], p[2]};
  return {p[0], p[1], p[2], p[3]};
}

CameraIntrinsics make_pinhole(const CameraIntrinsics& cam, std::uint64_t w, std::uint64_t h, double fx, double fy,
                              double cx, double cy) {
  CameraIntrinsics out;
  out.camera_id = cam.camera_id;
  out.model = CameraModel::kPinhole;
  out.width = w;
  out.height = h;
  out.params = {fx, fy, cx, cy};
  return out;
}

// [lo, hi] of normalised coordinates covered by output pixels; size and principal point along
// one axis, with the slack split evenly.
void fit_axis(double lo, double hi, double f, double max_px, std::uint64_t* size, double* c) {
  double extent = (hi - lo) * f;
  if (extent > max_px) {
    const double shrink = (extent - max_px) / (2 * f);
    lo += shrink;
    hi -= shrink;
    extent = max_px;
  }
  const double n = std::floor(extent) + 1;  // pixel centres 0.5 .. n−0.5 map into [lo, hi]
  const double slack = extent - (n - 1);
  *size = static_cast<std::uint64_t>(n);
  *c = 0.5 - lo * f - slack / 2;
}

}  // namespace

CameraIntrinsics undistorted_pinhole(const CameraIntrinsics& cam, const UndistortOptions& options) {
  validate_intrinsics(cam);
  if (cam.width == 0 || cam.height == 0)
    throw Error("camera " + std::to_string(cam.camera_id) + ": undistortion needs a non-zero image size");
  const Focals k = focals_of(cam);
  if (cam.model == CameraModel::kPinhole || cam.model == CameraModel::kSimplePinhole)
    return make_pinhole(cam, cam.width, cam.height, k.fx, k.fy, k.cx, k.cy);

  // Border pixel centres (bilinear sampling stays inside the image there).
  const double W = static_cast<double>(cam.width), H = static_cast<double>(cam.height);
  double left = -std::numeric_limits<double>::infinity(), right = -left, top = left, bottom = right;
  const auto ray = [&](double x, double y) {
    const Eigen::Vector3d r = unproject(cam, Eigen::Vector2d(x, y));
    if (!(r(2) > 1e-6))
      throw Error("camera " + std::to_string(cam.camera_id) +
                  ": the field of view reaches 90 degrees; it cannot be undistorted to PINHOLE");
    return Eigen::Vector2d(r(0) / r(2), r(1) / r(2));
  };
  for (std::uint64_t i = 0; i < cam.height; ++i) {
    const double y = i + 0.5;
    left = std::max(left, ray(0.5, y)(0));
    right = std::min(right, ray(W - 0.5, y)(0));
  }
  for (std::uint64_t i = 0; i < cam.width; ++i) {
    const double x = i + 0.5;
    top = std::max(top, ray(x, 0.5)(1));
    bottom = std::min(bottom, ray(x, H - 0.5)(1));
  }
  if (!(right > left) || !(bottom > top))
    throw Error("camera " + std::to_string(cam.camera_id) + ": distortion leaves no valid undistorted region");
  std::uint64_t w = 0, h = 0;
  double cx = 0, cy = 0;
  fit_axis(left, right, k.fx, options.max_size_factor * W, &w, &cx);
  fit_axis(top, bottom, k.fy, options.max_size_factor * H, &h, &cy);
  return make_pinhole(cam, w, h, k.fx, k.fy, cx, cy);
}

UndistortMaps make_undistort_maps(const CameraIntrinsics& cam, const UndistortOptions& options) {
  UndistortMaps out;
  out.pinhole = undistorted_pinhole(cam, options);
  out.identity = cam.model == CameraModel::kPinhole || cam.model == CameraModel::kSimplePinhole;
  out.source_width = static_cast<int>(cam.width);
  out.source_height = static_cast<int>(cam.height);
  const int w = static_cast<int>(out.pinhole.width), h = static_cast<int>(out.pinhole.height);
  out.map_x.create(h, w, CV_32FC1);
  out.map_y.create(h, w, CV_32FC1);
  const auto& q = out.pinhole.params;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* mx = out.map_x.ptr<float>(y);
      float* my = out.map_y.ptr<float>(y);
      const double v = (y + 0.5 - q[3]) / q[1];
      for (int x = 0; x < w; ++x) {
        const Eigen::Vector3d p((x + 0.5 - q[2]) / q[0], v, 1.0);
        const Eigen::Vector2d src = project_point<double>(cam.model, cam.params.data(), p);
        mx[x] = static_cast<float>(src(0) - 0.5);  // COLMAP pixel centres → OpenCV indices
        my[x] = static_cast<float>(src(1) - 0.5);
      }
    }
  });
  return out;
}

cv::Mat undistort_image(const cv::Mat& image, const UndistortMaps& maps) {
  if (image.cols != maps.source_width || image.rows != maps.source_height)
    throw Error("undistort_image: image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                ", camera " + std::to_string(maps.pinhole.camera_id) + " expects " + std::to_string(maps.source_width) +
                "x" + std::to_string(maps.source_height));
  if (maps.identity) return image.clone();
  cv::Mat out;
  cv::remap(image, out, maps.map_x, maps.map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace prism3d::math
