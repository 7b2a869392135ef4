#pragma once
// Internal to core/io: the checks shared by the binary and text COLMAP readers. Each takes a
// `fail` callable that throws with the reader's position (byte offset or line).
#include <cmath>
#include <string>

#include "core/io/colmap_model.hpp"

namespace prism3d::io::detail {

template <class Fail>
void check_camera_params(const math::CameraIntrinsics& cam, Fail&& fail) {
  const auto& info = math::camera_model_info(cam.model);
  if (static_cast<int>(cam.params.size()) != info.num_params)
    fail("camera " + std::to_string(cam.camera_id) + ": model " + std::string(info.name) + " expects " +
         std::to_string(info.num_params) + " parameters, got " + std::to_string(cam.params.size()));
  if (cam.width == 0 || cam.height == 0)
    fail("camera " + std::to_string(cam.camera_id) + ": expected a positive width and height");
  for (double p : cam.params)
    if (!std::isfinite(p)) fail("camera " + std::to_string(cam.camera_id) + ": expected finite parameters");
}

template <class Fail>
void check_image_pose(const ColmapImage& im, const ColmapModel& m, Fail&& fail) {
  if (!im.qvec.allFinite() || !im.tvec.allFinite())
    fail("image " + std::to_string(im.image_id) + ": expected a finite pose");
  if (im.qvec.norm() < 1e-12) fail("image " + std::to_string(im.image_id) + ": quaternion has zero norm");
  if (!m.cameras.count(im.camera_id))
    fail("image " + std::to_string(im.image_id) + " ('" + im.name + "') references camera " +
         std::to_string(im.camera_id) + ", which is not in cameras");
  if (im.name.empty()) fail("image " + std::to_string(im.image_id) + ": expected a non-empty name");
}

template <class Fail>
void check_track_element(const TrackElement& el, std::uint64_t point_id, const ColmapModel& m, Fail&& fail) {
  auto it = m.images.find(el.image_id);
  if (it == m.images.end())
    fail("point " + std::to_string(point_id) + ": track references image " + std::to_string(el.image_id) +
         ", which is not in images");
  if (el.point2d_idx >= it->second.xys.size())
    fail("point " + std::to_string(point_id) + ": track references point2D index " + std::to_string(el.point2d_idx) +
         " of image " + std::to_string(el.image_id) + ", which has only " + std::to_string(it->second.xys.size()) +
         " points2D");
}

ColmapModel read_colmap_binary(const std::filesystem::path& dir);
ColmapModel read_colmap_text(const std::filesystem::path& dir);

}  // namespace prism3d::io::detail
