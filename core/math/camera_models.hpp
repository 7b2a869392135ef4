#pragma once
// The COLMAP camera models (ids, names and parameter counts as COLMAP 3.8 defines them) and the
// intrinsics record every reader, writer and projector shares. Projection lives in camera.hpp.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace prism3d::math {

enum class CameraModel : int {
  kSimplePinhole = 0,        // f, cx, cy
  kPinhole = 1,              // fx, fy, cx, cy
  kSimpleRadial = 2,         // f, cx, cy, k
  kRadial = 3,               // f, cx, cy, k1, k2
  kOpenCV = 4,               // fx, fy, cx, cy, k1, k2, p1, p2
  kOpenCVFisheye = 5,        // fx, fy, cx, cy, k1, k2, k3, k4
  kFullOpenCV = 6,           // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6
  kFOV = 7,                  // fx, fy, cx, cy, omega
  kSimpleRadialFisheye = 8,  // f, cx, cy, k
  kRadialFisheye = 9,        // f, cx, cy, k1, k2
  kThinPrismFisheye = 10,    // fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1
};

struct CameraModelInfo {
  CameraModel model;
  std::string_view name;
  int num_params;
};

inline constexpr std::array<CameraModelInfo, 11> kCameraModels{{
    {CameraModel::kSimplePinhole, "SIMPLE_PINHOLE", 3},
    {CameraModel::kPinhole, "PINHOLE", 4},
    {CameraModel::kSimpleRadial, "SIMPLE_RADIAL", 4},
    {CameraModel::kRadial, "RADIAL", 5},
    {CameraModel::kOpenCV, "OPENCV", 8},
    {CameraModel::kOpenCVFisheye, "OPENCV_FISHEYE", 8},
    {CameraModel::kFullOpenCV, "FULL_OPENCV", 12},
    {CameraModel::kFOV, "FOV", 5},
    {CameraModel::kSimpleRadialFisheye, "SIMPLE_RADIAL_FISHEYE", 4},
    {CameraModel::kRadialFisheye, "RADIAL_FISHEYE", 5},
    {CameraModel::kThinPrismFisheye, "THIN_PRISM_FISHEYE", 12},
}};

inline std::optional<CameraModelInfo> camera_model_by_id(int id) {
  if (id < 0 || id >= static_cast<int>(kCameraModels.size())) return std::nullopt;
  return kCameraModels[id];
}
inline std::optional<CameraModelInfo> camera_model_by_name(std::string_view name) {
  for (const auto& m : kCameraModels)
    if (m.name == name) return m;
  return std::nullopt;
}
inline const CameraModelInfo& camera_model_info(CameraModel m) { return kCameraModels[static_cast<int>(m)]; }

// One camera of a COLMAP model. params follow COLMAP's order for `model`.
struct CameraIntrinsics {
  std::uint32_t camera_id = 1;
  CameraModel model = CameraModel::kPinhole;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::vector<double> params;
};

}  // namespace prism3d::math
