// Rotating a COLMAP model's images into their EXIF-displayed frame (docs/formats.md#exif-orientation).
#include "core/sfm/model_orientation.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "core/common/error.hpp"
#include "core/io/exif.hpp"
#include "core/io/image.hpp"

namespace prism3d::sfm {
namespace {

using math::CameraModel;

// Stored pixel (x, y) of a w x h image -> displayed pixel, continuous coordinates (pixel centres
// at +0.5), for the rotations: 3 half a turn, 6 a quarter turn clockwise, 8 counter-clockwise.
Eigen::Vector2d displayed_pixel(int orientation, double w, double h, const Eigen::Vector2d& p) {
  switch (orientation) {
    case 3: return {w - p.x(), h - p.y()};
    case 6: return {h - p.y(), p.x()};
    case 8: return {p.y(), w - p.x()};
    default: return p;
  }
}

// The camera-frame rotation that goes with it: displayed normalised coordinates from stored ones.
Eigen::Matrix3d camera_rotation(int orientation) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (orientation == 3) r.diagonal() << -1, -1, 1;
  if (orientation == 6) r << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  if (orientation == 8) r << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  return r;
}

bool single_focal(CameraModel m) {
  return m == CameraModel::kSimplePinhole || m == CameraModel::kSimpleRadial || m == CameraModel::kRadial;
}

math::CameraIntrinsics rotate_camera(const math::CameraIntrinsics& c, int orientation) {
  math::CameraIntrinsics out = c;
  const double w = double(c.width), h = double(c.height);
  const bool single = single_focal(c.model);
  double& cx = out.params[single ? 1 : 2];
  double& cy = out.params[single ? 2 : 3];
  const Eigen::Vector2d centre = displayed_pixel(orientation, w, h, {cx, cy});
  cx = centre.x(), cy = centre.y();
  if (orientation == 6 || orientation == 8) {
    std::swap(out.width, out.height);
    if (!single) std::swap(out.params[0], out.params[1]);  // fx <-> fy
  }
  return out;
}

bool already_displayed(const math::CameraIntrinsics& c, const std::filesystem::path& path) {
  const io::ImageSize shown = io::read_image_size(path);                 // with the Orientation applied
  if (c.width == c.height || shown.width == shown.height) return false;  // square: taken as stored
  const double a_cam = double(c.width) / double(c.height), a_shown = double(shown.width) / shown.height;
  return std::abs(a_cam - a_shown) <= 0.01 * a_shown;
}

}  // namespace

OrientationReport orient_model_to_exif(io::ColmapModel& model, const std::filesystem::path& image_dir,
                                       ModelFrame frame) {
  OrientationReport report;
  std::map<std::pair<std::uint32_t, int>, std::uint32_t> rotated_camera;  // (camera, orientation) -> id
  std::set<std::uint32_t> referenced_before, referenced_after;
  std::uint32_t next_id = model.cameras.empty() ? 1 : model.cameras.rbegin()->first + 1;
  for (auto& [id, image] : model.images) {
    referenced_before.insert(image.camera_id);
    const std::filesystem::path path = image_dir / image.name;
    const int o = std::filesystem::exists(path) ? io::read_exif_file(path).orientation : 1;
    if (o == 2 || o == 4 || o == 5 || o == 7)
      throw Error(path.string() + ": EXIF Orientation " + std::to_string(o) +
                  " is a mirror image, which no camera model describes (save the photo unmirrored)");
    const auto cam_it = model.cameras.find(image.camera_id);
    if ((o != 3 && o != 6 && o != 8) || cam_it == model.cameras.end()) {
      referenced_after.insert(image.camera_id);
      continue;
    }
    const math::CameraIntrinsics& cam = cam_it->second;
    if (frame == ModelFrame::kDetected && o != 3 && already_displayed(cam, path)) {
      referenced_after.insert(image.camera_id);
      continue;
    }
    if (!single_focal(cam.model) && cam.model != CameraModel::kPinhole)
      throw Error(path.string() + ": EXIF Orientation " + std::to_string(o) + " with a " +
                  std::string(math::camera_model_info(cam.model).name) +
                  " camera: only SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL and RADIAL cameras can be rotated "
                  "with the image (save the photos upright)");
    if (cam.params.size() < size_t(math::camera_model_info(cam.model).num_params))
      throw Error(path.string() + ": its camera " + std::to_string(cam.camera_id) + " has too few parameters");
    const auto key = std::make_pair(image.camera_id, o);
    auto it = rotated_camera.find(key);
    if (it == rotated_camera.end()) {
      math::CameraIntrinsics rc = rotate_camera(cam, o);
      rc.camera_id = next_id;
      it = rotated_camera.emplace(key, next_id++).first;
      model.cameras.emplace(rc.camera_id, rc);
      ++report.cameras_added;
    }
    const double w = double(cam.width), h = double(cam.height);
    for (auto& xy : image.xys) xy = displayed_pixel(o, w, h, xy);
    const Eigen::Matrix3d r = camera_rotation(o);
    const Eigen::Quaterniond q(image.qvec[0], image.qvec[1], image.qvec[2], image.qvec[3]);
    const Eigen::Quaterniond q2(r * q.normalized().toRotationMatrix());
    image.qvec = Eigen::Vector4d(q2.w(), q2.x(), q2.y(), q2.z());
    image.tvec = r * image.tvec;
    image.camera_id = it->second;
    referenced_after.insert(image.camera_id);
    ++report.images_rotated;
  }
  // A camera every one of whose images was rotated is no longer used.
  for (std::uint32_t id : referenced_before)
    if (!referenced_after.count(id)) model.cameras.erase(id);
  return report;
}

}  // namespace prism3d::sfm
