#pragma once
// A COLMAP sparse model (cameras, images, points3D) as COLMAP 3.8 reads and writes it, binary or
// text (docs/formats.md#colmap-models). Poses are stored as COLMAP does: world-to-camera.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/math/camera_models.hpp"

namespace prism3d::io {

inline constexpr std::int64_t kInvalidPoint3DId = -1;

struct ColmapImage {
  std::uint32_t image_id = 0;
  Eigen::Vector4d qvec{1, 0, 0, 0};  // (w, x, y, z), world -> camera
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  std::uint32_t camera_id = 0;
  std::string name;
  std::vector<Eigen::Vector2d> xys;       // observations in pixels
  std::vector<std::int64_t> point3d_ids;  // same length as xys; kInvalidPoint3DId when none
};

struct TrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2d_idx = 0;
};

struct ColmapPoint3D {
  std::uint64_t point3d_id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  double error = 0;
  std::vector<TrackElement> track;
};

struct ColmapModel {
  std::map<std::uint32_t, math::CameraIntrinsics> cameras;
  std::map<std::uint32_t, ColmapImage> images;
  std::map<std::uint64_t, ColmapPoint3D> points;
};

// Reads DIR/{cameras,images,points3D}.{bin,txt} (binary preferred when both exist). Validates
// counts, ids, camera references and finiteness; throws prism3d::Error naming file and offset/line.
ColmapModel read_colmap_model(const std::filesystem::path& dir);
// Explicit format (the files of that format must all exist).
ColmapModel read_colmap_model_binary(const std::filesystem::path& dir);
ColmapModel read_colmap_model_text(const std::filesystem::path& dir);
// True when DIR holds cameras.bin or cameras.txt.
bool is_colmap_model_dir(const std::filesystem::path& dir);
// The image with that name, or nullptr.
const ColmapImage* find_image_by_name(const ColmapModel& model, const std::string& name);
// Finds the model of a scene folder: SCENE/sparse/0 or SCENE/sparse (VGGSfM); empty path if none.
std::filesystem::path find_colmap_model_dir(const std::filesystem::path& scene_dir);

// Both writers create DIR if needed and write every file atomically (temp + rename).
void write_colmap_model_binary(const ColmapModel& model, const std::filesystem::path& dir);
void write_colmap_model_text(const ColmapModel& model, const std::filesystem::path& dir);

}  // namespace prism3d::io
