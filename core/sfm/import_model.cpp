// Import of user models with intrinsics rescaled to the image resolution.
#include "core/sfm/import_model.hpp"

#include <cmath>
#include <map>

#include "core/common/error.hpp"
#include "core/io/image.hpp"

namespace prism3d::sfm {
namespace {

bool single_focal(math::CameraModel m) {
  using M = math::CameraModel;
  return m == M::kSimplePinhole || m == M::kSimpleRadial || m == M::kRadial || m == M::kSimpleRadialFisheye ||
         m == M::kRadialFisheye;
}

struct Mapping {
  double sx = 1, sy = 1, ox = 0, oy = 0;  // x' = sx x + ox
};

Mapping mapping_for(const math::CameraIntrinsics& c, int W, int H) {
  Mapping m;
  const double w = static_cast<double>(c.width), h = static_cast<double>(c.height);
  if (w <= 0 || h <= 0 || (c.width == static_cast<std::uint64_t>(W) && c.height == static_cast<std::uint64_t>(H)))
    return m;
  const double aspect_model = w / h, aspect_image = static_cast<double>(W) / H;
  if (std::abs(aspect_model - aspect_image) <= 0.01 * aspect_image || c.width != c.height) {
    m.sx = W / w;
    m.sy = H / h;
    return m;
  }
  // Square model of a non-square image: VGGSfM padded the image to max(W,H) centred.
  const double side = std::max(W, H);
  m.sx = m.sy = side / w;
  m.ox = -(side - W) / 2;
  m.oy = -(side - H) / 2;
  return m;
}

}  // namespace

math::CameraIntrinsics rescale_camera(const math::CameraIntrinsics& camera, int image_w, int image_h) {
  const Mapping m = mapping_for(camera, image_w, image_h);
  math::CameraIntrinsics out = camera;
  out.width = static_cast<std::uint64_t>(image_w);
  out.height = static_cast<std::uint64_t>(image_h);
  auto& p = out.params;
  if (single_focal(camera.model)) {
    if (p.size() < 3) return out;
    p[0] *= 0.5 * (m.sx + m.sy);
    p[1] = p[1] * m.sx + m.ox;
    p[2] = p[2] * m.sy + m.oy;
  } else {
    if (p.size() < 4) return out;
    p[0] *= m.sx;
    p[1] *= m.sy;
    p[2] = p[2] * m.sx + m.ox;
    p[3] = p[3] * m.sy + m.oy;
  }
  return out;
}

ImportReport fit_model_to_images(io::ColmapModel& model, const std::filesystem::path& image_dir) {
  ImportReport report;
  std::map<std::uint32_t, io::ImageSize> sizes;  // camera id -> image size of one of its images
  for (const auto& [id, image] : model.images) {
    const auto path = image_dir / image.name;
    if (!std::filesystem::exists(path)) continue;
    ++report.images_matched;
    if (!sizes.count(image.camera_id)) sizes[image.camera_id] = io::read_image_size(path);
  }
  if (report.images_matched == 0)
    throw Error("imported model: none of its " + std::to_string(model.images.size()) + " images exists in " +
                image_dir.string() + " (image names must match the files)");
  for (auto& [id, camera] : model.cameras) {
    const auto it = sizes.find(id);
    if (it == sizes.end()) continue;
    const int W = it->second.width, H = it->second.height;
    if (camera.width == static_cast<std::uint64_t>(W) && camera.height == static_cast<std::uint64_t>(H)) continue;
    const Mapping m = mapping_for(camera, W, H);
    for (auto& [iid, image] : model.images)
      if (image.camera_id == id)
        for (auto& xy : image.xys) xy = Eigen::Vector2d(xy.x() * m.sx + m.ox, xy.y() * m.sy + m.oy);
    camera = rescale_camera(camera, W, H);
    ++report.cameras_rescaled;
  }
  return report;
}

}  // namespace prism3d::sfm
